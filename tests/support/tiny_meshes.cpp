#include "tests/support/tiny_meshes.hpp"

#include <cmath>
#include <numbers>

namespace aniquad::test {
namespace {
NodeData at(double u, double v) {
  NodeData d;
  d.uv = Vec2(u, v);
  d.xyz = Vec3(u, v, 0.0);
  return d;
}
}  // namespace

Mesh two_triangles() {
  std::vector<NodeData> nodes{at(0, 0), at(1, 0), at(1, 1), at(0, 1)};
  std::vector<std::vector<int>> faces{{0, 1, 2}, {0, 2, 3}};
  return Mesh::from_index_faces(std::move(nodes), faces);
}

Mesh tri_grid(int nx, int ny) {
  std::vector<NodeData> nodes;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) nodes.push_back(at(double(i) / nx, double(j) / ny));
  std::vector<std::vector<int>> faces;
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return Mesh::from_index_faces(std::move(nodes), faces);
}

Mesh quad_grid(int nx, int ny) {
  std::vector<NodeData> nodes;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) nodes.push_back(at(double(i) / nx, double(j) / ny));
  std::vector<std::vector<int>> faces;
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return Mesh::from_index_faces(std::move(nodes), faces);
}

Mesh hexagon_fan() {
  std::vector<NodeData> nodes{at(0, 0)};
  for (int k = 0; k < 6; ++k) {
    const double a = k * std::numbers::pi / 3.0;
    nodes.push_back(at(std::cos(a), std::sin(a)));
  }
  std::vector<std::vector<int>> faces;
  for (int k = 0; k < 6; ++k) faces.push_back({0, 1 + k, 1 + (k + 1) % 6});
  return Mesh::from_index_faces(std::move(nodes), faces);
}

}  // namespace aniquad::test
