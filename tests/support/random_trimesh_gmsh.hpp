#pragma once
// Seeded random triangulations for the SMT property tests and benchmarks (needs Gmsh: the
// Delaunay triangulation comes from gmsh::model::mesh::triangulate).
#include <cstdint>

#include "mesher/core/mesh.hpp"

namespace aniquad::test {

struct RandomTriOptions {
  int n_sides = 4;      ///< 4: the unit square; more: a random convex polygon in the unit disc
  int n_boundary = 24;  ///< boundary points including corners; made even
  int n_interior = 60;
  double flip_fraction = 0.3;  ///< random swaps tried, as a fraction of the edges (valid ones done)
  double max_anisotropy = 50.0;
  bool metric = true;  ///< random smooth metric, else the identity scaled to the spacing
};

/// Random options for family member `seed` (sizes, polygon, flips all drawn from the seed).
RandomTriOptions random_tri_family(std::uint64_t seed);

/// A random triangulation: boundary points on the polygon's sides (corners are CAD vertices
/// 1…n_sides, side k's points are on curve k), random interior points, a Delaunay
/// triangulation, random diagonal flips, and a smooth random metric with rotating principal
/// directions and anisotropy up to max_anisotropy stored at the nodes (M = Σ eᵢeᵢᵀ/hᵢ²).
/// xyz = (u, v, 0). Same seed, same mesh. Initialises Gmsh once (General.Terminal = 0).
Mesh random_trimesh(std::uint64_t seed, const RandomTriOptions& opt);

/// A structured anisotropic triangulation of [0, L]×[0, 1] with about n_quads·2 triangles:
/// graded like the paper's cylinder (h_x = c(0.25 − 0.2375 e^(−x/0.25)), h_y = 0.25c, x = Rθ),
/// jittered nodes, random diagonals; the metric matches the spacing. Needs no Gmsh.
Mesh graded_trimesh(std::uint64_t seed, int target_quads);

}  // namespace aniquad::test
