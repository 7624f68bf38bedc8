// Edge recovery and quad merging: resulting connectivity and every refusal reason.
#include <gtest/gtest.h>

#include "mesher/core/ops.hpp"
#include "mesher/core/ops_recover.hpp"
#include "mesher/core/validate.hpp"
#include "tests/support/random_grid.hpp"
#include "tests/support/tiny_meshes.hpp"

namespace aniquad {
namespace {

using test::canonical_faces;
using test::make_mesh;
using test::neighbours;
using Faces = std::vector<std::vector<int>>;

void expect_valid(const Mesh& m) {
  const auto rep = validate(m);
  EXPECT_TRUE(rep.ok()) << rep.summary();
}

bool properly_crosses(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double s1 = signed_area(a, b, c), s2 = signed_area(a, b, d);
  const double s3 = signed_area(c, d, a), s4 = signed_area(c, d, b);
  return s1 * s2 < 0 && s3 * s4 < 0;
}

int n_crossing(const Mesh& m, NodeH a, NodeH b) {
  int n = 0;
  m.for_each_edge([&](EdgeH e) {
    const HalfedgeH h = Mesh::halfedge(e, 0);
    if (properly_crosses(m.uv(a), m.uv(b), m.uv(m.from_node(h)), m.uv(m.to_node(h)))) ++n;
  });
  return n;
}

Mesh classified_grid(int nx, int ny) {
  Mesh m = test::tri_grid(nx, ny);
  test::classify_by_boundary(m);
  return m;
}

TEST(OpsRecover, AcrossAGrid) {
  Mesh m = classified_grid(4, 4);
  const NodeH a(0), b(23);  // (0,0) to (0.75,1): through no other node
  ASSERT_GT(n_crossing(m, a, b), 3);
  const RecoverResult r = recover_edge(m, a, b);
  ASSERT_EQ(r.status, OpStatus::Ok);
  EXPECT_GT(r.n_swaps, 0);
  const HalfedgeH h = Mesh::halfedge(r.edge, 0);
  EXPECT_EQ(std::minmax(m.from_node(h), m.to_node(h)), std::minmax(a, b));
  EXPECT_EQ(n_crossing(m, a, b), 0);
  EXPECT_EQ(m.n_faces(), 32);
  expect_valid(m);
  const RecoverResult again = recover_edge(m, a, b);  // already there: no swap
  EXPECT_EQ(again.status, OpStatus::Ok);
  EXPECT_EQ(again.n_swaps, 0);
  EXPECT_EQ(again.edge, r.edge);
}

TEST(OpsRecover, RecoverThenUndoRestores) {
  Mesh m = test::random_grid({.seed = 11, .nx = 7, .ny = 7, .n_flips = 100});
  const Mesh before = m;
  int n_done = 0;
  test::Rng rng(11);
  for (int k = 0; k < 200 && n_done < 10; ++k) {
    const NodeH a(rng.below(m.n_nodes_allocated())), b(rng.below(m.n_nodes_allocated()));
    std::vector<SwapRecord> log;
    const RecoverResult r = recover_edge_logged(m, a, b, {}, &log);
    if (r.status != OpStatus::Ok || r.n_swaps == 0) {
      ASSERT_EQ(test::mesh_difference(m, before), "") << "failed recovery " << a.idx << "-" << b.idx;
      continue;
    }
    ASSERT_EQ(static_cast<int>(log.size()), r.n_swaps);
    expect_valid(m);
    undo_swaps(m, log);
    ASSERT_EQ(test::mesh_difference(m, before), "") << "recovery " << a.idx << "-" << b.idx;
    ++n_done;
  }
  EXPECT_EQ(n_done, 10);
}

TEST(OpsRecover, LockedEdgesAreNeverSwapped) {
  Mesh m = classified_grid(4, 4);
  const Mesh before = m;
  const RecoverResult r = recover_edge(m, NodeH(0), NodeH(23), [](EdgeH) { return true; });
  EXPECT_EQ(r.status, OpStatus::Locked);
  EXPECT_EQ(test::mesh_difference(m, before), "");
  // Locking only the edges the recovery creates makes it fail half-way: it must undo.
  const int n0 = m.n_edges_allocated();
  const RecoverResult mid = recover_edge(m, NodeH(0), NodeH(23), [&](EdgeH e) { return e.idx >= n0; });
  EXPECT_EQ(mid.status, OpStatus::Locked);
  EXPECT_EQ(test::mesh_difference(m, before), "");
  expect_valid(m);
}

TEST(OpsRecover, Refusals) {
  Mesh m = classified_grid(4, 4);
  EXPECT_EQ(recover_edge(m, NodeH(0), NodeH(99)).status, OpStatus::Deleted);
  EXPECT_EQ(recover_edge(m, NodeH(0), NodeH(0)).status, OpStatus::NotFound);
  EXPECT_EQ(recover_edge(m, NodeH(0), NodeH(14)).status, OpStatus::NotFound);  // through node 7
  // An L-shaped domain: the segment between the two arms leaves it.
  //  6--7
  //  |  |
  //  3--4--5
  //  |  |  |
  //  0--1--2
  Mesh l = make_mesh({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}, {0, 2}, {1, 2}},
                     {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}, {3, 4, 7}, {3, 7, 6}});
  EXPECT_EQ(recover_edge(l, NodeH(6), NodeH(5)).status, OpStatus::BoundaryEdge);
  EXPECT_EQ(recover_edge(l, NodeH(7), NodeH(5)).status, OpStatus::NotFound);  // leaves at 7
  const Mesh before = l;
  EXPECT_EQ(recover_edge(l, NodeH(3), NodeH(5)).status, OpStatus::NotFound);  // runs through 4
  Mesh q = test::quad_grid(3, 3);
  test::classify_by_boundary(q);
  EXPECT_EQ(recover_edge(q, NodeH(0), NodeH(10)).status, OpStatus::NotTriangles);
  EXPECT_EQ(test::mesh_difference(l, before), "");
}

