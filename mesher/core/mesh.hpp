#pragma once
// The mixed triangle/quad surface mesh of one patch, in the patch's parametric (u,v) space.
//
// Index-based half-edge structure, struct-of-arrays storage:
//   - half-edges come in pairs, one pair per edge: opposite(h) = h ^ 1, edge(h) = h / 2;
//   - a boundary half-edge has no face; boundary half-edges are linked by next/prev along
//     their boundary loop, so circulation around a node works everywhere;
//   - a boundary node's outgoing half-edge is a boundary one (O(1) is_boundary);
//   - faces have 3 or 4 sides and are counter-clockwise in (u,v).
// Deleted entities are marked, never reused during a run; compact() removes them between
// phases and returns old→new maps.
#include <array>
#include <span>
#include <string>
#include <vector>

#include "mesher/core/types.hpp"

namespace aniquad {

/// What a node lies on in the CAD model.
enum class NodeKind : std::uint8_t { Surface, Curve, Vertex };

struct Classification {
  NodeKind kind = NodeKind::Surface;
  int tag = -1;    ///< CAD tag of the surface, curve or point
  double t = 0.0;  ///< curve parameter (kind == Curve)
  auto operator<=>(const Classification&) const = default;
};

/// The data of a new node.
struct NodeData {
  Vec2 uv = Vec2::Zero();
  Vec3 xyz = Vec3::Zero();
  Mat2 M = Mat2::Identity();  ///< parametric metric Jᵀ M3D J
  Classification cls{};
  /// A pole: the chart collapses a whole (u,v) side to this node's 3D point (sphere pole, cone
  /// apex); the (u,v) coordinate that runs along that side (0: u, 1: v). -1 elsewhere.
  std::int8_t pole = -1;
};

/// old→new index maps returned by Mesh::compact(); -1 for removed entities.
struct CompactionMaps {
  std::vector<std::int32_t> node_old2new;
  std::vector<std::int32_t> face_old2new;
};

class Mesh {
 public:
  Mesh() = default;

  /// Builds a mesh from nodes and faces (3 or 4 node ids each, CCW in uv).
  /// Throws std::invalid_argument naming the face and the problem when the input is not a
  /// manifold mesh (an edge used by more than two faces, or twice in the same direction),
  /// refers to unknown nodes, or has a face size other than 3 or 4.
  static Mesh from_faces(std::vector<NodeData> nodes, std::span<const std::vector<NodeH>> faces);
  /// Same as from_faces, with int node ids.
  static Mesh from_index_faces(std::vector<NodeData> nodes, std::span<const std::vector<int>> faces);
  /// Same as from_faces, for triangles only (no per-face allocation: the background stage).
  static Mesh from_triangles(std::vector<NodeData> nodes, std::span<const std::array<int, 3>> tris);
  /// Same as from_faces, each face four node ids, a triangle's fourth −1 (no per-face
  /// allocation: the stitch of sub-patches, a patch rebuilt); its half-edge arrays are reserved
  /// at their size (a mesh to keep as it is: one that grows reallocates them).
  static Mesh from_face_array(std::vector<NodeData> nodes, std::span<const std::array<int, 4>> faces);

  // ---- sizes (allocated = including deleted) ----
  [[nodiscard]] int n_nodes_allocated() const { return static_cast<int>(uv_.size()); }
  [[nodiscard]] int n_halfedges_allocated() const { return static_cast<int>(he_to_.size()); }
  [[nodiscard]] int n_edges_allocated() const { return n_halfedges_allocated() / 2; }
  [[nodiscard]] int n_faces_allocated() const { return static_cast<int>(face_he_.size()); }
  [[nodiscard]] int n_nodes() const { return n_live_nodes_; }
  [[nodiscard]] int n_edges() const { return n_live_edges_; }
  [[nodiscard]] int n_faces() const { return n_live_faces_; }
  [[nodiscard]] int n_triangles() const { return n_live_tris_; }
  [[nodiscard]] int n_quads() const { return n_live_faces_ - n_live_tris_; }

