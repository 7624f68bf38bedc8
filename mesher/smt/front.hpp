#pragma once
// The merging front (§3.2): the loops separating the triangles still to convert from the
// quads and the outside. A segment is a half-edge with a triangle on its left and a quad or
// the patch boundary on its right; its left/right neighbours are found by circulating through
// the triangles at its ends (O(valence)), so the doubly linked loops follow every mesh edit
// without bookkeeping, and a front that pinches splits into two loops by itself.
// FrontQueue is the indexed heap of base segments (§3.3), re-keyed as the front moves.
#include <cstdint>
#include <vector>

#include "mesher/core/mesh.hpp"
#include "mesher/smt/smt.hpp"

namespace aniquad::smt {

[[nodiscard]] inline bool is_segment(const Mesh& m, HalfedgeH h) {
  if (!h.is_valid() || m.is_deleted(h)) return false;
  const FaceH l = m.face(h), r = m.face(Mesh::opposite(h));
  return l.is_valid() && m.is_triangle(l) && !(r.is_valid() && m.is_triangle(r));
}

/// The segment after h along its loop (starts at to_node(h)).
[[nodiscard]] HalfedgeH next_segment(const Mesh& m, HalfedgeH h);
/// The segment before h along its loop (ends at from_node(h)).
[[nodiscard]] HalfedgeH prev_segment(const Mesh& m, HalfedgeH h);
/// Internal frontal angle at to_node(h) between h and next_segment(h), in M(to_node(h)) (eq. A5).
[[nodiscard]] double frontal_angle_end(const Mesh& m, HalfedgeH h);
/// Number of segments of h's loop, counted up to `cap` (returns cap when longer).
[[nodiscard]] int loop_length(const Mesh& m, HalfedgeH h, int cap);
/// True when a node has both a triangle and a non-triangle (quad or outside) around it.
[[nodiscard]] bool is_front_node(const Mesh& m, NodeH n);

/// One front segment's data (§3.2 (1)–(4)).
struct SegmentInfo {
  HalfedgeH h;
  double length = 0.0;      ///< metric length (eq. A4)
  FaceH triangle;           ///< the adjacent element on the unconverted side
  HalfedgeH prev, next;     ///< left and right neighbours
  double angle_from = 0.0;  ///< θA at from_node (between prev and h)
  double angle_to = 0.0;    ///< θB at to_node (between h and next)
  double h_value = 0.0;     ///< eq. 1
};
[[nodiscard]] SegmentInfo segment_info(const Mesh& m, HalfedgeH h);

/// All segments of the front, grouped by loop, each loop in order (for tests and reports).
[[nodiscard]] std::vector<std::vector<HalfedgeH>> front_loops(const Mesh& m);

/// Base segment priority queue: an indexed binary heap with one entry per half-edge, re-keyed
/// in place when a segment is pushed again. Order: (level if selected,) key, then half-edge id
/// — deterministic.
class FrontQueue {
 public:
  FrontQueue(const Mesh& m, const SmtOptions& opt) : m_(m), opt_(opt) {}
  /// The base key of §3.3: log H (eq. 1) + w · (|θA − θrect| + |θB − θrect|) / (π/2).
  [[nodiscard]] double key(HalfedgeH h) const;
  /// Queues h with its current key, or re-keys it when it is queued already.
  void push(HalfedgeH h);
  /// Pops the best live segment, or invalid when the queue is empty. Entries that stopped
  /// being segments are dropped on the way.
  HalfedgeH pop();
  [[nodiscard]] int level(HalfedgeH h) const;
  void set_level(HalfedgeH h, int lv);
  [[nodiscard]] std::size_t size() const { return heap_.size(); }

 private:
  // An indexed binary min-heap on (level, key, halfedge): one entry per halfedge, re-keyed in
  // place, so the heap holds the front (and segments gone since), not every stale key.
  struct Entry {
    int level;
    double key;
    std::int32_t h;
    [[nodiscard]] bool before(const Entry& o) const {
      if (level != o.level) return level < o.level;
      if (key != o.key) return key < o.key;
      return h < o.h;
    }
  };
  void grow(HalfedgeH h);
  void place(std::size_t i, const Entry& e);
  void sift_up(std::size_t i);
  void sift_down(std::size_t i);
  const Mesh& m_;
  const SmtOptions& opt_;
  std::vector<Entry> heap_;
  std::vector<std::int32_t> pos_;  ///< per halfedge: its index in heap_, or −1
  std::vector<std::int32_t> level_;
};

}  // namespace aniquad::smt
