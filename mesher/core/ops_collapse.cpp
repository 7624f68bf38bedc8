// Edge collapse (Fig. 3): b = to_node(h) is merged into a = from_node(h).
//
//        c                 c
//       / \               /|
//      a-h->b    ==>     a |      faces around b are re-attached to a (moved to new_uv);
//       \ /               \|      f0 = (a,b,c) and f1 = (b,a,d) disappear.
//        d                 d
// Inverse: edge division of a–(merged b) when a stays in place.
#include <string>
#include <vector>

#include "mesher/core/ops.hpp"
#include "mesher/core/ops_util.hpp"

namespace aniquad {
namespace {

/// Whether face f (around `moved` or `gone`) stays unfolded when `gone` becomes `moved` and
/// `moved` sits at p.
bool face_ok_after(const Mesh& m, FaceH f, NodeH gone, NodeH moved, const Vec2& p) {
  Vec2 q[4];
  const auto n = m.face_nodes(f);
  const int k = m.face_size(f);
  for (int i = 0; i < k; ++i) q[i] = (n[i] == gone || n[i] == moved) ? p : m.uv(n[i]);
  return ops_util::face_ok(q, k);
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
  // Link condition: a and b may share no neighbour but c and d (else the collapse pinches
  // the mesh or doubles an edge), and no face but f0, f1 (a quad with a, b opposite would
  // repeat a node). Quads that merely share a corner with the other star are left to the
  // fold check below.
  if (c == d) return OpStatus::LinkCondition;
  bool linked = false;
  ops_util::for_each_face_around(m, b, [&](FaceH f, HalfedgeH out) {
    if (linked || f == f0 || f == f1) return;
    const NodeH y = m.to_node(out);  // reaches every neighbour of b but a and c
    if (y != a && y != c && y != d && m.find_halfedge(a, y).is_valid()) linked = true;
    if (m.is_quad(f) && m.to_node(m.next(out)) == a) linked = true;  // the corner opposite b
  });
  if (linked) return OpStatus::LinkCondition;
  // No fold: every re-attached face around b, and every face around a when a moves.
  bool folds = false;
  ops_util::for_each_face_around(m, b, [&](FaceH f, HalfedgeH) {
    if (!folds && f != f0 && f != f1) folds = !face_ok_after(m, f, b, a, new_uv);
  });
  if (new_uv != m.uv(a))
    ops_util::for_each_face_around(m, a, [&](FaceH f, HalfedgeH) {
      if (!folds && f != f0 && f != f1) folds = !face_ok_after(m, f, b, a, new_uv);
    });
  return folds ? OpStatus::WouldInvert : OpStatus::Ok;
}

NodeH apply_collapse(Mesh& m, HalfedgeH h, const Vec2& new_uv) {
  if (const OpStatus s = check_collapse(m, h, new_uv); s != OpStatus::Ok)
    ops_util::refuse("apply_collapse", "half-edge " + std::to_string(h.idx), s);
  const NodeH a = m.from_node(h);
  const NodeH b = m.to_node(h);
  const FaceH f0 = m.face(h);
  const FaceH f1 = m.face(Mesh::opposite(h));
  // The region is b's star; its outer boundary (through a) is kept, b becomes unused.
  std::vector<FaceH> old;
  std::vector<std::vector<NodeH>> nf;
  ops_util::for_each_face_around(m, b, [&](FaceH f, HalfedgeH) {
    old.push_back(f);
    if (f == f0 || f == f1) return;
    const auto n = m.face_nodes(f);
    std::vector<NodeH> v(n.begin(), n.begin() + m.face_size(f));
    for (NodeH& x : v)
      if (x == b) x = a;
    nf.push_back(std::move(v));
  });
  m.set_uv(a, new_uv);
  m.replace_faces(old, nf);
  ops_util::paranoid_check(m, "apply_collapse");
  return a;
}

}  // namespace aniquad
