// Edge collapse (Fig. 3): b = to_node(h) is merged into a = from_node(h).
//
//        c                 c
//       / \               /|
//      a-h->b    ==>     a |      faces around b are re-attached to a (moved to new_uv);
//       \ /               \|      f0 = (a,b,c) and f1 = (b,a,d) disappear.
//        d                 d
// Inverse: edge division of a–(merged b) when a stays in place.
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "mesher/core/convex.hpp"
#include "mesher/core/ops.hpp"
#include "mesher/core/ops_util.hpp"

namespace aniquad {
namespace {

/// Face f with node `n` at p (the others where they are) strictly convex.
bool convex_with(const Mesh& m, FaceH f, NodeH n, const Vec2& p) {
  std::array<Vec2, 4> q;
  const auto ns = m.face_nodes(f);
  const int k = m.face_size(f);
  for (int i = 0; i < k; ++i)
    q[static_cast<std::size_t>(i)] =
        ns[static_cast<std::size_t>(i)] == n ? p : m.uv(ns[static_cast<std::size_t>(i)]);
  return is_convex(q.data(), k);
}

/// The faces round n (its outgoing half-edges counter-clockwise from halfedge(n)) not yet in
/// `out`, appended.
void gather_star(const Mesh& m, NodeH n, std::vector<FaceH>& out) {
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    const FaceH f = m.face(h);
    if (f.is_valid() && std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
    h = m.ccw_rotated(h);
  } while (h != h0);
}

}  // namespace

OpStatus check_collapse(const Mesh& m, HalfedgeH h, const Vec2& new_uv) {
  if (h.idx < 0 || h.idx >= m.n_halfedges_allocated() || m.is_deleted(h)) return OpStatus::Deleted;
  if (m.is_boundary(Mesh::edge(h))) return OpStatus::BoundaryEdge;
  const NodeH a = m.from_node(h);
  const NodeH b = m.to_node(h);
  if (ops_util::is_fixed(m, b)) return OpStatus::BoundaryNode;
  if (ops_util::is_fixed(m, a) && new_uv != m.uv(a)) return OpStatus::BoundaryNode;
  const HalfedgeH o = Mesh::opposite(h);
  const FaceH f0 = m.face(h);
  const FaceH f1 = m.face(o);
  if (!m.is_triangle(f0) || !m.is_triangle(f1)) return OpStatus::NotTriangles;
  const NodeH c = m.to_node(m.next(h));
  const NodeH d = m.to_node(m.next(o));
  if (c == d) return OpStatus::LinkCondition;
  // Link condition: a and b share exactly the neighbours c and d, and no face but f0, f1 (a
  // face round b holding a would repeat a node); every face re-attached to a stays convex.
  const HalfedgeH hb0 = m.halfedge(b);
  HalfedgeH g = hb0;
  do {
    const NodeH y = m.to_node(g);
    if (y != a && y != c && y != d && m.find_halfedge(a, y).is_valid()) return OpStatus::LinkCondition;
    const FaceH f = m.face(g);
    if (f.is_valid() && f != f0 && f != f1) {
      const auto ns = m.face_nodes(f);
      for (int i = 0; i < m.face_size(f); ++i)
        if (ns[static_cast<std::size_t>(i)] == a) return OpStatus::LinkCondition;
      if (!convex_with(m, f, b, new_uv)) return OpStatus::WouldInvert;
    }
    g = m.ccw_rotated(g);
  } while (g != hb0);
  // Every face round a stays convex with a at new_uv.
  const HalfedgeH ha0 = m.halfedge(a);
  g = ha0;
  do {
    const FaceH f = m.face(g);
    if (f.is_valid() && f != f0 && f != f1 && !convex_with(m, f, a, new_uv)) return OpStatus::WouldInvert;
    g = m.ccw_rotated(g);
  } while (g != ha0);
  return OpStatus::Ok;
}

NodeH apply_collapse(Mesh& m, HalfedgeH h, const Vec2& new_uv, const NodeMover& move) {
  if (const OpStatus s = check_collapse(m, h, new_uv); s != OpStatus::Ok)
    ops_util::refuse("apply_collapse", "half-edge " + std::to_string(h.idx), s);
  const NodeH a = m.from_node(h);
  const NodeH b = m.to_node(h);
  const FaceH f0 = m.face(h);
  const FaceH f1 = m.face(Mesh::opposite(h));
  // The region is a's and b's stars; its outer boundary is kept, b becomes unused.
  ops_util::Scratch& sc = ops_util::scratch();
  std::vector<FaceH>& region = sc.region;
  region.clear();
  gather_star(m, a, region);
  gather_star(m, b, region);
  std::vector<std::vector<NodeH>>& nf = sc.faces;
  nf.resize(region.size() - 2);
  std::size_t k = 0;
  for (const FaceH f : region) {
    if (f == f0 || f == f1) continue;
    const auto n = m.face_nodes(f);
    nf[k].assign(n.begin(), n.begin() + m.face_size(f));
    for (NodeH& x : nf[k])
      if (x == b) x = a;
    ++k;
  }
  m.replace_faces(region, nf);
  if (m.uv(a) != new_uv) {
    if (move)
      move(m, a, new_uv);
    else
      m.set_uv(a, new_uv);
  }
  ops_util::paranoid_check(m, "apply_collapse");
  return a;
}

}  // namespace aniquad
