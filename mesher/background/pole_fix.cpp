#include "mesher/background/pole_fix.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "mesher/core/metric.hpp"

namespace aniquad::bg {
namespace {

struct Folds {
  TriStore& s;
  std::vector<Vec3> n;  // per vertex: r_u × r_v, the side (u,v)-positive triangles face (zero at a pole)

  [[nodiscard]] bool folded(int a, int b, int c) const {
    const Vec3 n3 = (s.x[b] - s.x[a]).cross(s.x[c] - s.x[a]);
    return !(n3.dot(n[a] + n[b] + n[c]) > 0.0);
  }
  [[nodiscard]] bool folded(int t) const { return folded(s.tv[t][0], s.tv[t][1], s.tv[t][2]); }

  /// Swaps one interior edge of t when that unfolds it; true on success.
  bool fix(int t) {
    for (int k = 0; k < 3; ++k) {
      const int h = s.tn[t][k];
      if (h < 0 || !s.can_swap(t, k)) continue;
      const int a = s.tv[t][k], b = s.tv[t][nx3(k)], c = s.tv[t][pv3(k)], d = s.tv[h / 3][h % 3];
      if (folded(a, b, d) || folded(d, c, a)) continue;
      s.swap(t, k);
      return true;
    }
    return false;
  }
};

}  // namespace

int unfold_at_poles(TriStore& s, const Surface& surface) {
  const std::size_t nv = s.p.size();
  std::vector<Vec3> ru(nv), rv(nv);
  surface.evaluate(s.p, {}, ru, rv);
  Folds f{s, std::vector<Vec3>(nv)};
  for (std::size_t v = 0; v < nv; ++v)
    f.n[v] = s.is_pole(static_cast<int>(v)) ? Vec3::Zero() : Vec3(ru[v].cross(rv[v]));
  int left = 0;
  for (int round = 0; round < 4; ++round) {
    left = 0;
    for (int t = 0; t < static_cast<int>(s.tv.size()); ++t) {
      if (s.tdead[t] || !f.folded(t)) continue;
      if (!f.fix(t)) ++left;
    }
    if (left == 0) break;
  }
  return left;
}

int collapsed_side(const Surface& surface, const Vec2& uv_min, const Vec2& uv_max, const Vec2& uv,
                   const Mat2& M) {
  const metric::Eig2 e = metric::eig(M);
  if (e.values(0) > 1e-14 * e.values(1)) return -1;  // regular (the common case: no evaluation)
  Vec3 x, ru, rv;
  surface.evaluate({&uv, 1}, {&x, 1}, {&ru, 1}, {&rv, 1});
  const Vec2 span = (uv_max - uv_min).cwiseMax(Vec2(1e-300, 1e-300));
  const Vec2 extent(ru.norm() * span.x(), rv.norm() * span.y());  // ~ the patch's size along u, v
  const double size = extent.maxCoeff();
  for (int f = 0; f < 2 && size > 0.0; ++f) {
    if (extent[f] > 1e-5 * size) continue;
    bool collapses = true;
    for (int k = 0; k <= 4 && collapses; ++k) {
      Vec2 q = uv;
      q[f] = uv_min[f] + 0.25 * k * (uv_max[f] - uv_min[f]);
      collapses = (surface.point(q) - x).norm() <= 1e-5 * size;
    }
    if (collapses) return f;
  }
  return kSingularCorner;
}

Mat2 regularised_corner_metric(const Mat2& M) {
  const double big = metric::eig(M).values(1);
  return M + 1e-10 * std::max(big, 0.0) * Mat2::Identity();
}

}  // namespace aniquad::bg
