// Edge swap and edge division: resulting connectivity and every refusal reason.
#include <gtest/gtest.h>

#include "mesher/core/ops.hpp"
#include "mesher/core/validate.hpp"
#include "tests/support/random_grid.hpp"

namespace aniquad {
namespace {

using test::canonical_faces;
using test::make_mesh;
using test::neighbours;
using Faces = std::vector<std::vector<int>>;

EdgeH edge_of(const Mesh& m, int a, int b) {
  const HalfedgeH h = m.find_halfedge(NodeH(a), NodeH(b));
  EXPECT_TRUE(h.is_valid()) << "no edge " << a << "-" << b;
  return Mesh::edge(h);
}

// 3---2
// | / |
// 0---1
Mesh square() {
  return make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 2}, {0, 2, 3}});
}

// Outer triangle 0,1,2 with node 3 inside, joined to all three.
Mesh valence3() {
  return make_mesh({{0, 0}, {1, 0}, {0, 1}, {0.3, 0.3}}, {{3, 0, 1}, {3, 1, 2}, {3, 2, 0}});
}

// A quad 0,1,2,3 and a triangle 0,2... sharing edge 1-2: a triangle (1,4,2) beside a quad.
Mesh quad_and_triangle() {
  return make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0.5}}, {{0, 1, 2, 3}, {1, 4, 2}});
}

TEST(OpsSwap, SquareDiagonalFlips) {
  Mesh m = square();
  const EdgeH e = edge_of(m, 0, 2);
  ASSERT_EQ(check_swap(m, e), OpStatus::Ok);
  const EdgeH ne = apply_swap(m, e);
  const HalfedgeH h = Mesh::halfedge(ne, 0);
  const std::vector<int> ends{std::min(m.from_node(h).idx, m.to_node(h).idx),
                              std::max(m.from_node(h).idx, m.to_node(h).idx)};
  EXPECT_EQ(ends, (std::vector<int>{1, 3}));
  EXPECT_TRUE(m.is_deleted(e));
  EXPECT_FALSE(m.find_halfedge(NodeH(0), NodeH(2)).is_valid());
  EXPECT_EQ(canonical_faces(m), (Faces{{0, 1, 3}, {1, 2, 3}}));
  EXPECT_EQ(neighbours(m, NodeH(0)), (std::vector<int>{1, 3}));
  EXPECT_EQ(neighbours(m, NodeH(1)), (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(neighbours(m, NodeH(3)), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(m.n_edges(), 5);
  EXPECT_FALSE(m.is_boundary(ne));
  const auto rep = validate(m);
  EXPECT_TRUE(rep.ok()) << rep.summary();
}

TEST(OpsSwap, SwapTwiceRestores) {
  Mesh m = test::random_grid({.seed = 7, .nx = 5, .ny = 5});
  const Mesh before = m;
  int n_done = 0;
  for (int i = 0; i < m.n_edges_allocated() && n_done < 10; ++i) {
    const EdgeH e(i);
    if (check_swap(m, e) != OpStatus::Ok) continue;
    const EdgeH ne = apply_swap(m, e);
    ASSERT_EQ(check_swap(m, ne), OpStatus::Ok);
    apply_swap(m, ne);
    ASSERT_EQ(test::mesh_difference(m, before), "") << "edge " << i;
    ++n_done;
  }
  EXPECT_EQ(n_done, 10);
}

TEST(OpsSwap, Refusals) {
  Mesh m = square();
  EXPECT_EQ(check_swap(m, edge_of(m, 0, 1)), OpStatus::BoundaryEdge);
  EXPECT_EQ(check_swap(m, EdgeH(99)), OpStatus::Deleted);
  const EdgeH e = edge_of(m, 0, 2);
  apply_swap(m, e);
  EXPECT_EQ(check_swap(m, e), OpStatus::Deleted);

  Mesh v3 = valence3();  // swapping 3-0 would create 1-2, which is already there
  EXPECT_EQ(check_swap(v3, edge_of(v3, 3, 0)), OpStatus::EdgeExists);

  Mesh qt = quad_and_triangle();
  EXPECT_EQ(check_swap(qt, edge_of(qt, 1, 2)), OpStatus::NotTriangles);

  Mesh dart = square();  // node 2 pulled inside: the quad 0,1,2,3 is reflex at 2
  dart.set_uv(NodeH(2), Vec2(0.4, 0.4));
  EXPECT_EQ(check_swap(dart, edge_of(dart, 0, 2)), OpStatus::NotConvex);
  Mesh flat = square();  // 1, 2, 3 on a line: a straight (180°) corner is not strictly convex
  flat.set_uv(NodeH(2), Vec2(0.5, 0.5));
  EXPECT_EQ(check_swap(flat, edge_of(flat, 0, 2)), OpStatus::NotConvex);
  EXPECT_THROW(apply_swap(flat, edge_of(flat, 0, 2)), std::logic_error);
}

TEST(OpsSplit, SquareDiagonalDivides) {
  Mesh m = square();
  const EdgeH e = edge_of(m, 0, 2);
  ASSERT_EQ(check_split(m, e, Vec2(0.5, 0.5)), OpStatus::Ok);
  NodeData d;
  d.uv = Vec2(0.5, 0.5);
  const NodeH p = apply_split(m, e, d);
  EXPECT_EQ(p.idx, 4);
  EXPECT_EQ(m.uv(p), Vec2(0.5, 0.5));
  EXPECT_FALSE(m.is_boundary(p));
  EXPECT_EQ(neighbours(m, p), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(neighbours(m, NodeH(0)), (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(neighbours(m, NodeH(2)), (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(neighbours(m, NodeH(1)), (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(canonical_faces(m), (Faces{{0, 1, 4}, {0, 4, 3}, {1, 2, 4}, {2, 3, 4}}));
  EXPECT_EQ(m.n_edges(), 8);
  EXPECT_EQ(m.valence(p), 4);
  const auto rep = validate(m);
  EXPECT_TRUE(rep.ok()) << rep.summary();
}

TEST(OpsSplit, Refusals) {
  Mesh m = square();
  EXPECT_EQ(check_split(m, edge_of(m, 0, 1), Vec2(0.5, 0.0)), OpStatus::BoundaryEdge);
  EXPECT_EQ(check_split(m, EdgeH(-1), Vec2(0.5, 0.0)), OpStatus::Deleted);
  EXPECT_EQ(check_split(m, edge_of(m, 0, 2), Vec2(2.0, 2.0)), OpStatus::WouldInvert);
  EXPECT_EQ(check_split(m, edge_of(m, 0, 2), Vec2(1.0, 0.5)), OpStatus::WouldInvert);  // on a side
  Mesh qt = quad_and_triangle();
  EXPECT_EQ(check_split(qt, edge_of(qt, 1, 2), Vec2(1.0, 0.5)), OpStatus::NotTriangles);
  NodeData curve_node;
  curve_node.uv = Vec2(0.5, 0.5);
  curve_node.cls.kind = NodeKind::Curve;
  EXPECT_THROW(apply_split(m, edge_of(m, 0, 2), curve_node), std::logic_error);
  EXPECT_EQ(m.n_nodes(), 4);
}

}  // namespace
}  // namespace aniquad