  // ---- node attributes ----
  [[nodiscard]] const Vec2& uv(NodeH n) const { return uv_[n.idx]; }
  [[nodiscard]] const Vec3& xyz(NodeH n) const { return xyz_[n.idx]; }
  [[nodiscard]] const Mat2& metric(NodeH n) const { return M_[n.idx]; }
  [[nodiscard]] const Classification& cls(NodeH n) const { return cls_[n.idx]; }
  /// NodeData::pole of the node (-1: not a pole).
  [[nodiscard]] int pole(NodeH n) const { return pole_[n.idx]; }
  [[nodiscard]] bool is_pole(NodeH n) const { return pole_[n.idx] >= 0; }
  /// Everything add_node() takes, of node n (to copy it into another mesh).
  [[nodiscard]] NodeData node_data(NodeH n) const {
    return {uv_[n.idx], xyz_[n.idx], M_[n.idx], cls_[n.idx], pole_[n.idx]};
  }
  void set_uv(NodeH n, const Vec2& p) { uv_[n.idx] = p; }
  void set_xyz(NodeH n, const Vec3& p) { xyz_[n.idx] = p; }
  void set_metric(NodeH n, const Mat2& M) { M_[n.idx] = M; }
  void set_cls(NodeH n, const Classification& c) { cls_[n.idx] = c; }
  [[nodiscard]] bool is_deleted(NodeH n) const { return node_deleted_[n.idx] != 0; }
  [[nodiscard]] bool is_deleted(EdgeH e) const { return edge_deleted_[e.idx] != 0; }
  [[nodiscard]] bool is_deleted(HalfedgeH h) const { return edge_deleted_[h.idx >> 1] != 0; }
  [[nodiscard]] bool is_deleted(FaceH f) const { return face_deleted_[f.idx] != 0; }

  // ---- connectivity ----
  [[nodiscard]] static HalfedgeH opposite(HalfedgeH h) { return HalfedgeH(h.idx ^ 1); }
  [[nodiscard]] static EdgeH edge(HalfedgeH h) { return EdgeH(h.idx >> 1); }
  [[nodiscard]] static HalfedgeH halfedge(EdgeH e, int i) { return HalfedgeH(2 * e.idx + i); }
  [[nodiscard]] NodeH to_node(HalfedgeH h) const { return he_to_[h.idx]; }
  [[nodiscard]] NodeH from_node(HalfedgeH h) const { return he_to_[h.idx ^ 1]; }
  [[nodiscard]] HalfedgeH next(HalfedgeH h) const { return he_next_[h.idx]; }
  [[nodiscard]] HalfedgeH prev(HalfedgeH h) const { return he_prev_[h.idx]; }
  [[nodiscard]] FaceH face(HalfedgeH h) const { return he_face_[h.idx]; }
  [[nodiscard]] HalfedgeH halfedge(NodeH n) const { return node_he_[n.idx]; }  ///< outgoing
  [[nodiscard]] HalfedgeH halfedge(FaceH f) const { return face_he_[f.idx]; }
  [[nodiscard]] int face_size(FaceH f) const { return face_size_[f.idx]; }
  [[nodiscard]] bool is_triangle(FaceH f) const { return face_size_[f.idx] == 3; }
  [[nodiscard]] bool is_quad(FaceH f) const { return face_size_[f.idx] == 4; }
  /// Next outgoing half-edge around from_node(h), counter-clockwise.
  [[nodiscard]] HalfedgeH ccw_rotated(HalfedgeH h) const { return opposite(prev(h)); }
  /// Next outgoing half-edge around from_node(h), clockwise.
  [[nodiscard]] HalfedgeH cw_rotated(HalfedgeH h) const { return next(opposite(h)); }

  [[nodiscard]] bool is_boundary(HalfedgeH h) const { return !face(h).is_valid(); }
  [[nodiscard]] bool is_boundary(EdgeH e) const {
    return is_boundary(halfedge(e, 0)) || is_boundary(halfedge(e, 1));
  }
  /// True when the node has a boundary half-edge (isolated nodes count as boundary).
  [[nodiscard]] bool is_boundary(NodeH n) const {
    HalfedgeH h = halfedge(n);
    return !h.is_valid() || is_boundary(h);
  }
  [[nodiscard]] bool is_isolated(NodeH n) const { return !halfedge(n).is_valid(); }

  /// The half-edge from a to b, or invalid. O(valence of a).
  [[nodiscard]] HalfedgeH find_halfedge(NodeH a, NodeH b) const;
  /// Outgoing half-edges of n in counter-clockwise order, starting at halfedge(n).
  [[nodiscard]] std::vector<HalfedgeH> outgoing(NodeH n) const;
  /// Faces around n, counter-clockwise (boundary gaps skipped).
  [[nodiscard]] std::vector<FaceH> faces_around(NodeH n) const;
  [[nodiscard]] int valence(NodeH n) const;
  /// Node ids of a face, CCW, starting at from_node(halfedge(f)) (the order given on creation);
  /// the 4th is invalid for a triangle.
  [[nodiscard]] std::array<NodeH, 4> face_nodes(FaceH f) const {
    std::array<NodeH, 4> out{};
    HalfedgeH h = halfedge(f);
    for (int i = 0; i < face_size(f); ++i) {
      out[i] = from_node(h);
      h = next(h);
    }
    return out;
  }
  [[nodiscard]] std::vector<HalfedgeH> face_halfedges(FaceH f) const;

