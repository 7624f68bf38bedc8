// Unit tests: front construction, base-segment order, closing rules, post-processing patterns.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesher/core/metric.hpp"
#include "mesher/core/validate.hpp"
#include "mesher/smt/front.hpp"
#include "mesher/smt/smt.hpp"
#include "tests/smt/smt_test_util.hpp"

namespace aniquad {
namespace {

constexpr double kPi = std::numbers::pi;

// A 2×2 grid of squares split into 8 triangles; node 4 the centre.
Mesh grid2() {
  std::vector<Vec2> p;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) p.emplace_back(0.5 * i, 0.5 * j);
  std::vector<std::vector<int>> f;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const int a = 3 * j + i, b = a + 1, c = a + 4, d = a + 3;
      f.push_back({a, b, c});
      f.push_back({a, c, d});
    }
  return test::mesh_from(p, f, {4}, Mat2::Identity() * 4.0);  // metric size 0.5: unit edges
}

TEST(SmtFront, InitialFrontIsTheBoundaryLoop) {
  const Mesh m = grid2();
  const auto loops = smt::front_loops(m);
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 8u);
  for (HalfedgeH h : loops[0]) {
    const smt::SegmentInfo s = smt::segment_info(m, h);
    EXPECT_NEAR(s.length, 1.0, 1e-12);
    EXPECT_TRUE(m.is_triangle(s.triangle));
    EXPECT_EQ(m.face(h), s.triangle);
    EXPECT_EQ(m.from_node(s.next), m.to_node(h));  // right neighbour starts where h ends
    EXPECT_EQ(m.to_node(s.prev), m.from_node(h));
    EXPECT_EQ(smt::prev_segment(m, s.next), h);
    // Frontal angles (eq. A5): 90° at the corners, 180° at the side midpoints.
    const bool corner_to = m.to_node(h).idx % 2 == 0;
    EXPECT_NEAR(s.angle_to, corner_to ? 0.5 * kPi : kPi, 1e-9);
    EXPECT_NEAR(s.h_value, 0.25, 1e-12);  // eq. 1: 1/max λ = 1/4
  }
  EXPECT_EQ(smt::loop_length(m, loops[0][0], 100), 8);
  EXPECT_TRUE(smt::is_front_node(m, NodeH(0)));
  EXPECT_FALSE(smt::is_front_node(m, NodeH(4)));
}

TEST(SmtFront, QueueOrdersByHValueThenAnglesThenLevel) {
  Mesh m = grid2();
  // A finer metric (smaller H) at node 0: the segments at node 0 pop first.
  m.set_metric(NodeH(0), Mat2::Identity() * 400.0);
  SmtOptions opt;
  smt::FrontQueue q(m, opt);
  const auto loops = smt::front_loops(m);
  for (HalfedgeH h : loops[0]) q.push(h);
  const HalfedgeH first = q.pop();
  ASSERT_TRUE(first.is_valid());
  EXPECT_TRUE(m.from_node(first) == NodeH(0) || m.to_node(first) == NodeH(0));
  // Among equal H, both ends at 90°/180° beat 180°/180°: with a uniform metric the segments
  // at corners come before none; all segments here touch one corner, so the key ties on
  // angles and the half-edge id decides (deterministic).
  Mesh u = grid2();
  smt::FrontQueue q2(u, opt);
  std::vector<HalfedgeH> segs = smt::front_loops(u)[0];
  for (HalfedgeH h : segs) q2.push(h);
  HalfedgeH last;
  for (HalfedgeH h = q2.pop(); h.is_valid(); h = q2.pop()) {
    if (last.is_valid()) {
      EXPECT_LT(last.idx, h.idx) << "ties break on ids";
    }
    last = h;
  }
  // Level option: level beats the key.
  SmtOptions lo;
  lo.selection = BaseSelection::Level;
  smt::FrontQueue q3(m, lo);
  for (HalfedgeH h : segs) {
    const bool at0 = m.from_node(h) == NodeH(0) || m.to_node(h) == NodeH(0);
    q3.set_level(h, at0 ? 1 : 0);
    q3.push(h);
  }
  const HalfedgeH f3 = q3.pop();
  EXPECT_FALSE(m.from_node(f3) == NodeH(0) || m.to_node(f3) == NodeH(0));
}

