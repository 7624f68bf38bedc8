#pragma once
// The guaranteed fallback for the triangles the merging front leaves (beyond the paper).
//
// 1. Adjacent leftover triangles whose union is strictly convex are merged (greedy, id order).
// 2. Every other leftover triangle t is paired with the nearest other one t' along a shortest
//    dual path t, q1 … qk, t' (breadth first, ties by face id) whose inner faces are quads.
//    The triangle is moved along the path: t ∪ qi is star-shaped from the midpoint K of their
//    shared edge; it is re-split into the triangle (a, b, K) on the edge a–b shared with q(i+1)
//    and a ring quadrangulation of the rest. Finally t ∪ t' (star-shaped from the midpoint of
//    their edge) is merged, or ring-quadrangulated when not convex.
// Ring quadrangulation of an even polygon V star-shaped from P: inner nodes
// Iᵢ = P + r·(Vᵢ − P)/|Vᵢ − P| form a convex cyclic polygon; faces (Vᵢ, Vᵢ₊₁, Iᵢ₊₁, Iᵢ) and a
// fan of the inner polygon. Every face is strictly convex for r small enough (each corner's
// turn tends to a positive limit as r → 0); r is halved until all are.
// Only interior nodes are added, so the patch boundary never changes. Quality is poor but the
// faces are valid; post-processing smooths them. A total even triangle count (an even
// boundary) is all it needs on a connected mesh.
#include "mesher/smt/local_ops.hpp"

namespace aniquad::smt {

/// Converts every remaining triangle. Returns the number left (0 unless a component has an odd
/// number of triangles or floating point defeats the ring construction).
int finish_leftovers(Ctx& c);

/// Ring quadrangulation of the polygon `poly` (CCW, even size) replacing `old` faces, from a
/// kernel point p, plus the triangle extra_tri when given (the rest of the old region).
/// Returns false (mesh untouched) when no radius makes every face valid.
bool ring_quadrangulate(Ctx& c, std::span<const FaceH> old, std::span<const NodeH> poly, const Vec2& p,
                        const std::array<NodeH, 3>* extra_tri);

}  // namespace aniquad::smt
