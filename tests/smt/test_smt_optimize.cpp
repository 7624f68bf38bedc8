// The guarded metric optimisation of the global post-processing (optimize.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "mesher/smt/optimize.hpp"
#include "tests/smt/smt_test_util.hpp"

namespace aniquad {
namespace {

TEST(SmtOptimize, DisplacedNodeGoesBackAndEnergyFalls) {
  const double h = 0.1;
  Mesh m = test::metric_grid(h, Vec2(0.04, 0.1), 5);
  SmtOptions so;
  SmtCounts cnt;
  smt::Ctx c{m, so, nullptr, cnt, {}, {}, {}, 0.5, {}};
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
  Mesh m = test::metric_grid(0.1, Vec2::Zero(), 5);
  SmtOptions so;
  SmtCounts cnt;
  smt::Ctx c{m, so, nullptr, cnt, {}, {}, {}, 0.5, {}};
  for (int n : {5, 6, 9, 10}) EXPECT_FALSE(smt::optimize_node(c, NodeH(n), smt::OptimizeOptions{})) << n;
  EXPECT_FALSE(smt::optimize_node(c, NodeH(0), smt::OptimizeOptions{})) << "fixed node";
}

TEST(SmtOptimize, NeverLowersTheWorstCorner) {
  // A strongly skewed start: every accepted move keeps the star's min sine ≥ min(before, floor).
  Mesh m = test::metric_grid(0.1, Vec2(0.08, -0.3), 10);
  SmtOptions so;
  SmtCounts cnt;
  smt::Ctx c{m, so, nullptr, cnt, {}, {}, {}, 0.5, {}};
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
