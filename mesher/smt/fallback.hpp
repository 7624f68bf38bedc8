#pragma once
// The guaranteed fallback for the triangles the merging front leaves (beyond the paper).
//
// 1. Adjacent leftover triangles whose union is strictly convex are merged (greedy, id order).
// 2. Every other leftover triangle t is paired with the nearest other one t' along a shortest
//    dual path t, q1 … qk, t' (breadth first, ties by face id) whose inner faces are quads.
//    The triangle is moved along the path without new nodes while t ∪ qi splits into a quad
//    and a triangle on the edge shared with q(i+1); where it does not, the rest of the path is
//    split at edge midpoints (split_path). Only where that fails too is the triangle moved
//    with new nodes: t ∪ qi is star-shaped from the midpoint K of their shared edge; it is
//    re-split into the triangle (a, b, K) on the edge a–b shared with q(i+1) and a ring
//    quadrangulation of the rest (repeated along a long path, these moves crept towards the
//    edges: nodes 1e-15 apart under 1000:1 metrics, hence last). Finally t ∪ t' (star-shaped
//    from the midpoint of their edge) is merged, or ring-quadrangulated when not convex.
// Ring quadrangulation of an even polygon V star-shaped from P: inner nodes
// Iᵢ = P + r·(Vᵢ − P)/|Vᵢ − P| form a convex cyclic polygon; faces (Vᵢ, Vᵢ₊₁, Iᵢ₊₁, Iᵢ) and a
// fan of the inner polygon. Every face is strictly convex for r small enough (each corner's
// turn tends to a positive limit as r → 0); r is halved until all are, down to 1/64 of the
// polygon's inner radius and 1e-4 of its outer one (smaller rings are clusters of nodes that
// floating point cannot tell apart).
// Only interior nodes are added, so the patch boundary never changes. Quality is poor but the
// faces are valid; post-processing smooths them. A total even triangle count (an even
// boundary) is all it needs on a connected mesh.
#include "mesher/smt/local_ops.hpp"

namespace aniquad::smt {

/// Converts every remaining triangle. Returns the number left (0 unless a component has an odd
/// number of triangles or floating point defeats the ring construction).
int finish_leftovers(Ctx& c);

/// The dual path t, q1 … qk, t' (k ≥ 1; faces in order, t and t' triangles, every qi a quad,
/// consecutive faces sharing an edge) becomes quads: the edges qi–q(i+1) are split at their
/// midpoints, which cuts the path into hexagons (t ∪ q1 and qk ∪ t' with one midpoint each, the
/// inner qi with two; t ∪ q1 ∪ t' when k = 1), and each hexagon becomes two quads (a diagonal),
/// three around a centre, or a ring quadrangulation when it is not convex. New nodes are edge
/// midpoints and centres only, so sizes halve at most once. Returns false (mesh untouched)
/// when a region is not a simple hexagon or none of the splits is valid.
bool split_path(Ctx& c, std::span<const FaceH> path);

/// Ring quadrangulation of the polygon `poly` (CCW, even size) replacing `old` faces, from a
/// kernel point p, plus the triangle extra_tri when given (the rest of the old region).
/// Returns false (mesh untouched) when no radius makes every face valid.
bool ring_quadrangulate(Ctx& c, std::span<const FaceH> old, std::span<const NodeH> poly, const Vec2& p,
                        const std::array<NodeH, 3>* extra_tri);

}  // namespace aniquad::smt
