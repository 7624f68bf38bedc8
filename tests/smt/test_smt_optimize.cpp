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
  smt::Ctx c{m, &so, nullptr, cnt, {}, {}, {}, 0.5, {}};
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
  smt::Ctx c{m, &so, nullptr, cnt, {}, {}, {}, 0.5, {}};
  for (int n : {5, 6, 9, 10}) EXPECT_FALSE(smt::optimize_node(c, NodeH(n), smt::OptimizeOptions{})) << n;
  EXPECT_FALSE(smt::optimize_node(c, NodeH(0), smt::OptimizeOptions{})) << "fixed node";
}

TEST(SmtOptimize, NeverLowersTheWorstCorner) {
  // A strongly skewed start: every accepted move keeps the star's min sine ≥ min(before, floor).
  Mesh m = test::metric_grid(0.1, Vec2(0.08, -0.3), 10);
  SmtOptions so;
  SmtCounts cnt;
  smt::Ctx c{m, &so, nullptr, cnt, {}, {}, {}, 0.5, {}};
  const smt::OptimizeOptions oo;
  for (int it = 0; it < 10; ++it)
    for (int n : {5, 6, 9, 10}) {
      const double s0 = smt::star_eval(m, NodeH(n), m.uv(NodeH(n)), oo.w_len).min_sine;
      smt::optimize_node(c, NodeH(n), oo);
      const double s1 = smt::star_eval(m, NodeH(n), m.uv(NodeH(n)), oo.w_len).min_sine;
      EXPECT_GE(s1, std::min(s0, oo.sine_floor) - 1e-12) << "node " << n << " iteration " << it;
    }
}

// A gathered star refreshed after its node moved (new uv, new metric) answers exactly as a star
// gathered afresh, and its validity test as star_valid_with: the optimiser and the untangle
// rely on both instead of walking the mesh again.
TEST(SmtOptimize, RefreshedStarEqualsAFreshOne) {
  Mesh m = test::metric_grid(0.1, Vec2(0.02, -0.05), 5);
  // A mixed star: split one of node 5's quads into two triangles.
  const HalfedgeH h = m.halfedge(NodeH(5));
  const FaceH q = m.face(h).is_valid() ? m.face(h) : m.face(m.ccw_rotated(h));
  const auto qn = m.face_nodes(q);
  int i5 = 0;
  while (qn[i5] != NodeH(5)) ++i5;
  const std::array<FaceH, 1> old{q};
  const std::vector<std::vector<NodeH>> tris{{qn[i5], qn[(i5 + 1) % 4], qn[(i5 + 2) % 4]},
                                             {qn[i5], qn[(i5 + 2) % 4], qn[(i5 + 3) % 4]}};
  m.replace_faces(old, tris);
  smt::Star st;
  st.gather(m, NodeH(5));
  ASSERT_EQ(st.faces.size(), 5U);
  m.set_uv(NodeH(5), m.uv(NodeH(5)) + Vec2(-0.01, 0.03));
  m.set_metric(NodeH(5), metric::from_sizes(Vec2(1, 1), 0.05, 0.2));
  st.refresh_node(m, NodeH(5));
  smt::Star fresh;
  fresh.gather(m, NodeH(5));
  int valid = 0;
  for (const Vec2& p : {m.uv(NodeH(5)), Vec2(0.12, 0.35), Vec2(0.09, 0.45), Vec2(0.3, 0.1)}) {
    EXPECT_EQ(st.min_sine(p), fresh.min_sine(p)) << p.transpose();
    EXPECT_EQ(st.valid_with(p), smt::star_valid_with(m, NodeH(5), p)) << p.transpose();
    valid += st.valid_with(p) ? 1 : 0;
  }
  EXPECT_GT(valid, 0);
  EXPECT_LT(valid, 4) << "(0.3, 0.1) lies outside the star";
  for (std::size_t f = 0; f < st.faces.size(); ++f) {
    EXPECT_EQ(st.faces[f].x, fresh.faces[f].x) << f;
    EXPECT_EQ(st.faces[f].sdet, fresh.faces[f].sdet) << f;
    EXPECT_EQ(st.faces[f].fixed_sine, fresh.faces[f].fixed_sine) << f;
    EXPECT_EQ(st.faces[f].fixed_cos2, fresh.faces[f].fixed_cos2) << f;
  }
}

}  // namespace
}  // namespace aniquad
