#pragma once
// Sub-patch decomposition of a large patch (README "MPI"): the patch's (u,v) domain cut into
// pieces along straight (u,v) cut curves discretised in the metric, so that the pieces can be
// meshed and converted on different ranks, then stitched back into one patch mesh.
//
// The pieces depend on the patch's complexity and the metric only, never on the rank count:
// the stitched result is the same for every P.
#include <span>
#include <vector>

#include "mesher/background/background.hpp"

namespace aniquad {

/// Cut c's interior nodes are classified {NodeKind::Curve, kCutTagBase − c, k} (k: their index
/// along the cut) while a piece is meshed and converted: fixed boundary nodes, told apart from
/// every CAD curve (CAD tags are positive). stitch_pieces makes them surface nodes again.
inline constexpr int kCutTagBase = -1000;

/// Whether a classification is a cut node's.
[[nodiscard]] inline bool is_cut_node(const Classification& c) {
  return c.kind == NodeKind::Curve && c.tag <= kCutTagBase;
}

struct SubPatches {
  int patch = -1;
  /// Each piece's boundary, one loop each, counter-clockwise in (u,v); one piece (the patch's
  /// own loops) when it is not cut.
  std::vector<std::vector<std::vector<BoundaryNode>>> pieces;
  std::vector<int> cut_segments;   ///< per cut, its segments
  std::vector<double> piece_cost;  ///< per piece, ∫ √det M (its expected quads)
};

/// Cuts patch `patch_tag` into pieces of at most about `max_quads` expected quads each
/// (∫ √det M over the piece), by recursive bisection: a piece above the bound is cut along the
/// straight (u,v) segment between two of its boundary nodes that halves its complexity, the
/// candidates being the lines u = const and v = const through its median, snapped to the
/// nearest boundary nodes; of the two, the cut with the smaller metric length (both must cross
/// the piece's boundary exactly twice, stay inside it and make no corner under 15° in the
/// metric at its ends). A cut gets about unit metric
/// segments, one more or less so that both new pieces have an even boundary (the patch's is
/// even after the global parity solve, so each piece's is: a local parity solve). Not cut (one
/// piece): max_quads ≤ 0, a patch within the bound, with more than one loop, a pole or a
/// degenerate curve, or a piece with no valid cut (that piece stays whole). Deterministic.
[[nodiscard]] SubPatches decompose_patch(const CadModel& model, int patch_tag, const CurveSet& curves,
                                         const MetricField& field, double max_quads);

/// One mesh of the pieces' meshes (each compacted, in the same (u,v) chart): boundary nodes
/// that are the same node (same classification and (u,v)) merged, cut nodes made surface nodes
/// of the patch (classification {Surface, patch_tag}); `cut_nodes` (when given) gets the merged
/// mesh's former cut nodes. Throws std::invalid_argument when the result is not manifold.
/// Takes the pieces and releases each as soon as it is taken.
[[nodiscard]] Mesh stitch_pieces(std::vector<Mesh>&& pieces, int patch_tag,
                                 std::vector<int>* cut_nodes = nullptr);

}  // namespace aniquad
