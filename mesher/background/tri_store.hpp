#pragma once
// The remesher's private working triangulation: flat arrays, O(1) local operations, no heap
// allocation per operation (scratch buffers are reused). Triangles are CCW in (u,v); edge i of
// a triangle is the one opposite its vertex i; a neighbour link is 3·t + i of the triangle on
// the other side, or -1 on the patch boundary. Dead triangles go to a free list and are reused
// (deterministically: LIFO). The result is turned into an aniquad::Mesh at the end
// (to_mesh in background.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mesher/core/mesh.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::bg {

inline int nx3(int i) {
  return i == 2 ? 0 : i + 1;
}
inline int pv3(int i) {
  return i == 0 ? 2 : i - 1;
}

/// Twice the signed area of (a,b,c).
inline double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// Metric length of a→b: mean of the lengths in the two end metrics (metric::length's rule).
inline double mlen(const Vec2& a, const Vec2& b, const Mat2& Ma, const Mat2& Mb) {
  const Vec2 d = b - a;
  return 0.5 * (std::sqrt(std::max(0.0, d.dot(Ma * d))) + std::sqrt(std::max(0.0, d.dot(Mb * d))));
}

/// Metric quality 4√3·area_M / Σ l_M² ∈ (−1, 1] in the mean of the corner metrics (1: an
/// equilateral triangle in the metric; ≤ 0: inverted in (u,v)).
inline double mquality(const Vec2& a, const Vec2& b, const Vec2& c, const Mat2& Ma, const Mat2& Mb,
                       const Mat2& Mc) {
  const Mat2 M = (Ma + Mb + Mc) / 3.0;
  const Vec2 e0 = b - a, e1 = c - b, e2 = a - c;
  const double s = e0.dot(M * e0) + e1.dot(M * e1) + e2.dot(M * e2);
  const double o = orient(a, b, c);
  // A (u,v) sliver (twice its area under 1e-5 of its squared edges: a turn sine about 1e-5,
  // far below any triangle of unit metric size at the largest anisotropy, 1000:1) counts as
  // inverted, so that swaps remove it and no operation makes one.
  if (!(o > 1e-5 * (e0.squaredNorm() + e1.squaredNorm() + e2.squaredNorm()))) return -1.0;
  const double area = 0.5 * o * std::sqrt(std::max(0.0, M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0)));
  return s > 0.0 ? 4.0 * std::sqrt(3.0) * area / s : -1.0;
}

struct TriStore {
  // vertices
  std::vector<Vec2> p;
  std::vector<Mat2> M;
  std::vector<Vec3> x;
  std::vector<Classification> cls;
  std::vector<std::uint8_t> fixed;  ///< boundary vertex: never moved or removed
  std::vector<std::uint8_t> vdead;
  std::vector<int> vtri;  ///< a live triangle using the vertex
  /// Poles (set_pole): per vertex -1, or the (u,v) coordinate (0: u, 1: v) along which the
  /// vertex's degenerate curve runs. Empty while the patch has no pole (the common case).
  std::vector<std::int8_t> pole;
  // triangles
  std::vector<std::array<int, 3>> tv;
  std::vector<std::array<int, 3>> tn;
  std::vector<std::uint8_t> tdead;
  std::vector<std::uint32_t> stamp;  ///< pass number that last touched the triangle
  /// When set, every triangle stamped is also appended here (the remesher's work lists, so
  /// that a refinement pass visits what changed instead of every triangle).
  std::vector<int>* touched = nullptr;
  void mark(int t) {
    stamp[t] = pass;
    if (touched != nullptr) touched->push_back(t);
  }
  std::vector<int> free_tris;
  std::uint32_t pass = 1;
  int n_live_tris = 0;
  // scratch for ball walks
  std::vector<int> ball_buf;
  std::vector<int> ring_buf;
  std::vector<std::uint32_t> vmark;
  std::uint32_t mark_counter = 0;

