#pragma once
// Near a pole (the single node of a degenerate curve, TriStore::set_pole) the (u,v) chart is
// singular: a triangle that is positive in (u,v) and good in the pulled-back metric may still
// fold over on the surface when it spans a wide angle about the pole. The remesher sees only
// (u,v) and the 2×2 metric, so this pass checks the 3D triangles against the surface normal.
#include "mesher/background/tri_store.hpp"
#include "mesher/core/surface.hpp"

namespace aniquad::bg {

/// Swaps the interior edges of triangles whose 3D normal opposes r_u × r_v at their corners
/// (the normal a (u,v)-positive triangle must face; the pole's left out), when the swap leaves both
/// new triangles positive in (u,v) and unfolded in 3D. A few rounds; xyz must be current.
/// Returns the number of folded triangles left. O(NT) surface evaluations.
int unfold_at_poles(TriStore& s, const Surface& surface);

}  // namespace aniquad::bg
