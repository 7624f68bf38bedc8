#include "mesher/background/pole_fix.hpp"

#include <Eigen/Geometry>
#include <vector>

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

}  // namespace aniquad::bg