  int add_vertex(const Vec2& uv, const Mat2& m, const Vec3& xyz, const Classification& c, bool is_fixed);
  /// Marks v as a pole: the single node of a degenerate curve (a whole side of the (u,v)
  /// rectangle at one 3D point, e.g. a cone apex) whose (u,v) coordinate `free` is arbitrary.
  void set_pole(int v, int free);
  [[nodiscard]] bool is_pole(int v) const { return !pole.empty() && pole[static_cast<std::size_t>(v)] >= 0; }
  /// Where pole v is seen from q: the point of its degenerate side nearest to q in (u,v)
  /// (q's free coordinate). Lengths and shapes at a pole are measured from there, since the
  /// chart collapses the whole side onto the pole: r(seen_from(v, q)) is the pole's 3D point.
  [[nodiscard]] Vec2 seen_from(int v, const Vec2& q) const {
    Vec2 r = p[static_cast<std::size_t>(v)];
    const int f = pole[static_cast<std::size_t>(v)];
    r[f] = q[f];
    return r;
  }
  /// Metric length of the edge a–b (mlen; at a pole, from seen_from in the other end's metric,
  /// the pole's own metric being singular).
  [[nodiscard]] double len(int a, int b) const {
    if (is_pole(a)) return mlen(seen_from(a, p[b]), p[b], M[b], M[b]);
    if (is_pole(b)) return mlen(p[a], seen_from(b, p[a]), M[a], M[a]);
    return mlen(p[a], p[b], M[a], M[b]);
  }
  /// Metric quality of (a,b,c) (mquality). With a pole corner: −1 if inverted in (u,v), else
  /// the quality of the triangle with the pole seen from the mid-point of the opposite edge
  /// and the mean metric of the other two corners (≤ 0: folded on the surface).
  [[nodiscard]] double tri_quality(int a, int b, int c) const {
    if (pole.empty() || (pole[a] < 0 && pole[b] < 0 && pole[c] < 0))
      return mquality(p[a], p[b], p[c], M[a], M[b], M[c]);
    return pole_quality(a, b, c);
  }
  /// tri_quality of a triangle with a pole corner (out of line: rare).
  [[nodiscard]] double pole_quality(int a, int b, int c) const;
  int new_tri(int a, int b, int c);
  void kill_tri(int t);
  /// tn at half-edge ht = o, and the reverse link when o >= 0.
  void link(int ht, int o) {
    tn[ht / 3][ht % 3] = o;
    if (o >= 0) tn[o / 3][o % 3] = ht;
  }
  [[nodiscard]] int local(int t, int v) const {
    return tv[t][0] == v ? 0 : (tv[t][1] == v ? 1 : (tv[t][2] == v ? 2 : -1));
  }
  /// Fills ball_buf with 3·t + (local index of v) for every triangle around v, CCW when the
  /// ball is closed. Returns true when v is interior (closed ball).
  bool ball(int v);
  /// The half-edge 3·t + i whose edge goes a→b CCW in t (a = tv[t][i+1], b = tv[t][i+2]), or -1.
  [[nodiscard]] int find_edge(int a, int b);

  /// Splits the interior edge (t,i) at vertex m (already added, on the edge). 2 → 4 triangles.
  void split(int t, int i, int m);
  /// True when the two triangles at interior edge (t,i) form a strictly convex quad.
  [[nodiscard]] bool can_swap(int t, int i) const;
  /// Swaps the interior edge (t,i); the new edge is edge 1 of t. Precondition: can_swap.
  void swap(int t, int i);
  /// Collapses the edge (t,i), removing vertex rm (one of its ends, interior, not fixed) into
  /// the other end. Refused (returns false, nothing changed) on a link-condition failure, an
  /// inverted result, or a new edge longer than lmax. O(valence²).
  bool collapse(int t, int i, int rm, double lmax);
  /// Renumbers live vertices and triangles along a Morton curve of (u,v) (ties on the old id)
  /// and drops dead entities, so that neighbours sit close in memory. Invalidates every id.
  /// O(N log N).
  void renumber();
  [[nodiscard]] double edge_len(int t, int i) const { return len(tv[t][nx3(i)], tv[t][pv3(i)]); }
  [[nodiscard]] double quality(int t) const { return tri_quality(tv[t][0], tv[t][1], tv[t][2]); }
};

}  // namespace aniquad::bg
