#pragma once
// Gmsh's own triangle-to-quad recombination, for the benchmark comparison with the SMT.
#include <array>
#include <vector>

#include "mesher/core/types.hpp"

namespace aniquad {

struct GmshRecombineResult {
  int algorithm = 0;  ///< Mesh.RecombinationAlgorithm used (0–3)
  /// points[i] is input point i (where Gmsh left it; unused if Gmsh's topological clean-up
  /// removed it), then the nodes Gmsh added (full-quad subdivision).
  std::vector<Vec2> points;
  std::vector<std::array<int, 4>> quads;      ///< counter-clockwise (one Gmsh inverted: clockwise)
  std::vector<std::array<int, 3>> triangles;  ///< left-over triangles, likewise
  double seconds = 0.0;                       ///< wall time of recombine() (+ refine() for 2, 3)
};

/// Recombines the planar triangulation (pts, tris) with Gmsh 4.8's recombine() on a discrete
/// surface (boundary nodes on a discrete curve, so Gmsh keeps them in place).
/// algorithm: 0 simple, 1 blossom, 2 simple full-quad, 3 blossom full-quad. In Gmsh 4.8
/// recombine() itself only knows simple/blossom; the full-quad variants are what Gmsh's
/// mesher does for them: the recombined mesh is subdivided once (Mesh.SubdivisionAlgorithm
/// 1, every quad into 4, every triangle into 3 quads), so they return about 4× the quads.
/// topology_passes: Gmsh's Mesh.RecombineOptimizeTopology (its topological clean-up of the
/// recombined mesh: diamonds, doublets; Gmsh's default 5), −1 keeps Gmsh's setting, 0 turns
/// the clean-up off.
/// Runs in a scratch model; options are restored. Needs a live GmshSession. Throws
/// std::invalid_argument for a bad algorithm / index, GmshError when Gmsh fails.
[[nodiscard]] GmshRecombineResult gmsh_recombine(const std::vector<Vec2>& pts,
                                                 const std::vector<std::array<int, 3>>& tris, int algorithm,
                                                 int topology_passes = -1);

}  // namespace aniquad
