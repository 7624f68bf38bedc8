#pragma once
// Quads round a pole before the merging front (beyond the paper, which has no singular chart):
// at a pole (Mesh::is_pole: a sphere pole, a cone apex, a healed collapsed side) the (u,v)
// chart stands one node for a whole side, so the front sees a boundary corner of about 180° in
// (u,v) where the surface has the angle of the whole fan (360° round a closed pole) and made
// two quads on the same four nodes there. Here the fan of triangles at the pole becomes K quads
// first, K from the fan's angle measured on the surface (3D corner angles): round(θ / 90°), at
// least 3 round a closed pole (the fan's two boundary neighbours are one seam node) and at
// least 1 otherwise. The fan is brought to 2K triangles by swapping its shortest-angle spokes
// away or splitting the outer edge of its widest triangle, then each pair becomes a quad. The
// merging front then starts from the quads' outer edges.
//
//        r2 ─── r3              fan of 2K triangles (P, rᵢ, rᵢ₊₁) → K quads (P, r₂ᵢ, r₂ᵢ₊₁, r₂ᵢ₊₂)
//       ╱ ╲   ╱  ╲
//     r1 ─ P ─── r4
#include "mesher/smt/local_ops.hpp"

namespace aniquad::smt {

/// Forms the quads round every pole of the mesh. Returns the number of quads formed. A pole
/// whose fan cannot be brought to 2K triangles (every swap or split refused) keeps its
/// triangles for the front. Nodes on the patch boundary never move.
int form_pole_fans(Ctx& c);

}  // namespace aniquad::smt
