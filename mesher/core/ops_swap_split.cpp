// Edge swap (Fig. 2) and edge division (Fig. 4), both on the two triangles beside an edge.
//
//   h = halfedge(e, 0) runs a→b; f0 = (a,b,c) on its left, f1 = (b,a,d) on its right.
//        c
//       / \ .
//      a-h->b
//       \ /
//        d
#include <array>
#include <string>
#include <vector>

#include "mesher/core/convex.hpp"
#include "mesher/core/ops.hpp"
#include "mesher/core/ops_util.hpp"

namespace aniquad {
namespace {

using ops_util::tri_ok;

struct Diamond {
  NodeH a, b, c, d;
  FaceH f0, f1;
};

Diamond diamond(const Mesh& m, EdgeH e) {
  const HalfedgeH h = Mesh::halfedge(e, 0);
  const HalfedgeH o = Mesh::opposite(h);
  return {m.from_node(h), m.to_node(h), m.to_node(m.next(h)), m.to_node(m.next(o)), m.face(h), m.face(o)};
}

/// The topological part shared by swap and split: an interior edge between two triangles.
OpStatus check_diamond(const Mesh& m, EdgeH e) {
  if (!ops_util::edge_ok(m, e)) return OpStatus::Deleted;
  if (m.is_boundary(e)) return OpStatus::BoundaryEdge;
  const HalfedgeH h = Mesh::halfedge(e, 0);
  if (!m.is_triangle(m.face(h)) || !m.is_triangle(m.face(Mesh::opposite(h)))) return OpStatus::NotTriangles;
  return OpStatus::Ok;
}

}  // namespace

OpStatus check_swap(const Mesh& m, EdgeH e) {
  if (const OpStatus s = check_diamond(m, e); s != OpStatus::Ok) return s;
  const Diamond q = diamond(m, e);
  // Topology before geometry: c–d may already exist (e.g. around a valence-3 node).
  if (q.c == q.d || m.find_halfedge(q.c, q.d).is_valid()) return OpStatus::EdgeExists;
  // §2.2 (1): the two angles at each end of a–b sum to less than 180°, i.e. the quad
  // (a,d,b,c) is strictly convex (by is_convex's margins); then both new triangles are too.
  const std::array<Vec2, 4> quad{m.uv(q.a), m.uv(q.d), m.uv(q.b), m.uv(q.c)};
  if (!is_convex(quad.data(), 4)) return OpStatus::NotConvex;
  return OpStatus::Ok;
}

EdgeH apply_swap(Mesh& m, EdgeH e) {
  if (const OpStatus s = check_swap(m, e); s != OpStatus::Ok)
    ops_util::refuse("apply_swap", "edge " + std::to_string(e.idx), s);
  const Diamond q = diamond(m, e);
  const FaceH old[2] = {q.f0, q.f1};
  m.replace_faces(old, ops_util::new_faces({{q.c, q.a, q.d}, {q.c, q.d, q.b}}));
  ops_util::paranoid_check(m, "apply_swap");
  return Mesh::edge(m.find_halfedge(q.c, q.d));
}

OpStatus check_split(const Mesh& m, EdgeH e, const Vec2& at_uv) {
  if (const OpStatus s = check_diamond(m, e); s != OpStatus::Ok) return s;
  const Diamond q = diamond(m, e);
  const Vec2 &a = m.uv(q.a), &b = m.uv(q.b), &c = m.uv(q.c), &d = m.uv(q.d);
  if (!tri_ok(a, at_uv, c) || !tri_ok(at_uv, b, c) || !tri_ok(b, at_uv, d) || !tri_ok(at_uv, a, d))
    return OpStatus::WouldInvert;
  return OpStatus::Ok;
}

NodeH apply_split(Mesh& m, EdgeH e, const NodeData& d) {
  if (const OpStatus s = check_split(m, e, d.uv); s != OpStatus::Ok)
    ops_util::refuse("apply_split", "edge " + std::to_string(e.idx), s);
  if (d.cls.kind != NodeKind::Surface)
    ops_util::refuse("apply_split", "a new node on an interior edge classified on a curve/vertex",
                     OpStatus::BoundaryNode);
  const Diamond q = diamond(m, e);
  const NodeH p = m.add_node(d);
  const FaceH old[2] = {q.f0, q.f1};
  m.replace_faces(old, ops_util::new_faces({{q.a, p, q.c}, {p, q.b, q.c}, {q.b, p, q.d}, {p, q.a, q.d}}));
  ops_util::paranoid_check(m, "apply_split");
  return p;
}

}  // namespace aniquad
