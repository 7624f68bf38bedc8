#pragma once
// The SMT's working context and its elementary operations (§2.2), written over
// Mesh::replace_faces with the geometric checks the conversion needs (strict convexity in
// (u,v), patch boundary fixed). Internal to mesher/smt.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "mesher/core/convex.hpp"
#include "mesher/core/mesh.hpp"
#include "mesher/core/metric.hpp"
#include "mesher/core/patch_metric.hpp"
#include "mesher/core/surface_check.hpp"
#include "mesher/smt/smt.hpp"

namespace aniquad::smt {

/// The metric cosine and sine of the corner between a and b, √det M given (the star
/// optimiser's corner terms: one shared denominator).
struct CornerCosSin {
  double cs;
  double sn;
};
[[nodiscard]] inline CornerCosSin corner_cos_sin(const Mat2& M, double sdet, const Vec2& a, const Vec2& b) {
  const double d = std::sqrt(std::max(a.dot(M * a) * b.dot(M * b), 1e-300));
  return {a.dot(M * b) / d, (a.x() * b.y() - a.y() * b.x()) * sdet / d};
}

/// metric_corner_sine with √det M given (the same arithmetic: the same bits).
[[nodiscard]] inline double metric_corner_sine_sd(const Mat2& M, double sdet, const Vec2& a, const Vec2& b) {
  return corner_cos_sin(M, sdet, a, b).sn;
}

// is_convex, kMinTurnSine, kMinEdgeRel: mesher/core/convex.hpp (the fold rule of every operation).

/// star_valid_with over gathered faces (each with k corners x in (u,v), the node at x[self]):
/// every face stays strictly convex with the node at p.
template <class Face>
[[nodiscard]] bool faces_valid_with(const std::vector<Face>& faces, const Vec2& p) {
  for (const Face& F : faces) {
    std::array<Vec2, 4> x = F.x;
    x[F.self] = p;
    if (!is_convex(x.data(), F.k)) return false;
  }
  return true;
}

/// A node's star gathered once (positions, metrics, √det of the corner metrics), for the
/// searches that evaluate many candidate positions of that node while nothing else moves.
struct Star {
  struct Face {
    int k = 0;     ///< 3 or 4 corners
    int self = 0;  ///< the corner that is the node
    std::array<Vec2, 4> x;
    std::array<const Mat2*, 4> M{};
    std::array<double, 4> sdet{};
    /// A quad's corner opposite the node does not move with it: its metric sine and squared
    /// cosine, once (1 and 0 for a triangle).
    double fixed_sine = 1.0;
    double fixed_cos2 = 0.0;
  };
  std::vector<Face> faces;  ///< in the node's counter-clockwise order, as the mesh walks them
  std::vector<Vec2> nbr;    ///< the other ends of the node's edges, same order
  std::vector<const Mat2*> nbr_M;
  std::vector<int> edge_face;    ///< per edge: the index in faces of the face left of it, or −1
  std::vector<double> nbr_len;   ///< per edge: its metric length with the node where it was gathered
  const Mat2* self_M = nullptr;  ///< the node's metric
  void gather(const Mesh& m, NodeH n);
  /// After n moved (its uv and metric changed, nothing else): what gather(m, n) would give
  /// now, without walking the star again (the node's corners' uv and √det).
  void refresh_node(const Mesh& m, NodeH n);
  /// star_valid_with(m, n, p) from the gathered corners, and keeps_lengths(p).
  [[nodiscard]] bool valid_with(const Vec2& p) const;
  /// No edge of the node becomes shorter than kMinEdgeMetricLength with the node at p, unless
  /// it gets no shorter than it was: with faces_valid_with, the guard of the global node moves
  /// (smoothing, optimiser, repair), since a quad with a collapsing edge keeps good corner sines.
  [[nodiscard]] bool keeps_lengths(const Vec2& p) const;
  /// Smallest metric corner sine of the star with the node at p (star_min_sine's value). With
  /// stop_at, a value ≤ stop_at may be returned as soon as the sine is known to be that low.
  [[nodiscard]] double min_sine(const Vec2& p, double stop_at = -2.0) const;
};

/// A node's star read once for the smoothing guard's tests of a few candidate positions: the
/// uv corners (validity: star_valid_with's) and the corners mapped by M^(1/2) at the node
/// (quality: star_quality's values), the quads' corners opposite the node evaluated once.
class GuardStar {
 public:
  void gather(const Mesh& m, NodeH n);
  [[nodiscard]] bool valid_with(const Vec2& p) const { return faces_valid_with(faces_, p); }
  [[nodiscard]] double quality(const Vec2& p) const;

