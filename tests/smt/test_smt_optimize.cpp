// The guarded metric optimisation of the global post-processing (optimize.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "mesher/smt/optimize.hpp"

namespace aniquad {
namespace {

// A 3×3 grid of quads of unit metric size (M = diag(1/h², 1/(4h)²)): the inner nodes are
// free; node `moved` starts displaced by d.
Mesh grid(double h, const Vec2& d, int moved) {
  const Mat2 M = (Mat2() << 1.0 / (h * h), 0.0, 0.0, 1.0 / (16.0 * h * h)).finished();
  std::vector<NodeData> nd;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      NodeData n;
      n.uv = Vec2(i * h, j * 4.0 * h);
      n.M = M;
      const bool inner = i > 0 && i < 3 && j > 0 && j < 3;
      n.cls = inner ? Classification{} : Classification{NodeKind::Curve, 1, 0.0};
      nd.push_back(n);
    }
  nd[moved].uv += d;
  std::vector<std::vector<int>> f;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) f.push_back({j * 4 + i, j * 4 + i + 1, (j + 1) * 4 + i + 1, (j + 1) * 4 + i});
  return Mesh::from_index_faces(nd, f);
}

TEST(SmtOptimize, DisplacedNodeGoesBackAndEnergyFalls) {
  const double h = 0.1;
  Mesh m = grid(h, Vec2(0.04, 0.1), 5);
  SmtOptions so;
  SmtCounts cnt;
  smt::Ctx c{m, so, nullptr, cnt, {}, {}, {}, 0.5};
  const smt::OptimizeOptions oo;
  const Vec2 ideal(h, 4.0 * h);
  double e = smt::star_eval(m, NodeH(5), m.uv(NodeH(5)), oo.w_len).energy;
  const double d0 = (m.uv(NodeH(5)) - ideal).norm();
  for (int it = 0; it < 20; ++it) {
    for (int n : {5, 6, 9, 10}) smt::optimize_node(c, NodeH(n), oo);
    const double e1 = smt::star_eval(m, NodeH(5), m.uv(NodeH(5)), oo.w_len).energy;
    EXPECT_LE(e1, e + 1e-9) << "iteration " << it;
    e = e1;
  }
  EXPECT_LT((m.uv(NodeH(5)) - ideal).norm(), 0.2 * d0);
  EXPECT_LT(e, 0.05);
}

TEST(SmtOptimize, IdealGridStays) {
  Mesh m = grid(0.1, Vec2::Zero(), 5);
  SmtOptions so;
  SmtCounts cnt;
  smt::Ctx c{m, so, nullptr, cnt, {}, {}, {}, 0.5};
  for (int n : {5, 6, 9, 10}) EXPECT_FALSE(smt::optimize_node(c, NodeH(n), smt::OptimizeOptions{})) << n;
  EXPECT_FALSE(smt::optimize_node(c, NodeH(0), smt::OptimizeOptions{})) << "fixed node";
}

TEST(SmtOptimize, NeverLowersTheWorstCorner) {
  // A strongly skewed start: every accepted move keeps the star's min sine ≥ min(before, floor).
  Mesh m = grid(0.1, Vec2(0.08, -0.3), 10);
  SmtOptions so;
  SmtCounts cnt;
  smt::Ctx c{m, so, nullptr, cnt, {}, {}, {}, 0.5};
  const smt::OptimizeOptions oo;
  for (int it = 0; it < 10; ++it)
    for (int n : {5, 6, 9, 10}) {
      const double s0 = smt::star_eval(m, NodeH(n), m.uv(NodeH(n)), oo.w_len).min_sine;
      smt::optimize_node(c, NodeH(n), oo);
      const double s1 = smt::star_eval(m, NodeH(n), m.uv(NodeH(n)), oo.w_len).min_sine;
      EXPECT_GE(s1, std::min(s0, oo.sine_floor) - 1e-12) << "node " << n << " iteration " << it;
    }
}

}  // namespace
}  // namespace aniquad
