#include "mesher/background/surface_metric.hpp"

#include <vector>

#include "mesher/core/metric.hpp"

namespace aniquad {

void SurfaceMetric::eval(const Vec2& uv, Vec3* xyz, Mat2* M) const {
  Vec3 x, ru, rv;
  surface_.evaluate({&uv, 1}, {&x, 1}, {&ru, 1}, {&rv, 1});
  if (xyz != nullptr) *xyz = x;
  if (M != nullptr) *M = metric::surface_metric(field_.at(x), ru, rv);
}

void SurfaceMetric::eval_batch(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Mat2> M) const {
  const std::size_t n = uv.size();
  std::vector<Vec3> x(n), ru(M.empty() ? 0 : n), rv(M.empty() ? 0 : n);
  surface_.evaluate(uv, x, ru, rv);
  for (std::size_t i = 0; i < n; ++i) {
    if (!xyz.empty()) xyz[i] = x[i];
    if (!M.empty()) M[i] = metric::surface_metric(field_.at(x[i]), ru[i], rv[i]);
  }
}

}  // namespace aniquad
