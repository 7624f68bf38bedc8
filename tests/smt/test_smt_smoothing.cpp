// The local smoothing formulas on the paper's Fig. 13 / Fig. 15 configurations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesher/core/metric.hpp"
#include "mesher/smt/smoothing.hpp"

namespace aniquad {
namespace {

Mesh make(const std::vector<Vec2>& p, const std::vector<std::vector<int>>& f, const Mat2& M, int free_node) {
  std::vector<NodeData> nd(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    nd[i].uv = p[i];
    nd[i].M = M;
    nd[i].cls = static_cast<int>(i) == free_node ? Classification{} : Classification{NodeKind::Curve, 1, 0.0};
  }
  return Mesh::from_index_faces(nd, f);
}

// Fig. 13: one quad, the floating node I displaced; iterating eq. 5 brings it to the corner
// that makes the quad a unit square in the metric.
TEST(SmtSmoothing, FloatingNodeConvergesToIdealPosition) {
  for (const Mat2& M : {Mat2(Mat2::Identity()), metric::from_sizes(Vec2(1, 0), 2.0, 0.5)}) {
    const double hx = 1.0 / std::sqrt(M(0, 0)), hy = 1.0 / std::sqrt(M(1, 1));
    Mesh m = make({Vec2(0.3 * hx, 0.25 * hy), Vec2(hx, 0), Vec2(hx, hy), Vec2(0, hy)}, {{0, 1, 2, 3}}, M, 0);
    const NodeH i(0);
    const FaceH q(0);
    std::vector<double> err;
    for (int it = 0; it < 20; ++it) {
      m.set_uv(i, smt::floating_target(m, i, q, 0.5));
      err.push_back(std::hypot(m.uv(i).x() / hx, m.uv(i).y() / hy));
    }
    EXPECT_LT(err[4], 0.05) << "within a few iterations";
    EXPECT_LT(err.back(), 1e-6);
    EXPECT_LT(err[1], err[0]);
  }
}

// Fig. 15: two quads sharing the edge I–J; the row node makes them two rectangles.
TEST(SmtSmoothing, RowNodeMakesTwoRectangles) {
  const Mat2 M = Mat2::Identity();
  //  3---4---5
  //  | 0 | 1 |      node 4 (I) displaced, J = node 1
  //  0---1---2
  Mesh m = make({Vec2(-1, 0), Vec2(0, 0), Vec2(1, 0), Vec2(-1, 1), Vec2(0.3, 1.4), Vec2(1, 1)},
                {{0, 1, 4, 3}, {1, 2, 5, 4}}, M, 4);
  const NodeH i(4), j(1);
  double prev = 1e9;
  for (int it = 0; it < 60; ++it) {
    m.set_uv(i, smt::row_target(m, i, j, FaceH(0), FaceH(1)));
    const double e = (m.uv(i) - Vec2(0, 1)).norm();
    EXPECT_LE(e, prev + 1e-12) << "monotone at iteration " << it;
    prev = e;
  }
  EXPECT_LT(prev, 0.02);
  // Both quads are (nearly) rectangles: every metric angle within 2° of 90°.
  for (int f = 0; f < 2; ++f) {
    const auto ns = m.face_nodes(FaceH(f));
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(smt::mangle(m, ns[k], ns[(k + 1) % 4], ns[(k + 3) % 4]), 0.5 * std::numbers::pi, 0.035);
  }
}

// Eq. 10 on a symmetric fan: the weighted centroid of the elements pulls a displaced centre
// node back towards the middle.
TEST(SmtSmoothing, AreaWeightedPullsToCentroid) {
  std::vector<Vec2> p{Vec2(0.2, 0.1)};
  std::vector<std::vector<int>> f;
  for (int k = 0; k < 6; ++k) {
    const double a = k * std::numbers::pi / 3;
    p.emplace_back(std::cos(a), std::sin(a));
    f.push_back({0, 1 + k, 1 + (k + 1) % 6});
  }
  Mesh m = make(p, f, Mat2::Identity(), 0);
  const Vec2 t = smt::area_target(m, NodeH(0));
  EXPECT_LT(t.norm(), 0.7 * m.uv(NodeH(0)).norm());
  EXPECT_EQ(smt::node_role(m, NodeH(0)).role, smt::NodeRole::Other);
}

// A move that would invert an element is refused: the node stays or moves area-weighted, and
// no element is ever inverted.
TEST(SmtSmoothing, InvertingMoveRefused) {
  // A floating node whose eq. 5 target lies beyond a neighbouring triangle's edge.
  Mesh m = make({Vec2(0.2, 0.2), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1), Vec2(0.3, 0.05), Vec2(0.05, 0.3)},
                {{0, 1, 2, 3}, {0, 4, 1}, {0, 3, 5}, {0, 5, 4}}, metric::from_sizes(Vec2(1, 0), 5.0, 5.0), 0);
  SmtOptions o;
  SmtCounts cnt;
  smt::Ctx c{m, &o, nullptr, cnt, {}, {}, {}};
  const Vec2 target = smt::floating_target(m, NodeH(0), FaceH(0), 0.5);
  ASSERT_FALSE(smt::star_valid_with(m, NodeH(0), target)) << "the configuration must provoke the rule";
  smt::smooth_node(c, NodeH(0), smt::NodeRole::Floating);
  m.for_each_face([&](FaceH f) { EXPECT_TRUE(is_face_valid_uv(m, f)); });
  EXPECT_GE(cnt.smooth_rejected, 1);
}

// The guarded move (smooth_node's GuardStar) on fans of 6 and of 40 triangles: the displaced
// centre moves towards the middle, every element stays valid and the star's worst metric
// corner (star_quality, walked afresh) does not get worse.
TEST(SmtSmoothing, GuardedMoveOnSmallAndLargeStars) {
  for (const int n : {6, 40}) {
    std::vector<Vec2> p{Vec2(0.12, 0.05)};
    std::vector<std::vector<int>> f;
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * k * std::numbers::pi / n;
      p.emplace_back(std::cos(a), std::sin(a));
      f.push_back({0, 1 + k, 1 + (k + 1) % n});
    }
    const Mat2 M = metric::from_sizes(Vec2(1, 0), 0.5, 0.25);
    Mesh m = make(p, f, M, 0);
    SmtOptions o;
    ASSERT_TRUE(o.guarded_smoothing);
    SmtCounts cnt;
    smt::Ctx c{m, &o, nullptr, cnt, {}, {}, {}};
    const NodeH i(0);
    const Vec2 p0 = m.uv(i);
    const double q0 = smt::star_quality(m, i, p0);
    ASSERT_TRUE(smt::smooth_node(c, i, smt::NodeRole::Other)) << n << " triangles";
    EXPECT_LT(m.uv(i).norm(), 0.8 * p0.norm()) << n;
    EXPECT_GE(smt::star_quality(m, i, m.uv(i)), q0) << n;
    m.for_each_face([&](FaceH g) { EXPECT_TRUE(is_face_valid_uv(m, g)) << n; });
    EXPECT_EQ(cnt.smooth_area, 1) << n;
  }
}

}  // namespace
}  // namespace aniquad
