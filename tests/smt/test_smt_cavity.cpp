// Cavity re-quadrangulation on the surface (cavity.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mesher/core/quality.hpp"
#include "mesher/core/surface_check.hpp"
#include "mesher/core/validate.hpp"
#include "mesher/smt/cavity.hpp"
#include "mesher/smt/smt.hpp"
#include "tests/smt/smt_test_util.hpp"
#include "tests/support/random_trimesh_gmsh.hpp"

namespace aniquad {
namespace {

/// The plane's metric, constant: the same at every point.
class ConstantMetric final : public PatchMetric {
 public:
  explicit ConstantMetric(const Mat2& M) : M_(M) {}
  void eval(const Vec2& uv, Vec3* xyz, Mat2* M) const override {
    if (xyz != nullptr) *xyz = Vec3(uv.x(), uv.y(), 0.0);
    if (M != nullptr) *M = M_;
  }

 private:
  Mat2 M_;
};

/// Each node not on the face its own CAD point (test::mesh_from puts them all at t = 0 of one
/// curve, which the check reads as one point), every node at (u, v, 0) on the plane.
Mesh& distinct_cad_points(Mesh& m) {
  m.for_each_node([&](NodeH n) {
    m.set_xyz(n, Vec3(m.uv(n).x(), m.uv(n).y(), 0.0));
    if (m.cls(n).kind != NodeKind::Surface) m.set_cls(n, Classification{NodeKind::Curve, 1, 1.0 * n.idx});
  });
  return m;
}

std::vector<int> bad_faces(const SurfaceCheck& s) {
  std::vector<int> out;
  for (const FaceDefect& d : s.defects) out.push_back(d.face);
  return out;
}

// A tiny CAD face of four boundary nodes, meshed as a ring of four quads round a fifth whose
// edge has collapsed (Pump_Nut.brep's patch 18 at 1/80 of its diagonal): one quad.
TEST(SmtCavity, RingRoundACollapsedQuadBecomesOneQuad) {
  const std::vector<Vec2> p{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.3}, {0.505, 0.3}, {0.6, 0.7}, {0.4, 0.7}};
  const std::vector<std::vector<int>> f{{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}};
  Mesh m = test::mesh_from(p, f, {4, 5, 6, 7});
  distinct_cad_points(m);
  const PlaneXY plane;
  const SurfaceCheck before = check_on_surface(m, &plane);
  ASSERT_EQ(before.count(Defect::CollapsedEdge), 2) << before.summary();  // both sides of 4–5
  const auto bsig = test::boundary_signature(m);
  const ConstantMetric pm(Mat2::Identity());
  EXPECT_EQ(requad_cavities(m, plane, &pm, bad_faces(before)), 1);
  EXPECT_EQ(m.n_faces(), 1);
  EXPECT_EQ(m.n_nodes(), 4);
  EXPECT_TRUE(check_on_surface(m, &plane).ok());
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  EXPECT_EQ(test::boundary_signature(m), bsig);
}

/// The triangle (0,0), (1,0), (0,1) with a boundary node at (x, 0.5) on its third side, meshed
/// as four quads round a fifth whose edge 4–5 has collapsed.
Mesh triangle_with_side_node(double x) {
  const std::vector<Vec2> p{{0, 0},     {1, 0},       {0, 1},     {x, 0.5},
                            {0.3, 0.2}, {0.302, 0.2}, {0.2, 0.4}, {0.1, 0.4}};
  const std::vector<std::vector<int>> f{{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}};
  Mesh m = test::mesh_from(p, f, {4, 5, 6, 7});
  distinct_cad_points(m);
  return m;
}

// A triangular CAD face with a boundary node in the middle of one side (1e-8 out: convex in
// (u,v), as every face must be): its one quad has a corner straight to 2e-8 there, which the
// check counts as the curves' discretisation.
TEST(SmtCavity, StraightCornerBetweenTwoCurveSegmentsIsAccepted) {
  Mesh m = triangle_with_side_node(-1e-8);
  const PlaneXY plane;
  const SurfaceCheck before = check_on_surface(m, &plane);
  ASSERT_FALSE(before.ok());
  const ConstantMetric pm(Mat2::Identity());
  EXPECT_EQ(requad_cavities(m, plane, &pm, bad_faces(before)), 1);
  EXPECT_EQ(m.n_faces(), 1);
  const SurfaceCheck after = check_on_surface(m, &plane);
  EXPECT_TRUE(after.ok()) << after.summary();
  EXPECT_LT(after.min_sj, 1e-6);  // the straight corner
}

// The same face with the side's middle node 1e-5 inside (hammer.brep's patch 22 at 1/40 of its
// diagonal: a curve a hair concave): its one quad folds at that corner and a fan of two quads
// would share two edges, so only a ring of four quads round a fifth is valid. Without the ring
// nothing is re-filled; with it the five quads are valid on the surface, the boundary as it was.
TEST(SmtCavity, ConcaveStraightCornerGetsARingOfQuads) {
  Mesh m = triangle_with_side_node(1e-5);
  const PlaneXY plane;
  const SurfaceCheck before = check_on_surface(m, &plane);
  ASSERT_GT(before.count(Defect::CollapsedEdge), 0) << before.summary();
  const auto bsig = test::boundary_signature(m);
  const auto sig = test::mesh_signature(m);
  const ConstantMetric pm(Mat2::Identity());
  EXPECT_EQ(requad_cavities(m, plane, &pm, bad_faces(before)), 0);
  EXPECT_EQ(test::mesh_signature(m), sig);
  EXPECT_EQ(requad_cavities(m, plane, &pm, bad_faces(before), true), 1);
  EXPECT_EQ(m.n_faces(), 5);
  EXPECT_EQ(m.n_quads(), 5);
  EXPECT_EQ(m.n_nodes(), 8);
  const SurfaceCheck after = check_on_surface(m, &plane);
  EXPECT_TRUE(after.ok()) << after.summary();
  EXPECT_GT(after.min_sj, 0.05);
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  EXPECT_EQ(test::boundary_signature(m), bsig);
  // Once valid, the ring is not tried again: a second call changes nothing.
  const auto sig_after = test::mesh_signature(m);
  EXPECT_EQ(requad_cavities(m, plane, &pm, bad_faces(after), true), 0);
  EXPECT_EQ(test::mesh_signature(m), sig_after);
}

/// The triangle (-w,0), (w,0), (0,1) in the plane, w = 0.1 (an 11° tip), charted with its tip as
/// a collapsed side: r(u,v) = (w u (1 - v), v, 0) on [-1,1] x [0,1] (v = 1 is one point, the
/// pole; u runs along it).
class Wedge final : public Surface {
 public:
  void evaluate(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Vec3> ru,
                std::span<Vec3> rv) const override {
    for (std::size_t i = 0; i < uv.size(); ++i) {
      const double u = uv[i].x(), v = uv[i].y();
      if (!xyz.empty()) xyz[i] = Vec3(kW * u * (1.0 - v), v, 0.0);
      if (!ru.empty()) ru[i] = Vec3(kW * (1.0 - v), 0.0, 0.0);
      if (!rv.empty()) rv[i] = Vec3(-kW * u, 1.0, 0.0);
    }
  }
  static constexpr double kW = 0.1;
};

// The tip of a strip one quad wide at a pole (CrankArm.brep's patch 40 at 1/80 of its
// diagonal: an 11° tip where the BSpline face collapses a side): the tip's quad (T, L1, L2, R1)
// has a straight corner at L1, 1e-5 concave, and the strip's other quad is (L2, L0, R0, R1).
// No filling without new nodes is valid and no ring fits; the ladder (four quads round two
// new nodes, L1 given an edge inside) is, with the pole in one quad. Without the ring's
// budget nothing is re-filled.
TEST(SmtCavity, StripTipAtAPoleGetsALadderOfQuads) {
  const double w = Wedge::kW, e = 1e-6;
  // (x, y) of T, L1, L2, L0, R0, R1; (u, v) = (x / (w (1 - y)), y), the pole at the middle of
  // v = 1.
  const std::vector<Vec2> xy{{0, 1}, {-0.25 * w + e, 0.75}, {-0.5 * w, 0.5}, {-w, 0}, {w, 0}, {0.5 * w, 0.5}};
  std::vector<NodeData> nd(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) {
    nd[i].uv = i == 0 ? Vec2(0, 1) : Vec2(xy[i].x() / (w * (1.0 - xy[i].y())), xy[i].y());
    nd[i].xyz = Vec3(xy[i].x(), xy[i].y(), 0.0);
    nd[i].cls = Classification{NodeKind::Curve, 1, 1.0 * static_cast<double>(i)};
  }
  nd[0].cls = Classification{NodeKind::Vertex, 1, 0.0};
  nd[0].pole = 0;
  const std::vector<std::vector<int>> faces{{0, 1, 2, 5}, {2, 3, 4, 5}};
  Mesh m = Mesh::from_index_faces(nd, faces);
  const Wedge wedge;
  const SurfaceCheck before = check_on_surface(m, &wedge);
  ASSERT_EQ(before.count(Defect::Folded), 1) << before.summary();
  const auto bsig = test::boundary_signature(m);
  const auto sig = test::mesh_signature(m);
  const ConstantMetric pm(Mat2::Identity() * 4.0);
  EXPECT_EQ(requad_cavities(m, wedge, &pm, bad_faces(before)), 0);
  EXPECT_EQ(test::mesh_signature(m), sig);
  EXPECT_EQ(requad_cavities(m, wedge, &pm, bad_faces(before), true), 1);
  EXPECT_EQ(m.n_quads(), 4);
  EXPECT_EQ(m.n_faces(), 4);
  EXPECT_EQ(m.n_nodes(), 8);
  const SurfaceCheck after = check_on_surface(m, &wedge);
  EXPECT_TRUE(after.ok()) << after.summary();
  EXPECT_GT(after.min_sj, 0.05);
  EXPECT_EQ(test::boundary_signature(m), bsig);
  int at_pole = 0, at_l1 = 0;
  m.for_each_face([&](FaceH f) {
    for (const NodeH u : m.face_nodes(f)) at_pole += u.idx == 0, at_l1 += u.idx == 1;
  });
  EXPECT_EQ(at_pole, 1);
  EXPECT_EQ(at_l1, 2);
}

// Three quads round a free node of a hexagonal CAD face, the node dragged out past a corner:
// all three fold; the cavity becomes two quads (or a fan round a new node), valid.
TEST(SmtCavity, FoldedStarIsRefilled) {
  std::vector<Vec2> p;
  for (int k = 0; k < 6; ++k) p.emplace_back(std::cos(k * M_PI / 3.0), std::sin(k * M_PI / 3.0));
  p.emplace_back(0.0, 0.0);
  Mesh m = test::mesh_from(p, {{6, 0, 1, 2}, {6, 2, 3, 4}, {6, 4, 5, 0}}, {6});
  distinct_cad_points(m);
  const PlaneXY plane;
  ASSERT_TRUE(check_on_surface(m, &plane).ok());
  m.set_uv(NodeH(6), Vec2(0.9, 1.2));  // past corner 1
  m.set_xyz(NodeH(6), Vec3(0.9, 1.2, 0.0));
  const SurfaceCheck before = check_on_surface(m, &plane);
  ASSERT_GT(before.count(Defect::Folded), 0);
  const auto bsig = test::boundary_signature(m);
  const ConstantMetric pm(Mat2::Identity());
  EXPECT_EQ(requad_cavities(m, plane, &pm, bad_faces(before)), 1);
  const SurfaceCheck after = check_on_surface(m, &plane);
  EXPECT_TRUE(after.ok()) << after.summary();
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  EXPECT_EQ(test::boundary_signature(m), bsig);
  EXPECT_EQ(m.n_quads(), m.n_faces());
}

// A 3 × 3 grid whose straight sides leave no valid filling with at most one new node: a fold
// there is left as it was (the fold repair's node moves are the remedy), never made worse.
TEST(SmtCavity, NoValidFillingLeavesTheFoldAlone) {
  Mesh m = test::metric_grid(0.1, Vec2(0.0, 0.0), 5);
  distinct_cad_points(m);
  m.set_uv(NodeH(5), m.uv(NodeH(10)) + Vec2(0.02, 0.03));  // past the opposite corner
  m.set_xyz(NodeH(5), Vec3(m.uv(NodeH(5)).x(), m.uv(NodeH(5)).y(), 0.0));
  const PlaneXY plane;
  const SurfaceCheck before = check_on_surface(m, &plane);
  ASSERT_GT(before.count(Defect::Folded), 0);
  const auto sig = test::mesh_signature(m);
  const ConstantMetric pm(m.metric(NodeH(0)));
  EXPECT_EQ(requad_cavities(m, plane, &pm, bad_faces(before)), 0);
  EXPECT_EQ(test::mesh_signature(m), sig);
}

// Without a face to repair nothing changes; a cavity whose loop cannot be filled validly (a
// single quad folded on its own four boundary nodes) is left as it was.
TEST(SmtCavity, NothingToFillLeavesTheMeshUntouched) {
  const std::vector<Vec2> p{{0, 0}, {1, 0}, {0.2, 0.2}, {0, 1}};  // a dart: reflex at node 2
  Mesh m = test::mesh_from(p, {{0, 1, 2, 3}}, {});
  distinct_cad_points(m);
  const PlaneXY plane;
  const SurfaceCheck before = check_on_surface(m, &plane);
  ASSERT_GT(before.count(Defect::Folded), 0);
  const auto sig = test::mesh_signature(m);
  EXPECT_EQ(requad_cavities(m, plane, nullptr, {}), 0);
  EXPECT_EQ(requad_cavities(m, plane, nullptr, bad_faces(before)), 0);
  EXPECT_EQ(test::mesh_signature(m), sig);
}

// The seeded random family (anisotropy up to 50:1) converted to quads: re-filling the cavities
// round its 20 worst faces keeps every mesh valid on the plane, all quads, the boundary as it
// was, and is deterministic.
TEST(SmtCavity, RandomFamilyStaysValid) {
  const PlaneXY plane;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Mesh m = test::random_trimesh(seed, test::random_tri_family(seed));
    ASSERT_EQ(convert_to_quads(m).status, SmtStatus::Done);
    m.compact();
    std::vector<std::pair<double, int>> worst;
    m.for_each_face([&](FaceH f) { worst.emplace_back(scaled_jacobian(m, f), f.idx); });
    std::sort(worst.begin(), worst.end());
    std::vector<int> faces;
    for (std::size_t k = 0; k < worst.size() && k < 20; ++k) faces.push_back(worst[k].second);
    const auto bsig = test::boundary_signature(m);
    const SurfaceCheck s0 = check_on_surface(m, &plane);
    EXPECT_TRUE(validate(m).ok()) << "before: " << validate(m).summary();
    Mesh again = m;
    const int n = requad_cavities(m, plane, nullptr, faces);
    EXPECT_EQ(requad_cavities(again, plane, nullptr, faces), n);
    EXPECT_EQ(test::mesh_signature(again), test::mesh_signature(m));
    EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
    EXPECT_EQ(m.n_triangles(), 0);
    EXPECT_EQ(test::boundary_signature(m), bsig);
    const SurfaceCheck s = check_on_surface(m, &plane);
    for (int k = 0; k < kDefectKinds; ++k)
      EXPECT_LE(s.n_by_kind[static_cast<std::size_t>(k)], s0.n_by_kind[static_cast<std::size_t>(k)])
          << s.summary() << " (before: " << s0.summary() << ")";
  }
}

}  // namespace
}  // namespace aniquad
