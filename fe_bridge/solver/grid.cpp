#include "fe_bridge/solver/grid.hpp"

#include <string>

#include "fe_bridge/solver/poisson.hpp"

namespace aniquad::fe {
namespace {

FeMesh grid_nodes(int nx, int ny, const Vec2& lo, const Vec2& hi) {
  if (nx < 1 || ny < 1)
    throw SolverError("grid: " + std::to_string(nx) + " x " + std::to_string(ny) + " cells, need >= 1 x 1");
  if (!(hi.x() > lo.x()) || !(hi.y() > lo.y())) throw SolverError("grid: empty box");
  FeMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.nodes.emplace_back(lo.x() + (hi.x() - lo.x()) * i / nx, lo.y() + (hi.y() - lo.y()) * j / ny, 0.0);
  return m;
}

}  // namespace

FeMesh quad_grid(int nx, int ny, const Vec2& lo, const Vec2& hi) {
  FeMesh m = grid_nodes(nx, ny, lo, hi);
  const std::int64_t w = nx + 1;
  for (std::int64_t j = 0; j < ny; ++j)
    for (std::int64_t i = 0; i < nx; ++i)
      m.add_cell({j * w + i, j * w + i + 1, (j + 1) * w + i + 1, (j + 1) * w + i});
  return m;
}

FeMesh tri_grid(int nx, int ny, const Vec2& lo, const Vec2& hi) {
  FeMesh m = grid_nodes(nx, ny, lo, hi);
  const std::int64_t w = nx + 1;
  for (std::int64_t j = 0; j < ny; ++j)
    for (std::int64_t i = 0; i < nx; ++i) {
      const std::int64_t a = j * w + i, b = a + 1, c = (j + 1) * w + i + 1, d = (j + 1) * w + i;
      m.add_cell({a, b, c});
      m.add_cell({a, c, d});
    }
  return m;
}

}  // namespace aniquad::fe
