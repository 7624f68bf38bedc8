#pragma once
// Edge recovery with its swap log, for callers that may want to take a recovery back
// (e.g. when the quad it was made for turns out bad). recover_edge (ops.hpp) is this without
// the log.
#include <array>
#include <functional>
#include <span>
#include <vector>

#include "mesher/core/ops.hpp"

namespace aniquad {

/// The edge a swap created, by its end nodes (an edge created by one swap may be swapped
/// again later, so handles would not do).
using SwapRecord = std::array<NodeH, 2>;

/// recover_edge, appending to *swapped the edge each swap created, in order (nothing is
/// appended on failure: the swaps are undone). Swapping them back in reverse order
/// (undo_swaps) restores the mesh's connectivity and coordinates; the handles of the restored
/// edges and faces are new ones (handles are never reused).
RecoverResult recover_edge_logged(Mesh& m, NodeH a, NodeH b, const std::function<bool(EdgeH)>& is_locked,
                                  std::vector<SwapRecord>* swapped);

/// Swaps back, in reverse order, the edges a recovery created. Throws std::logic_error when
/// one of them is missing or cannot be swapped (the mesh was changed in between).
void undo_swaps(Mesh& m, std::span<const SwapRecord> swapped);

}  // namespace aniquad
