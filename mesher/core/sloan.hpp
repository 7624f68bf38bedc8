#pragma once
// Edge recovery's queue (Sloan's scheme), once for every triangulation that recovers edges:
// the Mesh's (ops.hpp recover_edge, which the SMT's top-edge recovery uses) and the background
// stage's TriStore (boundary segments of the initial triangulation). Each brings its walk
// along the segment (the crossed edges, in order) and its swap.
#include <cstddef>
#include <optional>
#include <vector>

namespace aniquad {

enum class SloanEnd { Empty, Locked, Limit };

/// Pops the crossed edges in order: a locked one ends the recovery; one that no longer exists
/// is dropped; one whose two triangles do not form a convex quad goes to the back; any other
/// is swapped, and its new edge goes to the back when it still crosses the segment. Ends when
/// the queue is empty, at a locked edge, or after max_pops pops. `tri` provides
///   bool locked(const Edge&), bool alive(const Edge&), bool can_swap(const Edge&),
///   std::optional<Edge> swap(const Edge&)   (the new edge when it still crosses).
template <class Edge, class Tri>
SloanEnd sloan_queue(Tri& tri, std::vector<Edge>& queue, std::size_t max_pops) {
  std::size_t head = 0;
  for (std::size_t pops = 0; head < queue.size(); ++pops) {
    if (pops >= max_pops) return SloanEnd::Limit;
    const Edge e = queue[head++];
    if (tri.locked(e)) return SloanEnd::Locked;
    if (!tri.alive(e)) continue;
    if (!tri.can_swap(e)) {
      queue.push_back(e);
      continue;
    }
    if (std::optional<Edge> ne = tri.swap(e)) queue.push_back(*ne);
  }
  return SloanEnd::Empty;
}

}  // namespace aniquad
