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

/// collapsed_side's answer where the chart is singular but no side collapses: a corner where
/// r_u ∥ r_v (OCC's sample Motor-c.brep has one). The node keeps its place; its metric is
/// regularised (regularised_corner_metric).
inline constexpr int kSingularCorner = -2;

/// For a boundary node at `uv` with metric M of a patch over [uv_min, uv_max]: where the chart
/// is singular without a degenerate curve there (an IGES or healed model drops such edges, the
/// patch's curves meeting at the collapsed side), the (u,v) coordinate running along the side
/// through uv that collapses to the node's 3D point (0: u, 1: v), so that the node becomes a
/// pole as for a degenerate curve; -1 where the chart is regular (no surface evaluation when
/// M is well-conditioned, λ₁ > 1e-14 λ₂); kSingularCorner where it is singular but no side
/// collapses.
int collapsed_side(const Surface& surface, const Vec2& uv_min, const Vec2& uv_max, const Vec2& uv,
                   const Mat2& M);

/// M + 1e-10 λ₂ I: SPD with the shape of M elsewhere (anisotropy at most 1e5 along the null
/// direction), for the metric stored at a kSingularCorner node.
[[nodiscard]] Mat2 regularised_corner_metric(const Mat2& M);

}  // namespace aniquad::bg
