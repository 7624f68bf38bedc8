// Edge collapse and node deletion: resulting connectivity and every refusal reason.
#include <gtest/gtest.h>

#include "mesher/core/ops.hpp"
#include "mesher/core/validate.hpp"
#include "tests/support/random_grid.hpp"
#include "tests/support/tiny_meshes.hpp"

namespace aniquad {
namespace {

using test::canonical_faces;
using test::make_mesh;
using test::neighbours;
using Faces = std::vector<std::vector<int>>;

HalfedgeH he(const Mesh& m, int a, int b) {
  const HalfedgeH h = m.find_halfedge(NodeH(a), NodeH(b));
  EXPECT_TRUE(h.is_valid()) << "no edge " << a << "-" << b;
  return h;
}

void expect_valid(const Mesh& m) {
  const auto rep = validate(m);
  EXPECT_TRUE(rep.ok()) << rep.summary();
}

// A triangle a(0)-b(1)-x(2) with z(3) inside it, w(4) below a-b, e(5) right of b; b is interior
// and a, b, x are pairwise joined without (a,b,x) being a face: collapsing a-b pinches.
Mesh separating_triangle() {
  return make_mesh({{0, 0}, {1, 0}, {0.5, 1}, {0.5, 0.3}, {0.5, -1}, {2, 0}},
                   {{0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {1, 5, 2}, {1, 4, 5}, {1, 0, 4}});
}

// Centre 4 with four triangles around it, p0..p3 = nodes 0..3 counter-clockwise.
Mesh diamond(const Vec2& p0, const Vec2& p1, const Vec2& p2, const Vec2& p3, const Vec2& c) {
  return make_mesh({p0, p1, p2, p3, c}, {{4, 0, 1}, {4, 1, 2}, {4, 2, 3}, {4, 3, 0}});
}

TEST(OpsCollapse, FanCentreIntoBoundaryNode) {
  Mesh m = test::hexagon_fan();
  test::classify_by_boundary(m);
  const HalfedgeH h = he(m, 1, 0);  // b = 0 (the centre) merges into a = 1
  ASSERT_EQ(check_collapse(m, h, m.uv(NodeH(1))), OpStatus::Ok);
  const Vec2 at = m.uv(NodeH(1));
  EXPECT_EQ(apply_collapse(m, h, at), NodeH(1));
  EXPECT_TRUE(m.is_deleted(NodeH(0)));
  EXPECT_EQ(m.uv(NodeH(1)), at);
  EXPECT_EQ(canonical_faces(m), (Faces{{1, 2, 3}, {1, 3, 4}, {1, 4, 5}, {1, 5, 6}}));
  EXPECT_EQ(neighbours(m, NodeH(1)), (std::vector<int>{2, 3, 4, 5, 6}));
  EXPECT_EQ(neighbours(m, NodeH(4)), (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(m.n_edges(), 9);
  expect_valid(m);
}

TEST(OpsCollapse, InteriorEdgeMovesToMidpoint) {
  Mesh m = test::tri_grid(4, 4);
  test::classify_by_boundary(m);
  // Nodes 6 (0.25,0.25) and 12 (0.5,0.5) are interior and joined by a grid diagonal.
  const std::vector<int> n6 = neighbours(m, NodeH(6)), n12 = neighbours(m, NodeH(12));
  const HalfedgeH h = he(m, 6, 12);
  const Vec2 mid = 0.5 * (m.uv(NodeH(6)) + m.uv(NodeH(12)));
  ASSERT_EQ(check_collapse(m, h, mid), OpStatus::Ok);
  const NodeH a = apply_collapse(m, h, mid);
  EXPECT_EQ(a, NodeH(6));
  EXPECT_EQ(m.uv(a), mid);
  EXPECT_TRUE(m.is_deleted(NodeH(12)));
  // The survivor is joined to the union of both rings, less the two ends.
  std::vector<int> expect;
  for (int x : n6)
    if (x != 12) expect.push_back(x);
  for (int x : n12)
    if (x != 6 && std::find(expect.begin(), expect.end(), x) == expect.end()) expect.push_back(x);
  std::sort(expect.begin(), expect.end());
  EXPECT_EQ(neighbours(m, a), expect);
  EXPECT_EQ(m.n_faces(), 30);
  for (FaceH f : m.faces_around(a)) EXPECT_GT(face_area_uv(m, f), 0.0);
  expect_valid(m);
}

TEST(OpsCollapse, SplitThenCollapseRestores) {
  Mesh m = test::random_grid({.seed = 3, .nx = 5, .ny = 5, .n_flips = 40});
  const Mesh before = m;
  int n_done = 0;
  for (int i = 0; i < m.n_edges_allocated() && n_done < 10; ++i) {
    const EdgeH e(i);
    if (m.is_deleted(e) || m.is_boundary(e)) continue;
    const NodeH a = m.from_node(Mesh::halfedge(e, 0));
    NodeData d;
    d.uv = 0.5 * (m.uv(a) + m.uv(m.to_node(Mesh::halfedge(e, 0))));
    if (check_split(m, e, d.uv) != OpStatus::Ok) continue;
    const NodeH p = apply_split(m, e, d);
    const HalfedgeH back = m.find_halfedge(a, p);
    ASSERT_EQ(check_collapse(m, back, m.uv(a)), OpStatus::Ok);
    apply_collapse(m, back, m.uv(a));
    ASSERT_EQ(test::mesh_difference(m, before), "") << "edge " << i;
    ++n_done;
  }
  EXPECT_EQ(n_done, 10);
}

TEST(OpsCollapse, Refusals) {
  Mesh m = test::hexagon_fan();
  test::classify_by_boundary(m);
  EXPECT_EQ(check_collapse(m, HalfedgeH(-1), Vec2::Zero()), OpStatus::Deleted);
  EXPECT_EQ(check_collapse(m, he(m, 1, 2), m.uv(NodeH(1))), OpStatus::BoundaryEdge);
  EXPECT_EQ(check_collapse(m, he(m, 0, 1), m.uv(NodeH(0))), OpStatus::BoundaryNode);  // b on the boundary
  EXPECT_EQ(check_collapse(m, he(m, 1, 0), Vec2(0.5, 0.0)), OpStatus::BoundaryNode);  // a fixed but moved
  EXPECT_EQ(check_collapse(m, he(m, 1, 0), Vec2(0.5, 0.0)), OpStatus::BoundaryNode);
  Mesh curve = test::hexagon_fan();  // an interior node classified on a curve is fixed too
  test::classify_by_boundary(curve);
  curve.set_cls(NodeH(0), {NodeKind::Curve, 7, 0.0});
  EXPECT_EQ(check_collapse(curve, he(curve, 1, 0), curve.uv(NodeH(1))), OpStatus::BoundaryNode);

  Mesh pinch = separating_triangle();
  EXPECT_EQ(check_collapse(pinch, he(pinch, 0, 1), pinch.uv(NodeH(0))), OpStatus::LinkCondition);

  Mesh grid = test::tri_grid(4, 4);
  test::classify_by_boundary(grid);
  EXPECT_EQ(check_collapse(grid, he(grid, 6, 12), Vec2(3.0, 3.0)), OpStatus::WouldInvert);
  EXPECT_THROW(apply_collapse(grid, he(grid, 6, 12), Vec2(3.0, 3.0)), std::logic_error);

  // Triangles beside the edge must be triangles: an interior node next to a quad.
  Mesh mixed = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, -0.5}},
                         {{0, 5, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
  EXPECT_EQ(check_collapse(mixed, he(mixed, 1, 4), mixed.uv(NodeH(1))), OpStatus::NotTriangles);
  EXPECT_EQ(check_collapse(mixed, he(mixed, 2, 4), mixed.uv(NodeH(2))), OpStatus::Ok);
}

TEST(OpsCollapse, ReattachesQuadAroundRemovedNode) {
  Mesh mixed = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, -0.5}},
                         {{0, 5, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
  apply_collapse(mixed, he(mixed, 2, 4), mixed.uv(NodeH(2)));
  EXPECT_EQ(canonical_faces(mixed), (Faces{{0, 2, 3}, {0, 5, 1, 2}}));
  EXPECT_EQ(mixed.n_quads(), 1);
  expect_valid(mixed);
}

TEST(OpsDeleteNode, ThreeTriangles) {
  Mesh m = make_mesh({{0, 0}, {1, 0}, {0, 1}, {0.3, 0.3}}, {{3, 0, 1}, {3, 1, 2}, {3, 2, 0}});
  ASSERT_EQ(check_delete_node(m, NodeH(3)), OpStatus::Ok);
  const auto faces = apply_delete_node(m, NodeH(3));
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_TRUE(m.is_deleted(NodeH(3)));
  EXPECT_EQ(canonical_faces(m), (Faces{{0, 1, 2}}));
  EXPECT_EQ(m.n_edges(), 3);
  EXPECT_EQ(neighbours(m, NodeH(0)), (std::vector<int>{1, 2}));
  expect_valid(m);
}

TEST(OpsDeleteNode, FourTrianglesShorterDiagonalInTheMetric) {
  Mesh iso = diamond({1, 0}, {0, 2}, {-1, 0}, {0, -2}, {0, 0});
  ASSERT_EQ(check_delete_node(iso, NodeH(4)), OpStatus::Ok);
  apply_delete_node(iso, NodeH(4));  // 0–2 (length 2) beats 1–3 (length 4)
  EXPECT_EQ(canonical_faces(iso), (Faces{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_TRUE(iso.find_halfedge(NodeH(0), NodeH(2)).is_valid());
  expect_valid(iso);

  Mesh aniso = diamond({1, 0}, {0, 2}, {-1, 0}, {0, -2}, {0, 0});
  Mat2 M;  // horizontal unit length 1, vertical 1/4: 0–2 measures 2, 1–3 measures 1
  M << 1.0, 0.0, 0.0, 1.0 / 16.0;
  aniso.for_each_node([&](NodeH n) { aniso.set_metric(n, M); });
  apply_delete_node(aniso, NodeH(4));
  EXPECT_EQ(canonical_faces(aniso), (Faces{{0, 1, 3}, {1, 2, 3}}));
  expect_valid(aniso);

  // Ties break on node ids: the diagonal with the smaller id (0–2) wins.
  Mesh tie = diamond({1, 0}, {0, 1}, {-1, 0}, {0, -1}, {0, 0});
  apply_delete_node(tie, NodeH(4));
  EXPECT_TRUE(tie.find_halfedge(NodeH(0), NodeH(2)).is_valid());
}

TEST(OpsDeleteNode, FallsBackWhenTheShorterDiagonalFolds) {
  // The ring is reflex at p1 = (0,-0.1), so 0–2 leaves the ring although it is shorter in M.
  Mesh m = diamond({1, 0}, {0, -0.1}, {-1, 0}, {0, -1}, {0, -0.3});
  Mat2 M;
  M << 0.01, 0.0, 0.0, 1.0;
  m.for_each_node([&](NodeH n) { m.set_metric(n, M); });
  ASSERT_EQ(check_delete_node(m, NodeH(4)), OpStatus::Ok);
  apply_delete_node(m, NodeH(4));
  EXPECT_EQ(canonical_faces(m), (Faces{{0, 1, 3}, {1, 2, 3}}));
  expect_valid(m);
}

TEST(OpsDeleteNode, Refusals) {
  Mesh fan = test::hexagon_fan();
  test::classify_by_boundary(fan);
  EXPECT_EQ(check_delete_node(fan, NodeH(0)), OpStatus::WrongValence);
  EXPECT_EQ(check_delete_node(fan, NodeH(1)), OpStatus::BoundaryNode);
  EXPECT_EQ(check_delete_node(fan, NodeH(42)), OpStatus::Deleted);
  Mesh mixed = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, -0.5}},
                         {{0, 5, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
  EXPECT_EQ(check_delete_node(mixed, NodeH(4)), OpStatus::NotTriangles);
  Mesh d = diamond({1, 0}, {0, 2}, {-1, 0}, {0, -2}, {0, 0});
  d.set_cls(NodeH(4), {NodeKind::Vertex, 3, 0.0});
  EXPECT_EQ(check_delete_node(d, NodeH(4)), OpStatus::BoundaryNode);
  EXPECT_THROW(apply_delete_node(d, NodeH(4)), std::logic_error);
}

}  // namespace
}  // namespace aniquad
