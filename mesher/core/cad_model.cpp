#include "mesher/core/cad_model.hpp"

#include <stdexcept>

namespace aniquad {
namespace {
template <class T>
const T& find_tag(const std::vector<T>& v, int tag, const char* what) {
  for (const auto& x : v)
    if (x.tag == tag) return x;
  throw std::out_of_range(std::string("model has no ") + what + " with tag " + std::to_string(tag));
}
}  // namespace

const CurveInfo& CadModel::curve(int tag) const {
  return find_tag(curves, tag, "curve");
}
const PatchInfo& CadModel::patch(int tag) const {
  return find_tag(patches, tag, "surface");
}
const PointInfo& CadModel::point(int tag) const {
  return find_tag(points, tag, "point");
}

}  // namespace aniquad