  // ---- iteration over live entities (in index order: deterministic) ----
  template <class F>
  void for_each_node(F&& fn) const {
    for (int i = 0; i < n_nodes_allocated(); ++i)
      if (!node_deleted_[i]) fn(NodeH(i));
  }
  template <class F>
  void for_each_edge(F&& fn) const {
    for (int i = 0; i < n_edges_allocated(); ++i)
      if (!edge_deleted_[i]) fn(EdgeH(i));
  }
  template <class F>
  void for_each_face(F&& fn) const {
    for (int i = 0; i < n_faces_allocated(); ++i)
      if (!face_deleted_[i]) fn(FaceH(i));
  }

  // ---- mutation ----
  /// Adds an isolated node.
  NodeH add_node(const NodeData& d);

  /// The one mutation primitive the elementary operations are built on.
  /// Removes old_faces and fills the same region with new_faces (3 or 4 node ids each, CCW).
  /// Edges on the region's outer boundary are kept; interior edges are reused when the new
  /// faces use them, created when new, deleted when no face uses them any more; nodes that
  /// were interior to the region and are used by no new face are deleted.
  /// Preconditions (checked by the callers' check_… functions, asserted in debug builds):
  /// the new faces cover exactly the region of the old faces, with the same outer boundary
  /// half-edges, and the result is manifold. Returns the new faces, in new_faces order.
  /// Invalidates nothing but the removed handles. O(size of the region).
  std::vector<FaceH> replace_faces(std::span<const FaceH> old_faces,
                                   std::span<const std::vector<NodeH>> new_faces);

  /// Removes deleted entities; returns the old→new maps. Invalidates every handle.
  CompactionMaps compact();

 private:
  friend struct MeshCorruptor;  ///< tests/core/test_validate.cpp breaks invariants on purpose

  /// from_faces' work: nf faces, face f has size(f) nodes, its i-th is node(f, i); half-edge
  /// arrays reserved at their size (exact_edges) or with room for as many edges again.
  template <class Size, class Node>
  static Mesh build(std::vector<NodeData> nodes, std::size_t nf, Size size, Node node, bool exact_edges);
  HalfedgeH new_edge(NodeH a, NodeH b);  ///< returns a→b; opposite is b→a
  void link_face(FaceH f, std::span<const HalfedgeH> hs);
  void repair_node_halfedge(NodeH n);

  // nodes
  std::vector<Vec2> uv_;
  std::vector<Vec3> xyz_;
  std::vector<Mat2> M_;
  std::vector<Classification> cls_;
  std::vector<std::int8_t> pole_;
  std::vector<HalfedgeH> node_he_;
  std::vector<std::uint8_t> node_deleted_;
  // half-edges (edge = pair)
  std::vector<NodeH> he_to_;
  std::vector<HalfedgeH> he_next_;
  std::vector<HalfedgeH> he_prev_;
  std::vector<FaceH> he_face_;
  std::vector<std::uint8_t> edge_deleted_;
  // faces
  std::vector<HalfedgeH> face_he_;
  std::vector<std::uint8_t> face_size_;
  std::vector<std::uint8_t> face_deleted_;

  int n_live_nodes_ = 0;
  int n_live_edges_ = 0;
  int n_live_faces_ = 0;
  int n_live_tris_ = 0;

  // scratch of replace_faces, kept so that local operations do not allocate once warmed up
  struct LocalHe {
    std::uint64_t key;
    HalfedgeH h;
  };
  std::vector<LocalHe> scratch_he_;
  std::vector<NodeH> scratch_nodes_;
};

/// Signed area of triangle (a,b,c) in the plane (positive when CCW).
[[nodiscard]] inline double signed_area(const Vec2& a, const Vec2& b, const Vec2& c) {
  return 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
}

/// Signed (u,v) area of a face (shoelace formula).
[[nodiscard]] double face_area_uv(const Mesh& m, FaceH f);

/// True when every corner of the face turns left in (u,v) (a strictly convex quad or a
/// positive triangle): the face is not inverted.
[[nodiscard]] bool is_face_valid_uv(const Mesh& m, FaceH f);

}  // namespace aniquad
