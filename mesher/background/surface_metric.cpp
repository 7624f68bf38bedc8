#include "mesher/background/surface_metric.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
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

bool inside_loops(std::span<const std::vector<Vec2>> loops, const Vec2& q) {
  bool in = false;
  for (const auto& poly : loops)
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      const Vec2& a = poly[i];
      const Vec2& b = poly[j];
      if ((a.y() > q.y()) != (b.y() > q.y()) &&
          q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
        in = !in;
    }
  return in;
}

ComplexitySamples sample_complexity(std::span<const std::vector<Vec2>> loops, const SurfaceMetric& sm,
                                    int n) {
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& poly : loops)
    for (const Vec2& q : poly) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  const Vec2 step = (hi - lo) / n;
  ComplexitySamples s;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 q = lo + Vec2((i + 0.5) * step.x(), (j + 0.5) * step.y());
      if (inside_loops(loops, q)) s.uv.push_back(q);
    }
  std::vector<Vec3> xyz(s.uv.size());
  std::vector<Mat2> M(s.uv.size());
  sm.eval_batch(s.uv, xyz, M);
  for (const Mat2& m : M) {
    const double w = std::sqrt(std::max(0.0, m.determinant())) * step.x() * step.y();
    s.w.push_back(w);
    s.total += w;
  }
  return s;
}

}  // namespace aniquad