TEST(OpsMerge, TwoTrianglesBecomeAQuad) {
  Mesh m = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 2}, {0, 2, 3}});
  const std::array<NodeH, 4> loop{NodeH(0), NodeH(1), NodeH(2), NodeH(3)};
  ASSERT_EQ(check_merge_quad(m, loop), OpStatus::Ok);
  const FaceH f = apply_merge_quad(m, loop);
  EXPECT_TRUE(m.is_quad(f));
  EXPECT_EQ(m.face_nodes(f), loop);
  EXPECT_EQ(m.n_faces(), 1);
  EXPECT_EQ(m.n_edges(), 4);
  EXPECT_FALSE(m.find_halfedge(NodeH(0), NodeH(2)).is_valid());
  EXPECT_EQ(neighbours(m, NodeH(0)), (std::vector<int>{1, 3}));
  expect_valid(m);
}

TEST(OpsMerge, EnclosedNodesAreDeleted) {
  // One cell of a 2×2 grid (nodes 0 1 2 / 3 4 5 / 6 7 8, diagonals (i,j)-(i+1,j+1)).
  Mesh m = classified_grid(2, 2);
  const std::array<NodeH, 4> cell{NodeH(0), NodeH(1), NodeH(4), NodeH(3)};
  ASSERT_EQ(check_merge_quad(m, cell), OpStatus::Ok);
  apply_merge_quad(m, cell);
  EXPECT_EQ(m.n_quads(), 1);
  EXPECT_FALSE(m.find_halfedge(NodeH(0), NodeH(4)).is_valid());
  expect_valid(m);

  Mesh d =
      make_mesh({{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {0.1, 0.1}}, {{4, 0, 1}, {4, 1, 2}, {4, 2, 3}, {4, 3, 0}});
  const std::array<NodeH, 4> ring{NodeH(0), NodeH(1), NodeH(2), NodeH(3)};
  ASSERT_EQ(check_merge_quad(d, ring), OpStatus::Ok);
  apply_merge_quad(d, ring);
  EXPECT_TRUE(d.is_deleted(NodeH(4)));
  EXPECT_EQ(canonical_faces(d), (Faces{{0, 1, 2, 3}}));
  EXPECT_EQ(d.n_nodes(), 4);
  expect_valid(d);
}

TEST(OpsMerge, RefusesANonConvexQuad) {
  // Reflex at node 1: simple and of positive area, but every face of the one layer of
  // operations is strictly convex (convex.hpp): refused, the mesh untouched.
  Mesh m = make_mesh({{1, 0}, {0, -0.1}, {-1, 0}, {0, -1}, {0, -0.3}},
                     {{4, 0, 1}, {4, 1, 2}, {4, 2, 3}, {4, 3, 0}});
  const std::array<NodeH, 4> ring{NodeH(0), NodeH(1), NodeH(2), NodeH(3)};
  EXPECT_EQ(check_merge_quad(m, ring), OpStatus::WouldInvert);
  EXPECT_THROW(apply_merge_quad(m, ring), std::logic_error);
  EXPECT_EQ(m.n_faces(), 4);
}

TEST(OpsMerge, AtMostMaxTrianglesAndTheRegionReturned) {
  Mesh m =
      make_mesh({{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {0.1, 0.1}}, {{4, 0, 1}, {4, 1, 2}, {4, 2, 3}, {4, 3, 0}});
  const std::array<NodeH, 4> ring{NodeH(0), NodeH(1), NodeH(2), NodeH(3)};
  EXPECT_EQ(check_merge_quad(m, ring, 3), OpStatus::TooLarge);
  std::vector<FaceH> region;
  ASSERT_EQ(check_merge_quad(m, ring, 4, &region), OpStatus::Ok);
  EXPECT_EQ(region.size(), 4u);
  EXPECT_EQ(region.front(), m.face(m.find_halfedge(NodeH(0), NodeH(1))));  // flood from n0→n1's face
}

TEST(OpsMerge, Refusals) {
  Mesh m = classified_grid(2, 2);
  EXPECT_EQ(check_merge_quad(m, {NodeH(0), NodeH(1), NodeH(2), NodeH(99)}), OpStatus::Deleted);
  EXPECT_EQ(check_merge_quad(m, {NodeH(0), NodeH(1), NodeH(5), NodeH(3)}),
            OpStatus::NotFound);  // no edge 5-3
  EXPECT_EQ(check_merge_quad(m, {NodeH(0), NodeH(1), NodeH(1), NodeH(3)}), OpStatus::NotFound);
  // Clockwise: turns right at every corner, not convex (the region on its left is outside).
  EXPECT_EQ(check_merge_quad(m, {NodeH(0), NodeH(3), NodeH(4), NodeH(1)}), OpStatus::WouldInvert);
  // A loop around a quad and a triangle.
  Mesh qt = make_mesh({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}}, {{0, 1, 4, 5}, {1, 2, 3}, {1, 3, 4}});
  EXPECT_EQ(check_merge_quad(qt, {NodeH(1), NodeH(2), NodeH(3), NodeH(4)}), OpStatus::Ok);
  Mesh qt2 =
      make_mesh({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}}, {{0, 1, 4}, {0, 4, 5}, {1, 2, 3, 4}});
  EXPECT_EQ(check_merge_quad(qt2, {NodeH(1), NodeH(2), NodeH(3), NodeH(4)}), OpStatus::NotTriangles);
  // An enclosed node on a curve stays.
  Mesh d =
      make_mesh({{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {0.1, 0.1}}, {{4, 0, 1}, {4, 1, 2}, {4, 2, 3}, {4, 3, 0}});
  d.set_cls(NodeH(4), {NodeKind::Curve, 9, 0.5});
  EXPECT_EQ(check_merge_quad(d, {NodeH(0), NodeH(1), NodeH(2), NodeH(3)}), OpStatus::BoundaryNode);
  EXPECT_THROW(apply_merge_quad(d, {NodeH(0), NodeH(1), NodeH(2), NodeH(3)}), std::logic_error);
  // A straight corner at node 1 (on segment 0–2): the quad would be a triangle.
  Mesh flat = make_mesh({{0, 0}, {1, 0}, {2, 0}, {1, 1}}, {{0, 1, 3}, {1, 2, 3}});
  EXPECT_EQ(check_merge_quad(flat, {NodeH(0), NodeH(1), NodeH(2), NodeH(3)}), OpStatus::WouldInvert);
}

}  // namespace
}  // namespace aniquad
