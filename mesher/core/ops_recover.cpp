// Edge recovery (Fig. 6): the triangle edges crossing the segment a–b are swapped until a–b is
// an edge (Sloan's scheme: an edge whose quad is not convex goes to the back of the queue).
//
//     a . . . . . b        the crossed edges x–y, in order from a to b, each a diagonal of
//      \ |  /|\  /         the quad of its two triangles; a swap that still crosses a–b
//       \| / | \/          goes back into the queue.
#include "mesher/core/ops_recover.hpp"

#include <optional>
#include <string>

#include "mesher/core/ops.hpp"
#include "mesher/core/ops_util.hpp"
#include "mesher/core/sloan.hpp"

namespace aniquad {
namespace {

/// True when segment c–d properly crosses segment a–b.
bool crosses(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double s1 = signed_area(a, b, c), s2 = signed_area(a, b, d);
  const double s3 = signed_area(c, d, a), s4 = signed_area(c, d, b);
  return ((s1 > 0 && s2 < 0) || (s1 < 0 && s2 > 0)) && ((s3 > 0 && s4 < 0) || (s3 < 0 && s4 > 0));
}

/// More crossed edges than this: the segment runs far (a top edge gone astray), refused.
constexpr std::size_t kMaxCrossed = 64;

/// Walks from a to b through the triangles the segment crosses, into `edges` (from a to b).
OpStatus crossed_edges(const Mesh& m, NodeH a, NodeH b, std::vector<EdgeH>& edges) {
  edges.clear();
  const Vec2 &pa = m.uv(a), &pb = m.uv(b);
  // The triangle at a whose angle strictly contains the direction a→b.
  HalfedgeH g;  // the crossed half-edge, in the face the segment is leaving
  const HalfedgeH h0 = m.halfedge(a);
  HalfedgeH h = h0;
  do {
    if (!m.is_boundary(h)) {
      const NodeH x = m.to_node(h), w = m.from_node(m.prev(h));  // the face's sides at a
      const double ox = signed_area(pa, pb, m.uv(x)), ow = signed_area(pa, pb, m.uv(w));
      if ((ox == 0 && (m.uv(x) - pa).dot(pb - pa) > 0) || (ow == 0 && (m.uv(w) - pa).dot(pb - pa) > 0))
        return OpStatus::NotFound;  // a–b runs through a neighbour of a
      if (ox < 0 && ow > 0) {
        if (!m.is_triangle(m.face(h))) return OpStatus::NotTriangles;
        g = m.next(h);
        break;
      }
    }
    h = m.ccw_rotated(h);
  } while (h != h0);
  if (!g.is_valid()) return OpStatus::NotFound;
  // g runs R→L (R right of a→b, L left); step into the face beyond it.
  for (;;) {
    // Each step moves on along a–b; more steps than faces means a corrupt mesh.
    if (edges.size() > static_cast<std::size_t>(m.n_faces())) return OpStatus::NoProgress;
    edges.push_back(Mesh::edge(g));
    if (m.is_boundary(Mesh::edge(g))) return OpStatus::BoundaryEdge;
    const HalfedgeH o = Mesh::opposite(g);  // L→R in the next face (L, R, z)
    if (!m.is_triangle(m.face(o))) return OpStatus::NotTriangles;
    const NodeH z = m.to_node(m.next(o));
    if (z == b) return OpStatus::Ok;
    const double oz = signed_area(pa, pb, m.uv(z));
    if (oz == 0) return OpStatus::NotFound;      // a–b runs through z
    g = oz > 0 ? m.next(o) : m.next(m.next(o));  // R→z (z left) or z→L (z right)
  }
}

}  // namespace

void undo_swaps(Mesh& m, std::span<const SwapRecord> swapped) {
  for (auto it = swapped.rbegin(); it != swapped.rend(); ++it) {
    const HalfedgeH h = m.find_halfedge((*it)[0], (*it)[1]);
    if (!h.is_valid())
      ops_util::refuse("undo_swaps",
                       "edge " + std::to_string((*it)[0].idx) + "-" + std::to_string((*it)[1].idx),
                       OpStatus::NotFound);
    apply_swap(m, Mesh::edge(h));
  }
}

RecoverResult recover_edge_logged(Mesh& m, NodeH a, NodeH b, const std::function<bool(EdgeH)>& is_locked,
                                  std::vector<SwapRecord>* swapped) {
  if (!ops_util::node_ok(m, a) || !ops_util::node_ok(m, b)) return {OpStatus::Deleted, {}, 0, 0};
  if (a == b || m.is_isolated(a) || m.is_isolated(b)) return {OpStatus::NotFound, {}, 0, 0};
  if (const HalfedgeH h = m.find_halfedge(a, b); h.is_valid()) return {OpStatus::Ok, Mesh::edge(h), 0, 0};
  ops_util::Scratch& sc = ops_util::scratch();
  std::vector<EdgeH>& crossed = sc.crossed;
  if (const OpStatus cs = crossed_edges(m, a, b, crossed); cs != OpStatus::Ok) return {cs, {}, 0, 0};
  if (crossed.size() > kMaxCrossed) return {OpStatus::NoProgress, {}, 0, 0};
  // Sloan's queue: swap what is convex, re-queue what still crosses, a bounded number of tries.
  std::vector<EdgeH>& queue = sc.queue;
  queue.assign(crossed.begin(), crossed.end());
  std::vector<SwapRecord>& done = sc.done;
  done.clear();
  RecoverResult res;
  res.status = OpStatus::NoProgress;
  struct MeshTri {
    Mesh& m;
    const std::function<bool(EdgeH)>& is_locked;
    Vec2 pa, pb;
    RecoverResult& res;
    std::vector<SwapRecord>& done;
    bool locked(EdgeH e) const { return is_locked && is_locked(e); }
    bool alive(EdgeH e) const { return !m.is_deleted(e); }
    bool can_swap(EdgeH e) const { return check_swap(m, e) == OpStatus::Ok; }
    std::optional<EdgeH> swap(EdgeH e) {
      const EdgeH ne = apply_swap(m, e);
      ++res.swaps_total;
      const HalfedgeH nh = Mesh::halfedge(ne, 0);
      done.push_back({m.from_node(nh), m.to_node(nh)});
      if (crosses(pa, pb, m.uv(m.from_node(nh)), m.uv(m.to_node(nh)))) return ne;
      return std::nullopt;
    }
  } tri{m, is_locked, m.uv(a), m.uv(b), res, done};
  if (sloan_queue(tri, queue, 20 * queue.size() + 40) == SloanEnd::Locked) res.status = OpStatus::Locked;
  if (const HalfedgeH h = m.find_halfedge(a, b); h.is_valid()) {
    res.status = OpStatus::Ok;
    res.edge = Mesh::edge(h);
    res.n_swaps = static_cast<int>(done.size());
    if (swapped) swapped->insert(swapped->end(), done.begin(), done.end());
    return res;
  }
  for (auto it = done.rbegin(); it != done.rend(); ++it) {  // undone in reverse order
    const HalfedgeH h = m.find_halfedge((*it)[0], (*it)[1]);
    if (h.is_valid() && check_swap(m, Mesh::edge(h)) == OpStatus::Ok) {
      apply_swap(m, Mesh::edge(h));
      ++res.swaps_total;
    }
  }
  return res;
}

RecoverResult recover_edge(Mesh& m, NodeH a, NodeH b, const std::function<bool(EdgeH)>& is_locked) {
  return recover_edge_logged(m, a, b, is_locked, nullptr);
}

}  // namespace aniquad
