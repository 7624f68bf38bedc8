#pragma once
// Quadrilateral formation from a base segment (§3.4), the closing rules for small fronts and
// the local structural enhancements (§3.5.1). Internal to mesher/smt.
#include "mesher/smt/front.hpp"
#include "mesher/smt/local_ops.hpp"

namespace aniquad::smt {

enum class FormKind : std::uint8_t { None, Front, Closing, Pairing };

/// Forms one quad on the base segment h (a front segment): closing rules when h's loop has 4
/// or 6 segments, else side edges (reused, chosen, swapped or divided), top edge recovery and
/// merging; when that fails, the base triangle merged with a neighbour. Returns the quad or
/// invalid (the mesh is then still valid; swaps or divisions may have been done).
FaceH form_quad(Ctx& c, HalfedgeH h, FormKind* kind, int* split_budget);

/// Frontal segment seaming (Fig. 10) at front node n when its frontal angle ≤ opt.seam_angle,
/// through a transition (the longer segment halved, its quad turned into a quad and a
/// triangle that goes back to the unconverted side) when the two lengths differ by more than
/// opt.seam_length_ratio. Returns the surviving node or invalid; appends to `touched` the nodes whose front
/// segments changed.
NodeH seam_at(Ctx& c, NodeH n, std::vector<NodeH>& touched);

/// Merging-front splitting (Fig. 11) at front node n: the shortest interior edge from n to
/// another front node, when it spans a narrow region (SmtOptions::split_ratio), is collapsed and
/// the front divided there, keeping every loop even. Returns the merged node or invalid (the
/// mesh unchanged).
NodeH split_front_at(Ctx& c, NodeH n);

/// Fig. 9: swaps of triangles with an angle above opt.max_tri_angle and deletion of valence-3
/// triangle nodes, around the quad.
void enhance_around(Ctx& c, FaceH quad);

/// Closing rules: a 4-segment loop is merged as it is; a 6-segment loop by close_six; a
/// 2-segment loop cannot occur (two segments between the same two nodes would be one edge of a
/// manifold mesh). Loops of other sizes go on with the general formation; whatever the front
/// leaves goes to the fallback.
/// The 6-segment closing rule: the diagonal giving the two best quads is recovered and both
/// halves merged. Returns the number of quads formed (0, 1 or 2).
int close_six(Ctx& c, HalfedgeH h, FaceH* first);

}  // namespace aniquad::smt
