#pragma once
#include <array>
#include <initializer_list>
#include <vector>
// Helpers shared by the elementary operations (ops_*.cpp) and by validate(): the (u,v) fold
// predicates and the "is this node fixed" rule. Header-only, allocation-free.
#include <cmath>
#include <string>

#include "mesher/core/mesh.hpp"
#include "mesher/core/ops.hpp"

namespace aniquad::ops_util {

/// A node the operations never move or remove: on the patch boundary, or classified on a
/// curve / CAD vertex (curves are fixed once discretised).
[[nodiscard]] inline bool is_fixed(const Mesh& m, NodeH n) {
  return m.is_boundary(n) || m.cls(n).kind != NodeKind::Surface;
}

[[nodiscard]] inline bool node_ok(const Mesh& m, NodeH n) {
  return n.idx >= 0 && n.idx < m.n_nodes_allocated() && !m.is_deleted(n);
}
[[nodiscard]] inline bool edge_ok(const Mesh& m, EdgeH e) {
  return e.idx >= 0 && e.idx < m.n_edges_allocated() && !m.is_deleted(e);
}

/// signed_area(a,b,c), evaluated from the lexicographically smallest corner, so that every
/// rotation of the same triangle gives the same rounded value: a face's validity must not
/// depend on which corner it happens to be stored from (a split undone by a collapse gives
/// back the same triangles, starting elsewhere).
[[nodiscard]] inline double area(const Vec2& a, const Vec2& b, const Vec2& c) {
  auto less = [](const Vec2& p, const Vec2& q) { return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y()); };
  if (less(b, a) && !less(c, b)) return signed_area(b, c, a);
  if (less(c, a) && less(c, b)) return signed_area(c, a, b);
  return signed_area(a, b, c);
}

/// A positive (CCW, non-degenerate) triangle.
[[nodiscard]] inline bool tri_ok(const Vec2& a, const Vec2& b, const Vec2& c) {
  return area(a, b, c) > 0.0;
}

/// A strictly convex CCW quad: every corner turns left.
[[nodiscard]] inline bool quad_convex(const Vec2& p0, const Vec2& p1, const Vec2& p2, const Vec2& p3) {
  return tri_ok(p3, p0, p1) && tri_ok(p0, p1, p2) && tri_ok(p1, p2, p3) && tri_ok(p2, p3, p0);
}

/// A simple CCW quad of positive area, possibly with one reflex corner but no straight (180°)
/// one: one of its diagonals cuts it into two positive triangles (which then lie on opposite
/// sides of that diagonal), and no corner is degenerate (a zero Jacobian there).
[[nodiscard]] inline bool quad_simple(const Vec2& p0, const Vec2& p1, const Vec2& p2, const Vec2& p3) {
  if (area(p3, p0, p1) == 0.0 || area(p0, p1, p2) == 0.0 || area(p1, p2, p3) == 0.0 ||
      area(p2, p3, p0) == 0.0)
    return false;
  return (tri_ok(p0, p1, p2) && tri_ok(p0, p2, p3)) || (tri_ok(p1, p2, p3) && tri_ok(p1, p3, p0));
}

/// The fold rule of every operation for a face with the given corners: triangles positive,
/// quads simple and positive (merging may create non-convex quads, see check_merge_quad).
[[nodiscard]] inline bool face_ok(const Vec2* p, int k) {
  return k == 3 ? tri_ok(p[0], p[1], p[2]) : quad_simple(p[0], p[1], p[2], p[3]);
}

/// Metric length of a→b: mean of the lengths in the two end metrics (metric.hpp's rule),
/// computed inline so the core ops do not depend on metric.cpp.
[[nodiscard]] inline double metric_length(const Mesh& m, NodeH a, NodeH b) {
  const Vec2 d = m.uv(b) - m.uv(a);
  return 0.5 * (std::sqrt(d.dot(m.metric(a) * d)) + std::sqrt(d.dot(m.metric(b) * d)));
}

/// Calls fn(face, out) for every face around n, out = the face's half-edge leaving n.
template <class Fn>
void for_each_face_around(const Mesh& m, NodeH n, Fn&& fn) {
  const HalfedgeH h0 = m.halfedge(n);
  if (!h0.is_valid()) return;
  HalfedgeH h = h0;
  do {
    if (!m.is_boundary(h)) fn(m.face(h), h);
    h = m.ccw_rotated(h);
  } while (h != h0);
}

/// Per-thread scratch of the applies, so that they run allocation-free once warmed up (the
/// SMT calls them in its inner loops). Each apply uses its own members only while it runs.
struct Scratch {
  std::vector<std::vector<NodeH>> faces;   ///< the new faces of replace_faces
  std::vector<FaceH> region;               ///< the old faces
  std::vector<EdgeH> crossed, queue;       ///< recovery
  std::vector<std::array<NodeH, 2>> done;  ///< recovery's swaps
};
[[nodiscard]] Scratch& scratch();

/// scratch().faces holding exactly the given faces (capacity kept).
inline std::vector<std::vector<NodeH>>& new_faces(std::initializer_list<std::initializer_list<NodeH>> fs) {
  auto& out = scratch().faces;
  out.resize(fs.size());
  std::size_t i = 0;
  for (const auto& f : fs) out[i++].assign(f.begin(), f.end());
  return out;
}

/// The throw behind every apply_…: applying a refused operation would corrupt the mesh.
[[noreturn]] void refuse(const char* op, const std::string& what, OpStatus s);

/// Paranoid mode (-DANIQUAD_PARANOID=ON): validates the whole mesh (topology, orientation with
/// simple quads allowed) after every apply_… and throws std::logic_error naming the operation.
/// A no-op otherwise.
void paranoid_check(const Mesh& m, const char* op);

}  // namespace aniquad::ops_util
