#include "mesher/core/convex.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace aniquad {
namespace {

// is_convex for k = K corners (3 or 4): the loops unrolled, the indices without a modulo.
template <int K>
bool convex_k(const Vec2* p) {
  // Every edge at least kMinEdgeRel of the coordinates' magnitude: below that the turn test
  // below is rounding noise (a cluster of nodes 1e-10 apart at coordinates ~1 once passed it
  // as a "convex" quad that was flat in xyz).
  double s = 0.0;
  for (int i = 0; i < K; ++i) s = std::max(s, std::max(std::abs(p[i].x()), std::abs(p[i].y())));
  const double floor2 = (kMinEdgeRel * s) * (kMinEdgeRel * s);
  std::array<double, K> len2{};  // squared edge i → i+1
  for (int i = 0; i < K; ++i) {
    len2[i] = (p[i + 1 < K ? i + 1 : 0] - p[i]).squaredNorm();
    if (len2[i] < floor2) return false;
  }
  // Every corner must turn left by more than a relative margin (sin of the turn > 1e-9): a
  // nearly flat corner would let a later midpoint land exactly on a node. Both sides are
  // positive, so the test is squared (no roots).
  constexpr double t2 = kMinTurnSine * kMinTurnSine;
  for (int i = 0; i < K; ++i) {
    const int a = i > 0 ? i - 1 : K - 1;
    const double o2 = 2.0 * signed_area(p[a], p[i], p[i + 1 < K ? i + 1 : 0]);
    if (o2 <= 0.0 || o2 * o2 <= t2 * (len2[a] * len2[i])) return false;
  }
  return true;
}

}  // namespace

bool is_convex(const Vec2* p, int k) {
  if (k == 4) return convex_k<4>(p);
  return k == 3 && convex_k<3>(p);  // a mesh face has 3 or 4 corners
}

}  // namespace aniquad
