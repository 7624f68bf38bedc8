// Node deletion (Fig. 5): an interior node with 3 or 4 triangles around it is removed.
//
//   three triangles:          four triangles:
//        p2                      p3----p2          p3----p2
//       / | \                    | \  / |          |   / |
//      /  n  \      ==>          |  n   |   ==>    |  /  |   (shorter diagonal in the metric)
//     /  / \  \                  | /  \ |          | /   |
//    p0-------p1                 p0----p1          p0----p1
// Inverse: none elementary (a split, then a swap in the 4-triangle case).
#include <algorithm>
#include <string>
#include <vector>

#include "mesher/core/ops.hpp"
#include "mesher/core/ops_util.hpp"

namespace aniquad {
namespace {

using ops_util::tri_ok;

struct Ring {
  OpStatus status = OpStatus::Ok;
  int k = 0;         ///< number of triangles around the node
  NodeH p[4]{};      ///< neighbours, counter-clockwise
  FaceH f[4]{};      ///< faces around the node
  int diagonal = 0;  ///< 4-case: 0 = p0–p2, 1 = p1–p3
};

Ring fail(OpStatus s) {
  Ring r;
  r.status = s;
  return r;
}

Ring ring(const Mesh& m, NodeH n) {
  Ring r;
  if (!ops_util::node_ok(m, n)) return fail(OpStatus::Deleted);
  if (ops_util::is_fixed(m, n)) return fail(OpStatus::BoundaryNode);
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    if (r.k == 4) return fail(OpStatus::WrongValence);
    r.p[r.k] = m.to_node(h);
    r.f[r.k] = m.face(h);
    ++r.k;
    h = m.ccw_rotated(h);
  } while (h != h0);
  if (r.k < 3) return fail(OpStatus::WrongValence);
  for (int i = 0; i < r.k; ++i)
    if (!m.is_triangle(r.f[i])) return fail(OpStatus::NotTriangles);
  return r;
}

/// Whether the diagonal p[i]–p[i+2] gives two positive triangles and is not already an edge.
OpStatus diagonal_status(const Mesh& m, const Ring& r, int i) {
  const NodeH a = r.p[i], b = r.p[i + 1], c = r.p[(i + 2) % 4], d = r.p[(i + 3) % 4];
  if (m.find_halfedge(a, c).is_valid()) return OpStatus::EdgeExists;
  if (!tri_ok(m.uv(a), m.uv(b), m.uv(c)) || !tri_ok(m.uv(a), m.uv(c), m.uv(d))) return OpStatus::WouldInvert;
  return OpStatus::Ok;
}

Ring checked_ring(const Mesh& m, NodeH n) {
  Ring r = ring(m, n);
  if (r.status != OpStatus::Ok) return r;
  if (r.k == 3) {
    if (!tri_ok(m.uv(r.p[0]), m.uv(r.p[1]), m.uv(r.p[2]))) r.status = OpStatus::WouldInvert;
    return r;
  }
  // Fig. 5b: the shorter diagonal in the metric; ties break on the smaller node id. When the
  // shorter one would fold (a non-convex ring) the other one is taken instead.
  const double l0 = ops_util::metric_length(m, r.p[0], r.p[2]);
  const double l1 = ops_util::metric_length(m, r.p[1], r.p[3]);
  const int min0 = std::min(r.p[0].idx, r.p[2].idx);
  const int min1 = std::min(r.p[1].idx, r.p[3].idx);
  const int first = (l1 < l0 || (l1 == l0 && min1 < min0)) ? 1 : 0;
  const OpStatus s_first = diagonal_status(m, r, first);
  if (s_first == OpStatus::Ok) {
    r.diagonal = first;
    return r;
  }
  const OpStatus s_second = diagonal_status(m, r, 1 - first);
  r.diagonal = 1 - first;
  r.status = s_second == OpStatus::Ok                                                  ? OpStatus::Ok
             : (s_first == OpStatus::WouldInvert || s_second == OpStatus::WouldInvert) ? OpStatus::WouldInvert
                                                                                       : OpStatus::EdgeExists;
  return r;
}

}  // namespace

OpStatus check_delete_node(const Mesh& m, NodeH n) {
  return checked_ring(m, n).status;
}

std::vector<FaceH> apply_delete_node(Mesh& m, NodeH n) {
  const Ring r = checked_ring(m, n);
  if (r.status != OpStatus::Ok)
    ops_util::refuse("apply_delete_node", "node " + std::to_string(n.idx), r.status);
  std::vector<std::vector<NodeH>> nf;
  if (r.k == 3) {
    nf.push_back({r.p[0], r.p[1], r.p[2]});
  } else {
    const int i = r.diagonal;
    nf.push_back({r.p[i], r.p[i + 1], r.p[(i + 2) % 4]});
    nf.push_back({r.p[i], r.p[(i + 2) % 4], r.p[(i + 3) % 4]});
  }
  std::vector<FaceH> created =
      m.replace_faces(std::span<const FaceH>(r.f, static_cast<std::size_t>(r.k)), nf);
  ops_util::paranoid_check(m, "apply_delete_node");
  return created;
}

}  // namespace aniquad
