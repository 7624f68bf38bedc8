#include <gtest/gtest.h>

#include "mesher/core/mesh.hpp"
#include "mesher/core/ops.hpp"
#include "mesher/core/validate.hpp"
#include "tests/support/random_grid.hpp"
#include "tests/support/tiny_meshes.hpp"

namespace aniquad {
namespace {

TEST(Mesh, TwoTrianglesConnectivity) {
  Mesh m = test::two_triangles();
  EXPECT_EQ(m.n_nodes(), 4);
  EXPECT_EQ(m.n_faces(), 2);
  EXPECT_EQ(m.n_edges(), 5);
  const HalfedgeH d = m.find_halfedge(NodeH(0), NodeH(2));
  ASSERT_TRUE(d.is_valid());
  EXPECT_FALSE(m.is_boundary(Mesh::edge(d)));
  EXPECT_EQ(m.face(d), FaceH(1));
  EXPECT_EQ(m.face(Mesh::opposite(d)), FaceH(0));
  for (int n = 0; n < 4; ++n) EXPECT_TRUE(m.is_boundary(NodeH(n)));
  EXPECT_EQ(m.valence(NodeH(0)), 3);
  EXPECT_EQ(m.valence(NodeH(1)), 2);
}

TEST(Mesh, FanCentreIsInterior) {
  Mesh m = test::hexagon_fan();
  EXPECT_FALSE(m.is_boundary(NodeH(0)));
  EXPECT_EQ(m.valence(NodeH(0)), 6);
  EXPECT_EQ(m.faces_around(NodeH(0)).size(), 6u);
}

TEST(Mesh, ReplaceFacesSwapsDiagonal) {
  Mesh m = test::two_triangles();
  const std::vector<FaceH> old{FaceH(0), FaceH(1)};
  const std::vector<std::vector<NodeH>> nf{{NodeH(0), NodeH(1), NodeH(3)}, {NodeH(1), NodeH(2), NodeH(3)}};
  m.replace_faces(old, nf);
  EXPECT_EQ(m.n_faces(), 2);
  EXPECT_EQ(m.n_edges(), 5);
  EXPECT_FALSE(m.find_halfedge(NodeH(0), NodeH(2)).is_valid());
  EXPECT_TRUE(m.find_halfedge(NodeH(1), NodeH(3)).is_valid());
  m.compact();
  EXPECT_EQ(m.n_edges_allocated(), 5);
  EXPECT_TRUE(m.find_halfedge(NodeH(3), NodeH(1)).is_valid());
}

TEST(Mesh, ReplaceFacesDropsInteriorNode) {
  Mesh m = test::hexagon_fan();
  std::vector<FaceH> old;
  m.for_each_face([&](FaceH f) { old.push_back(f); });
  const std::vector<std::vector<NodeH>> nf{{NodeH(1), NodeH(2), NodeH(3), NodeH(4)},
                                           {NodeH(1), NodeH(4), NodeH(5), NodeH(6)}};
  m.replace_faces(old, nf);
  EXPECT_TRUE(m.is_deleted(NodeH(0)));
  EXPECT_EQ(m.n_nodes(), 6);
  EXPECT_EQ(m.n_quads(), 2);
  EXPECT_EQ(m.n_edges(), 7);
  const auto maps = m.compact();
  EXPECT_EQ(maps.node_old2new[0], -1);
  EXPECT_EQ(maps.node_old2new[1], 0);
  EXPECT_EQ(m.valence(NodeH(0)), 3);
}

TEST(Mesh, RejectsNonManifoldInput) {
  std::vector<NodeData> nodes(5);
  std::vector<std::vector<int>> faces{{0, 1, 2}, {0, 1, 3}};
  EXPECT_THROW(Mesh::from_index_faces(nodes, faces), std::invalid_argument);
  std::vector<std::vector<int>> bad_size{{0, 1}};
  EXPECT_THROW(Mesh::from_index_faces(nodes, bad_size), std::invalid_argument);
}

}  // namespace
}  // namespace aniquad

namespace aniquad {
namespace {

TEST(Mesh, CompactAfterOperationsKeepsConnectivity) {
  Mesh m = test::tri_grid(3, 3);
  test::classify_by_boundary(m);
  // Collapse the interior node 5 into 10 (joined by a grid diagonal), then swap an edge.
  const HalfedgeH h = m.find_halfedge(NodeH(10), NodeH(5));
  ASSERT_EQ(check_collapse(m, h, m.uv(NodeH(10))), OpStatus::Ok);
  apply_collapse(m, h, m.uv(NodeH(10)));
  const std::vector<int> ring10 = test::neighbours(m, NodeH(10));
  const int n_faces = m.n_faces(), n_edges = m.n_edges();
  const auto maps = m.compact();
  EXPECT_EQ(maps.node_old2new[5], -1);
  EXPECT_EQ(maps.node_old2new[10], 9);
  EXPECT_EQ(m.n_nodes_allocated(), 15);
  EXPECT_EQ(m.n_faces_allocated(), n_faces);
  EXPECT_EQ(m.n_edges_allocated(), n_edges);
  std::vector<int> mapped;
  for (int x : ring10) mapped.push_back(maps.node_old2new[static_cast<std::size_t>(x)]);
  EXPECT_EQ(test::neighbours(m, NodeH(9)), mapped);
  const auto rep = validate(m);
  EXPECT_TRUE(rep.ok()) << rep.summary();
}

TEST(Mesh, FaceAreaIsExactForTrianglesAndQuads) {
  Mesh q = test::quad_grid(2, 1);
  EXPECT_DOUBLE_EQ(face_area_uv(q, FaceH(0)), 0.5);
  Mesh t = test::two_triangles();
  EXPECT_DOUBLE_EQ(face_area_uv(t, FaceH(0)) + face_area_uv(t, FaceH(1)), 1.0);
  t.set_uv(NodeH(1), Vec2(0.5, 2.0));  // past the diagonal: face 0 turns over
  EXPECT_DOUBLE_EQ(face_area_uv(t, FaceH(0)), -0.75);
  EXPECT_FALSE(is_face_valid_uv(t, FaceH(0)));
}

}  // namespace
}  // namespace aniquad