TEST(SmtClosing, FourSegmentFrontBecomesOneQuad) {
  Mesh m = test::mesh_from({Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}, {{0, 1, 2}, {0, 2, 3}}, {});
  const SmtResult r = convert_to_quads(m);
  EXPECT_EQ(r.status, SmtStatus::Done);
  EXPECT_EQ(m.n_quads(), 1);
  EXPECT_EQ(m.n_triangles(), 0);
  EXPECT_EQ(r.counts.quads_closing, 1);
}

TEST(SmtClosing, SixSegmentFrontBecomesTwoQuads) {
  std::vector<Vec2> p;
  for (int k = 0; k < 6; ++k) p.emplace_back(std::cos(k * kPi / 3), std::sin(k * kPi / 3));
  Mesh m = test::mesh_from(p, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}, {});
  const SmtResult r = convert_to_quads(m);
  EXPECT_EQ(r.status, SmtStatus::Done);
  EXPECT_EQ(m.n_quads(), 2);
  EXPECT_EQ(r.counts.quads_closing, 2);
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  // The two quads share one diagonal between opposite nodes.
  int shared = 0;
  m.for_each_edge([&](EdgeH e) { shared += m.is_boundary(e) ? 0 : 1; });
  EXPECT_EQ(shared, 1);
}

TEST(SmtPost, DoubletRemoved) {
  // Two quads sharing the two edges a–n and n–b around the valence-2 interior node n.
  //   y=3 --- b=2        quads (n, a, x, b) and (n, b, y, a)
  //   |   n   |
  //   a=0 --- x=1
  Mesh m = test::mesh_from({Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(0, 2), Vec2(0.8, 1.2)},
                           {{4, 0, 1, 2}, {4, 2, 3, 0}}, {4});
  const PostResult r = post_process(m, {}, nullptr);
  EXPECT_EQ(r.doublets, 1);
  EXPECT_EQ(m.n_quads(), 1);
  EXPECT_EQ(m.n_nodes(), 4);
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
}

TEST(SmtPost, DiamondCollapsed) {
  // Centre quad (p, r, s, t) with p and s interior of valence 3.
  const std::vector<Vec2> pos{Vec2(3, 0),  Vec2(1, 2), Vec2(-1, 2), Vec2(-3, 0), Vec2(-1, -2),
                              Vec2(1, -2), Vec2(1, 0), Vec2(0, 1),  Vec2(-1, 0), Vec2(0, -1)};
  enum { A, B, C, D, E, F, P, R, S, T };
  Mesh m = test::mesh_from(
      pos, {{P, R, S, T}, {A, B, R, P}, {P, T, F, A}, {R, C, D, S}, {S, D, E, T}, {B, C, R}, {E, F, T}},
      {P, R, S, T});
  const int nf = m.n_faces();
  PostOptions po;
  po.smoothing_passes = 0;
  const PostResult r = post_process(m, po, nullptr);
  EXPECT_EQ(r.diamonds, 1);
  EXPECT_EQ(m.n_faces(), nf - 1);
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
}

TEST(SmtPost, GlobalSmoothingNeverInverts) {
  Mesh m = grid2();
  m.set_uv(NodeH(4), Vec2(0.9, 0.9));  // a badly placed centre (still valid)
  convert_to_quads(m);
  m.for_each_face([&](FaceH f) { EXPECT_TRUE(is_face_valid_uv(m, f)); });
  EXPECT_EQ(m.n_triangles(), 0);
}

}  // namespace
}  // namespace aniquad
