#pragma once
// The elementary mesh modifications of the paper's §2.2, each as check + apply.
// Every check returns OpStatus::Ok or the reason it refuses; every apply asserts its check.
// All refuse edits that would fold the (u,v) domain, touch the patch boundary (curves are
// fixed once discretised) or break the CAD classification.
#include <array>
#include <functional>
#include <vector>

#include "mesher/core/mesh.hpp"

namespace aniquad {

enum class OpStatus : std::uint8_t {
  Ok,
  Deleted,        ///< a handle refers to a deleted entity
  BoundaryEdge,   ///< the edge lies on the patch boundary
  BoundaryNode,   ///< the node lies on the patch boundary (or on a curve / CAD vertex)
  NotTriangles,   ///< a face involved is not a triangle
  NotConvex,      ///< swap: the two triangles do not form a strictly convex quad (eq. of §2.2 (1))
  WouldInvert,    ///< the result would have a face with non-positive (u,v) area / fold
  LinkCondition,  ///< collapse: the end nodes share more neighbours than the two opposite ones
  EdgeExists,     ///< swap / recovery: the new edge is already in the mesh
  WrongValence,   ///< node deletion: the node is not surrounded by 3 or 4 triangles
  NotFound,       ///< the edges asked for do not exist or do not form a closed loop
  Locked,         ///< recovery: a crossed edge is locked by the caller
  NoProgress,     ///< recovery: the swap sequence did not converge
  NotSimple,      ///< merge: the loop does not enclose a simply connected set of triangles
};

[[nodiscard]] const char* to_string(OpStatus s);

/// Edge swap (Fig. 2). Inverse: swap of the new edge.
///      c                c
///     / \              /|\     .
///    a---b    ==>     a | b
///     \ /              \|/
///      d                d
[[nodiscard]] OpStatus check_swap(const Mesh& m, EdgeH e);
/// Returns the new edge c–d.
EdgeH apply_swap(Mesh& m, EdgeH e);

/// Edge collapse (Fig. 3): node b = to_node(h) is merged into a = from_node(h), which moves
/// to new_uv; the two triangles beside the edge are deleted. Faces around b (triangles or
/// quads) are re-attached to a. b must be a surface node; if a is not, new_uv must be a's uv.
/// Inverse: edge division (when a stays in place).
[[nodiscard]] OpStatus check_collapse(const Mesh& m, HalfedgeH h, const Vec2& new_uv);
/// Returns the surviving node a (the caller updates its xyz and metric when it moved).
NodeH apply_collapse(Mesh& m, HalfedgeH h, const Vec2& new_uv);

/// Edge division (Fig. 4): a new node at d.uv (normally the midpoint) splits the edge and
/// each adjacent triangle in two. Interior edges between two triangles only.
/// Inverse: collapse of the new node into either end.
[[nodiscard]] OpStatus check_split(const Mesh& m, EdgeH e, const Vec2& at_uv);
/// Returns the new node.
NodeH apply_split(Mesh& m, EdgeH e, const NodeData& d);

/// Node deletion (Fig. 5): an interior node surrounded by 3 triangles is removed (one triangle
/// is left), or by 4 triangles (two triangles across the shorter diagonal, measured in the
/// metric). Inverse: none elementary (a split then a swap).
[[nodiscard]] OpStatus check_delete_node(const Mesh& m, NodeH n);
/// Returns the new faces.
std::vector<FaceH> apply_delete_node(Mesh& m, NodeH n);

/// Edge recovery (Fig. 6): makes the straight (u,v) segment a–b an edge by swapping the
/// triangle edges it crosses. Edges for which is_locked returns true are never swapped
/// (the merging front, quads). On failure the swaps done are undone in reverse order, so the
/// mesh is exactly as before. Returns the edge on success.
struct RecoverResult {
  OpStatus status = OpStatus::NotFound;
  EdgeH edge;
  int n_swaps = 0;
};
RecoverResult recover_edge(Mesh& m, NodeH a, NodeH b, const std::function<bool(EdgeH)>& is_locked = {});

/// Merging (Fig. 7d): the four half-edges n0→n1→n2→n3→n0 (all existing, CCW around the
/// region on their left) enclose only triangles; they are replaced by the quad (n0,n1,n2,n3)
/// and the nodes strictly inside are deleted. Refused when the quad would fold (not a simple
/// polygon of positive area in (u,v)) or an enclosed node is not a surface node.
[[nodiscard]] OpStatus check_merge_quad(const Mesh& m, const std::array<NodeH, 4>& loop);
FaceH apply_merge_quad(Mesh& m, const std::array<NodeH, 4>& loop);

}  // namespace aniquad
