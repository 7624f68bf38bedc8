#pragma once
// Isotropic triangulation of a polygonal (u,v) domain by Gmsh's Frontal-Delaunay mesher.
#include <array>
#include <functional>
#include <vector>

#include "mesher/core/types.hpp"

namespace aniquad {

struct UvTriangulation {
  /// points[0 .. n_boundary) are the loop points, loop after loop, each in the given order
  /// (bit-identical to the input); the interior points placed by Gmsh follow.
  std::vector<Vec2> points;
  std::vector<std::array<int, 3>> triangles;  ///< indices into points, counter-clockwise
  int n_boundary = 0;
  int algorithm = 6;  ///< the Gmsh Mesh.Algorithm that produced it (6, or 5 as the fallback)
};

/// Triangulates the domain bounded by `loops` (loops[0] the outer loop, counter-clockwise;
/// the others holes, clockwise; consecutive points, last→first included, joined by straight
/// segments) with Gmsh's Frontal-Delaunay algorithm (Mesh.Algorithm 6). The boundary segments
/// get no extra node; the interior nodes follow the isotropic target size `size(uv)` (> 0).
/// Gmsh 4.8's Frontal-Delaunay silently gives up when the boundary segments are much longer
/// than the size (≳ 5×); such a result (far fewer triangles than the size asks for) is
/// redone with Delaunay (Mesh.Algorithm 5), which copes. Cost: Gmsh meshes about 5k
/// triangles/s on this machine kind (23k triangles ≈ 4–6 s).
/// Runs in a scratch Gmsh model that is removed afterwards; Gmsh options are restored.
/// Preconditions: a live GmshSession; simple, non-crossing loops of ≥ 3 distinct points.
/// Throws std::invalid_argument for malformed loops, GmshError when Gmsh fails or the size
/// callback returns a non-positive / non-finite value (the message names loop/point or uv).
/// Not thread-safe (Gmsh).
[[nodiscard]] UvTriangulation triangulate_uv(const std::vector<std::vector<Vec2>>& loops,
                                             const std::function<double(const Vec2&)>& size);

}  // namespace aniquad
