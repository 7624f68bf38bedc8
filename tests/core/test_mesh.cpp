#include <gtest/gtest.h>

#include "mesher/core/mesh.hpp"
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
