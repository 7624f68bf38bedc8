#pragma once
// aniquad's own metric-driven remesher in (u,v): split edges longer than lmax, collapse edges
// shorter than lmin, swap to raise the minimum metric quality, smooth nodes towards the
// metric-unit position, a few passes until nothing changes. Boundary vertices never move;
// no operation ever makes a triangle non-positive in (u,v).
#include <functional>
#include <span>

#include "mesher/background/tri_store.hpp"

namespace aniquad::bg {

/// r(u,v) and M(u,v) at a batch of points (outputs have uv.size() entries).
using BatchEval = std::function<void(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Mat2> M)>;

struct RemeshOptions {
  /// Split above 1.5 rather than √2: splitting at √2 leaves halves at 0.71 and biases the
  /// mean edge length down to 0.95 (≈ 10 % more triangles); at 1.5 the mean is ≈ 1.0 and the
  /// fraction in [1/√2, √2] is higher (≈ 99 % on the reference cases).
  double lmax = 1.5;           ///< split above (metric length)
  double lmin = 0.8;           ///< collapse below
  double collapse_lmax = 1.4;  ///< a collapse may not create an edge longer than this
  double swap_gain = 1.01;     ///< swap when the pair's min quality grows by this factor
  int max_refine_passes = 80;
  /// From this many triangles the refinement renumbers its store (Morton order) after every
  /// 1.5× of growth, between a split pass and its swaps, so that the swaps read neighbours
  /// close in memory (remesh.cpp has the measurements). Below it the store fits the caches.
  int locality_min_triangles = 150000;
  int improve_cycles = 3;
  int smooth_sweeps = 2;
};

struct RemeshStats {
  long n_split = 0;
  long n_collapse = 0;
  long n_swap = 0;
  long n_moved = 0;
  int n_passes = 0;
  int n_renumbers = 0;          ///< refinement renumberings for locality (locality_min_triangles)
  double seconds_refine = 0.0;  ///< CPU seconds of the calling thread
  double seconds_improve = 0.0;
};

/// Remeshes the store in place. New and moved vertices get xyz and M from `eval` (batched per
/// pass). O(NT) per pass; the number of passes grows like log(NT) during refinement.
RemeshStats remesh(TriStore& s, const BatchEval& eval, int patch_tag, const RemeshOptions& opt = {});

}  // namespace aniquad::bg
