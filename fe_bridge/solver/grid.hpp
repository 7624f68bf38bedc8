#pragma once
// Uniform grids on a rectangle, for the convergence studies of the reference solver.
#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::fe {

/// nx × ny quads on [lo, hi], counter-clockwise, nodes row by row ((nx+1)(ny+1) of them).
/// Throws SolverError if nx or ny < 1 or the box is empty.
[[nodiscard]] FeMesh quad_grid(int nx, int ny, const Vec2& lo = Vec2(0, 0), const Vec2& hi = Vec2(1, 1));
/// The same grid with every quad split along its diagonal (0-2) into two triangles.
[[nodiscard]] FeMesh tri_grid(int nx, int ny, const Vec2& lo = Vec2(0, 0), const Vec2& hi = Vec2(1, 1));

}  // namespace aniquad::fe
