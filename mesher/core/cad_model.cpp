#include "mesher/core/cad_model.hpp"

#include <stdexcept>
#include <string>

namespace aniquad {
namespace {
/// The entity with `tag`; throws std::out_of_range naming it, the model and the tags it has.
template <class T>
const T& find_tag(const std::vector<T>& v, int tag, const char* what, const std::string& source) {
  std::string tags;
  for (const auto& x : v) {
    if (x.tag == tag) return x;
    tags += (tags.empty() ? "" : ", ") + std::to_string(x.tag);
  }
  throw std::out_of_range(std::string(what) + " " + std::to_string(tag) + " is not in " +
                          (source.empty() ? std::string("the model") : source) + " (its " + what +
                          "s: " + tags + ")");
}
}  // namespace

const CurveInfo& CadModel::curve(int tag) const {
  return find_tag(curves, tag, "curve", source);
}
const PatchInfo& CadModel::patch(int tag) const {
  return find_tag(patches, tag, "surface", source);
}
const PointInfo& CadModel::point(int tag) const {
  return find_tag(points, tag, "point", source);
}
std::string CadModel::name_of(int dim, int tag) const {
  return aniquad::name_of(names, dim, tag);
}

}  // namespace aniquad