 private:
  struct Face {
    int k = 0;
    int self = 0;
    std::array<Vec2, 4> x;  ///< (u,v)
    std::array<Vec2, 4> t;  ///< M^(1/2) x, M the node's metric
  };
  Mat2 S_;
  double fixed_ = 1.0;
  std::vector<Face> faces_;
};

struct Ctx {
  Mesh& m;
  /// The front's options; null where only the post-processing's operations run (they take
  /// theirs from PostOptions).
  const SmtOptions* opt;
  const PatchMetric* pm;
  SmtCounts& cnt;
  // scratch, reused to keep the inner loops allocation-free in the steady state
  std::vector<FaceH> faces;
  std::vector<std::vector<NodeH>> new_faces;
  std::vector<std::array<NodeH, 2>> pairs;
  double side_length_weight = 0.5;  ///< the weight of this run (SmtOptions::side_length_weights)
  Star star{};                      ///< scratch of the node searches (untangle, optimize)
  GuardStar guard{};                ///< scratch of the local smoothing's guard
};

[[nodiscard]] inline bool is_fixed(const Mesh& m, NodeH n) {
  return m.cls(n).kind != NodeKind::Surface || m.is_boundary(n);
}

/// Metric length of a→b (the core's rule: mean of the two end metrics, eq. A4).
[[nodiscard]] inline double mlen(const Mesh& m, NodeH a, NodeH b) {
  return metric::length(m.uv(a), m.uv(b), m.metric(a), m.metric(b));
}

/// Sine of the corner between a and b (vectors from the corner, b counter-clockwise from a)
/// in the metric M: det(M^(1/2)) (a × b) / (|a|_M |b|_M); negative for a reflex corner.
[[nodiscard]] inline double metric_corner_sine(const Mat2& M, const Vec2& a, const Vec2& b) {
  return metric_corner_sine_sd(M, std::sqrt(std::max(M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0), 0.0)), a, b);
}

/// Metric angle at node o from o→a counter-clockwise to o→b, in M(o) (eq. A5).
[[nodiscard]] inline double mangle(const Mesh& m, NodeH o, NodeH a, NodeH b) {
  return metric::angle(m.metric(o), m.uv(a) - m.uv(o), m.uv(b) - m.uv(o));
}
/// mangle(m, o, a, b) > t (cheaper for t ≥ 1.6: metric::angle_exceeds).
[[nodiscard]] inline bool mangle_exceeds(const Mesh& m, NodeH o, NodeH a, NodeH b, double t) {
  return metric::angle_exceeds(m.metric(o), m.uv(a) - m.uv(o), m.uv(b) - m.uv(o), t);
}

/// Face f stays valid (positive triangle / strictly convex quad) when node n sits at p.
[[nodiscard]] bool face_valid_with(const Mesh& m, FaceH f, NodeH n, const Vec2& p);
/// Every face around n stays valid when n sits at p.
[[nodiscard]] bool star_valid_with(const Mesh& m, NodeH n, const Vec2& p);

/// Fills c.new_faces with the faces given (node lists), for Mesh::replace_faces.
void set_faces(Ctx& c, std::initializer_list<std::initializer_list<NodeH>> fs);

/// Moves node n to p (no check), updating xyz and M: through the evaluator when given, else M
/// kept and xyz moved by an affine fit of its neighbours.
void move_node(Ctx& c, NodeH n, const Vec2& p);
/// A new surface node at p with metric and xyz interpolated from the parents (or evaluated).
NodeH new_node(Ctx& c, const Vec2& p, const NodeH* parents, const double* w, int k);
/// new_node's data without adding the node (for an operation that adds it itself).
[[nodiscard]] NodeData node_data(const Ctx& c, const Vec2& p, const NodeH* parents, const double* w, int k);

/// Minimum metric angle of a triangle or quad (radians), measured at each corner in its metric.
[[nodiscard]] double min_angle(const Mesh& m, FaceH f);

// ---- swap (Fig. 2): edge between two triangles whose union is strictly convex ----
[[nodiscard]] bool can_swap(const Mesh& m, EdgeH e);
/// Returns the new edge.
EdgeH do_swap(Ctx& c, EdgeH e);

// ---- split (Fig. 4): interior edge between two triangles, at its midpoint ----
[[nodiscard]] bool can_split(const Mesh& m, EdgeH e);
NodeH do_split(Ctx& c, EdgeH e);

// ---- collapse (Fig. 3): b = to_node(h) merged into a = from_node(h), a moved to p ----
[[nodiscard]] bool can_collapse(const Mesh& m, HalfedgeH h, const Vec2& p);
NodeH do_collapse(Ctx& c, HalfedgeH h, const Vec2& p);

// ---- node deletion (Fig. 5a): interior node of valence 3 surrounded by triangles ----
[[nodiscard]] bool can_delete_node3(const Mesh& m, NodeH n);
void do_delete_node3(Ctx& c, NodeH n);

// ---- edge recovery (Fig. 6): straight a–b by swaps of triangle–triangle edges ----
/// Edges in `locked` (node pairs) are never swapped. On failure the swaps are undone.
/// Returns the half-edge a→b or invalid.
HalfedgeH recover(Ctx& c, NodeH a, NodeH b, const std::array<NodeH, 4>& locked, int* n_swaps);

// ---- merge (Fig. 7d): the CCW loop n0→n1→n2→n3 encloses only triangles ----
/// Collects the enclosed triangles into c.faces; false when the loop is not closed, encloses
/// a quad or the boundary, more than max_tris triangles, or the quad is not strictly convex.
[[nodiscard]] bool can_merge(Ctx& c, const std::array<NodeH, 4>& q, int max_tris);
/// Applies the merge prepared by can_merge (c.faces). Returns the quad.
FaceH do_merge(Ctx& c, const std::array<NodeH, 4>& q);

}  // namespace aniquad::smt
