#pragma once
// The elementary mesh modifications of the paper's §2.2, each as check + apply: the one layer
// of operations the SMT (mesher/smt/local_ops.hpp wraps them with its metric updates and
// counts) and the tests use. Every check returns OpStatus::Ok or the reason it refuses; every
// apply asserts its check. All refuse edits that would fold the (u,v) domain (every face
// strictly convex, convex.hpp), touch the patch boundary (curves are fixed once discretised)
// or break the CAD classification. In paranoid mode (set_paranoid, or the build option
// ANIQUAD_PARANOID) every apply validates the whole mesh after it.
#include <array>
#include <functional>
#include <limits>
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
  TooLarge,       ///< merge: the loop encloses more triangles than allowed
};

/// Paranoid mode: every apply_… validates the whole mesh after it (validate(), simple quads
/// allowed) and throws std::logic_error naming the operation. O(mesh) per operation: for
/// tests and diagnosis. Off by default unless built with -DANIQUAD_PARANOID=ON. Process-wide.
void set_paranoid(bool on);
[[nodiscard]] bool paranoid();
/// In paranoid mode, validates the mesh after an operation composed elsewhere (the SMT's
/// fallback, seams, pole fans, post-processing, cavity repair) as every apply_… does; a no-op
/// otherwise.
void validate_if_paranoid(const Mesh& m, const char* op);

/// How an operation moves a node it keeps to a new (u,v): by default only uv is set; the SMT
/// passes its own, which evaluates xyz and the metric there.
using NodeMover = std::function<void(Mesh&, NodeH, const Vec2&)>;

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
/// to new_uv (through `move`); the two triangles beside the edge are deleted. Faces around b
/// (triangles or quads) are re-attached to a. b must be a surface node; if a is not, new_uv
/// must be a's uv. Link condition: a and b share no neighbour but the two opposite ones and no
/// other face; every face re-attached or moved stays strictly convex. Inverse: edge division
/// (when a stays in place).
[[nodiscard]] OpStatus check_collapse(const Mesh& m, HalfedgeH h, const Vec2& new_uv);
/// Returns the surviving node a.
NodeH apply_collapse(Mesh& m, HalfedgeH h, const Vec2& new_uv, const NodeMover& move = {});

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
/// triangle edges it crosses (Sloan's queue: an edge whose quad is not convex goes to the
/// back; at most 64 crossed edges and 20 per crossed edge + 40 tries). An edge for which
/// is_locked returns true is never swapped: reaching one ends the recovery (the merging front,
/// quads). On failure the swaps done are undone in reverse order. Returns the edge on success.
struct RecoverResult {
  OpStatus status = OpStatus::NotFound;
  EdgeH edge;
  int n_swaps = 0;      ///< swaps kept (0 on failure)
  int swaps_total = 0;  ///< swaps done, those undone on failure included
};
RecoverResult recover_edge(Mesh& m, NodeH a, NodeH b, const std::function<bool(EdgeH)>& is_locked = {});

/// Merging (Fig. 7d): the four half-edges n0→n1→n2→n3→n0 (all existing, CCW around the
/// region on their left) enclose only triangles; they are replaced by the quad (n0,n1,n2,n3)
/// and the nodes strictly inside are deleted. Refused when the quad would not be strictly
/// convex in (u,v) or an enclosed node is not a surface node.
/// At most max_triangles enclosed (else TooLarge); `region`, when given, receives them (in
/// the order they are replaced).
[[nodiscard]] OpStatus check_merge_quad(const Mesh& m, const std::array<NodeH, 4>& loop,
                                        int max_triangles = std::numeric_limits<int>::max(),
                                        std::vector<FaceH>* region = nullptr);
FaceH apply_merge_quad(Mesh& m, const std::array<NodeH, 4>& loop);

}  // namespace aniquad
