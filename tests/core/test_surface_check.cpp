// check_on_surface(): a valid grid passes; a fold on the surface, a collapsed edge, and two
// faces on the same CAD nodes (a seam or pole identified) are each found and named.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>

#include "mesher/core/surface_check.hpp"
#include "tests/support/tiny_meshes.hpp"

namespace aniquad {
namespace {

// quad_grid with every node's metric I / h² (edges of metric length 1 for h = 1/n).
Mesh unit_grid(int n) {
  Mesh m = test::quad_grid(n, n);
  m.for_each_node([&](NodeH v) {
    m.set_metric(v, Mat2::Identity() * n * n);
    m.set_xyz(v, Vec3(m.uv(v).x(), m.uv(v).y(), 0.0));
  });
  return m;
}

NodeH node_at(const Mesh& m, const Vec2& p) {
  NodeH out;
  m.for_each_node([&](NodeH v) {
    if ((m.uv(v) - p).norm() < 1e-12) out = v;
  });
  return out;
}

TEST(SurfaceCheck, ValidGridPasses) {
  const Mesh m = unit_grid(4);
  const PlaneXY plane;
  const SurfaceCheck c = check_on_surface(m, &plane);
  EXPECT_TRUE(c.ok()) << c.summary();
  EXPECT_EQ(c.n_faces, 16);
  EXPECT_NEAR(c.min_sj, 1.0, 1e-12);
  EXPECT_TRUE(check_on_surface(m, nullptr).ok());
}

TEST(SurfaceCheck, FoldOnTheSurfaceIsFoundThoughTheChartIsValid) {
  Mesh m = unit_grid(4);
  // (u,v) untouched, the node's 3D point thrown across its neighbours: folded on the surface.
  const NodeH v = node_at(m, Vec2(0.5, 0.5));
  m.set_xyz(v, Vec3(1.5, 0.5, 0.0));
  const PlaneXY plane;
  const SurfaceCheck c = check_on_surface(m, &plane);
  EXPECT_GT(c.count(Defect::Folded), 0);
  EXPECT_LT(c.min_sj, 0.0);
  for (const FaceDefect& d : c.defects) EXPECT_EQ(d.what, Defect::Folded);
  EXPECT_TRUE(check_on_surface(m, nullptr).ok()) << "in (u,v) the grid is valid";
}

TEST(SurfaceCheck, CollapsedEdgeIsFoundTheCornersDoNotShowIt) {
  Mesh m = unit_grid(4);
  // The node almost onto its right neighbour: the two quads that share the edge become
  // triangles with a doubled node (edge 0.02 of the unit, opposite edges about 1).
  const NodeH v = node_at(m, Vec2(0.5, 0.5));
  m.set_uv(v, Vec2(0.745, 0.5));
  m.set_xyz(v, Vec3(0.745, 0.5, 0.0));
  const PlaneXY plane;
  const SurfaceCheck c = check_on_surface(m, &plane);
  EXPECT_EQ(c.count(Defect::CollapsedEdge), 2) << c.summary();
  EXPECT_EQ(c.count(Defect::Folded), 0);
  for (const FaceDefect& d : c.defects) EXPECT_NEAR(d.value, 0.02, 1e-9);
}

TEST(SurfaceCheck, FacesOnTheSameCadNodesAreDuplicates) {
  // Two unit squares apart in (u,v) whose corners are the same four CAD points (what a pole
  // on a seam gave): on the surface they are one quad twice.
  std::vector<NodeData> nodes;
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k < 4; ++k) {
      NodeData d;
      const Vec2 c(k == 1 || k == 2 ? 1.0 : 0.0, k >= 2 ? 1.0 : 0.0);
      d.uv = c + Vec2(3.0 * s, 0.0);
      d.xyz = Vec3(c.x(), c.y(), 0.0);
      d.cls = {NodeKind::Vertex, k + 1, 0.0};
      nodes.push_back(d);
    }
  const std::vector<std::vector<int>> faces{{0, 1, 2, 3}, {4, 5, 6, 7}};
  const Mesh m = Mesh::from_index_faces(nodes, faces);
  const PlaneXY plane;
  const SurfaceCheck c = check_on_surface(m, &plane);
  EXPECT_EQ(c.count(Defect::DuplicateFace), 2);
  EXPECT_EQ(c.count(Defect::SharedEdges), 2);
  EXPECT_EQ(c.count(Defect::NonManifoldEdge), 2);  // each edge twice in the same direction
  EXPECT_EQ(c.n_bad_faces(), 2);
  EXPECT_NE(c.summary().find("2 duplicate"), std::string::npos) << c.summary();
}

// A quad twisted into an arrowhead in its own plane (one of Motor-c's one-quad faces between a
// fillet and a plane at 3.6): every corner agrees with a surface normal that turns with it, but
// one corner turns against the quad's own vector area — folded, as a solver's element normal
// turns over inside it. A convex quad passes with its plain corner sine.
TEST(SurfaceCheck, TwistedQuadIsFoldedAgainstItsOwnNormal) {
  const std::array<Vec3, 4> p{Vec3(11.167, -1.818, -36.0), Vec3(11.379, -2.727, -35.0),
                              Vec3(10.417, -2.0, -35.0), Vec3(10.183, -2.0, -35.0)};
  const Vec3 area = face_vector_area(p);
  double worst = 1.0;
  for (int j = 0; j < 4; ++j) {
    const Vec3 e1 = p[(j + 1) % 4] - p[j], e2 = p[(j + 3) % 4] - p[j];
    const Vec3 surface_normal = e1.cross(e2);  // the surface turning with the corner
    EXPECT_GT(e1.cross(e2).dot(surface_normal), 0.0);
    worst = std::min(worst, corner_sine_on_surface(e1, e2, surface_normal, area));
  }
  EXPECT_NEAR(worst, -0.289, 1e-3);  // the corner at p[2], as the pipeline names it
  const std::array<Vec3, 4> sq{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  EXPECT_NEAR(corner_sine_on_surface(sq[1] - sq[0], sq[3] - sq[0], Vec3(0, 0, 1), face_vector_area(sq)), 1.0,
              1e-12);
  EXPECT_EQ(corner_sine_on_surface(Vec3::Zero(), sq[3] - sq[0], Vec3(0, 0, 1), face_vector_area(sq)), -1.0);
}

}  // namespace
}  // namespace aniquad
