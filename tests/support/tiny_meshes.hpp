#pragma once
// Tiny named meshes shared by the tests.
#include "mesher/core/mesh.hpp"

namespace aniquad::test {

/// A unit square split into two triangles by the diagonal 0-2:
///   3---2
///   | / |
///   0---1
Mesh two_triangles();

/// A regular nx × ny grid on [0,1]², each cell split into two triangles.
Mesh tri_grid(int nx, int ny);

/// A regular nx × ny grid of quads on [0,1]².
Mesh quad_grid(int nx, int ny);

/// A hexagon with one centre node and six triangles around it.
Mesh hexagon_fan();

}  // namespace aniquad::test
