#include "mesher/smt/fallback.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

namespace aniquad::smt {
namespace {

bool is_tri(const Mesh& m, FaceH f) {
  return f.is_valid() && !m.is_deleted(f) && m.is_triangle(f);
}

// Boundary of f ∪ g (sharing the edge of hf ∈ f): CCW node list.
void union_polygon(const Mesh& m, HalfedgeH hf, std::vector<NodeH>& poly) {
  poly.clear();
  for (HalfedgeH x = m.next(hf); x != hf; x = m.next(x)) poly.push_back(m.from_node(x));
  const HalfedgeH o = Mesh::opposite(hf);
  for (HalfedgeH x = m.next(o); x != o; x = m.next(x)) poly.push_back(m.from_node(x));
}

// Smallest signed distance from p to the lines of the polygon's edges (> 0: p is strictly in
// the kernel).
double kernel_margin(const Mesh& m, std::span<const NodeH> poly, const Vec2& p) {
  const std::size_t n = poly.size();
  double d = 1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = m.uv(poly[i]), b = m.uv(poly[(i + 1) % n]);
    d = std::min(d, 2.0 * signed_area(a, b, p) / std::max((b - a).norm(), 1e-300));
  }
  return d;
}

Vec2 centroid(const Mesh& m, FaceH f) {
  const auto ns = m.face_nodes(f);
  Vec2 c = Vec2::Zero();
  for (int i = 0; i < m.face_size(f); ++i) c += m.uv(ns[i]);
  return c / m.face_size(f);
}

// A kernel point of f ∪ g (sharing the edge of hf): the midpoint K0 of the shared edge is one
// (it is strictly inside both faces' other half-planes); blends towards the two centroids are
// tried and the one farthest from every edge line is kept. False when none is inside.
bool kernel_point(const Mesh& m, HalfedgeH hf, std::span<const NodeH> poly, Vec2* out) {
  const Vec2 k0 = 0.5 * (m.uv(m.from_node(hf)) + m.uv(m.to_node(hf)));
  const Vec2 c1 = centroid(m, m.face(hf)), c2 = centroid(m, m.face(Mesh::opposite(hf)));
  double best = 0.0;
  bool found = false;
  for (double w1 : {0.0, 0.15, 0.3, 0.5})
    for (double w2 : {0.0, 0.15, 0.3, 0.5}) {
      const Vec2 p = (1.0 - w1 - w2) * k0 + w1 * c1 + w2 * c2;
      const double d = kernel_margin(m, poly, p);
      if (d > best) best = d, *out = p, found = true;
    }
  return found;
}

// Merges two adjacent triangles (hf in the first) when their union is strictly convex.
bool merge_pair(Ctx& c, HalfedgeH hf) {
  Mesh& m = c.m;
  const std::array<NodeH, 4> q{m.from_node(hf), m.to_node(m.next(Mesh::opposite(hf))), m.to_node(hf),
                               m.to_node(m.next(hf))};
  if (!can_merge(c, q, 2)) return false;
  do_merge(c, q);
  return true;
}

// Shortest dual path from triangle t to another triangle through quads; faces in order.
bool dual_path(const Mesh& m, FaceH t, std::vector<FaceH>& path, std::vector<std::int32_t>& from) {
  from.assign(static_cast<std::size_t>(m.n_faces_allocated()), -2);
  std::deque<FaceH> q{t};
  from[t.idx] = -1;
  FaceH goal;
  while (!q.empty() && !goal.is_valid()) {
    const FaceH f = q.front();
    q.pop_front();
    HalfedgeH h = m.halfedge(f);
    for (int k = 0; k < m.face_size(f); ++k, h = m.next(h)) {
      const FaceH g = m.face(Mesh::opposite(h));
      if (!g.is_valid() || from[g.idx] != -2) continue;
      from[g.idx] = f.idx;
      if (m.is_triangle(g)) {
        goal = g;
        break;
      }
      q.push_back(g);
    }
  }
  if (!goal.is_valid()) return false;
  path.clear();
  for (FaceH f = goal; f.is_valid(); f = from[f.idx] >= 0 ? FaceH(from[f.idx]) : FaceH()) path.push_back(f);
  std::reverse(path.begin(), path.end());
  return true;
}

HalfedgeH shared_halfedge(const Mesh& m, FaceH f, FaceH g) {
  HalfedgeH h = m.halfedge(f);
  for (int k = 0; k < m.face_size(f); ++k, h = m.next(h))
    if (m.face(Mesh::opposite(h)) == g) return h;
  return {};
}

// Moves triangle t across quad q (sharing an edge) to the edge q shares with `toward`.
// Returns the new triangle or invalid.
FaceH move_triangle(Ctx& c, FaceH t, FaceH q, FaceH toward) {
  Mesh& m = c.m;
  const HalfedgeH hs = shared_halfedge(m, t, q), hn = shared_halfedge(m, q, toward);
  if (!hs.is_valid() || !hn.is_valid()) return {};
  std::vector<NodeH> poly;
  union_polygon(m, hs, poly);
  const NodeH a = m.from_node(hn), b = m.to_node(hn);
  // Rotate so that poly = [b, …, a]; with K between p and the midpoint of a–b, the triangle
  // (a, b, K) is positive and p stays in the kernel of the rest [b, …, a, K].
  const auto it = std::find(poly.begin(), poly.end(), b);
  std::rotate(poly.begin(), it, poly.end());
  if (poly.back() != a) return {};
  // Without new nodes first: the pentagon [b, p1, p2, p3, a] is the triangle (a, b, p1) and the
  // quad (p1, p2, p3, a), or the triangle (a, b, p3) and the quad (b, p1, p2, p3); the valid
  // split with the larger smallest metric angle is kept (the ring below adds nodes).
  if (poly.size() == 5) {
    const std::array<std::array<NodeH, 3>, 2> tris{{{a, b, poly[1]}, {a, b, poly[3]}}};
    const std::array<std::array<NodeH, 4>, 2> quads{
        {{poly[1], poly[2], poly[3], a}, {b, poly[1], poly[2], poly[3]}}};
    int best = -1;
    double ba = 0.0;
    for (int i = 0; i < 2; ++i) {
      const std::array<Vec2, 3> tp{m.uv(tris[i][0]), m.uv(tris[i][1]), m.uv(tris[i][2])};
      std::array<Vec2, 4> qp;
      for (int k2 = 0; k2 < 4; ++k2) qp[k2] = m.uv(quads[i][k2]);
      if (!is_convex(tp.data(), 3) || !is_convex(qp.data(), 4)) continue;
      double an = 10.0;
      for (int k2 = 0; k2 < 4; ++k2)
        an = std::min(an, mangle(m, quads[i][k2], quads[i][(k2 + 1) % 4], quads[i][(k2 + 3) % 4]));
      if (an > ba) ba = an, best = i;
    }
    if (best >= 0) {
      const std::array<FaceH, 2> old{t, q};
      c.new_faces.assign(2, {});
      c.new_faces[0].assign(quads[best].begin(), quads[best].end());
      c.new_faces[1].assign(tris[best].begin(), tris[best].end());
      m.replace_faces(old, c.new_faces);
      return m.face(m.find_halfedge(a, b));
    }
  }
  Vec2 p;
  if (!kernel_point(m, hs, poly, &p)) return {};
  const Vec2 k = 0.5 * (p + 0.5 * (m.uv(a) + m.uv(b)));
  std::vector<NodeH> hex(poly);
  const std::array<NodeH, 3> par{a, b, m.from_node(hs)};
  const std::array<double, 3> w{1.0, 1.0, 1.0};
  const NodeH kn = new_node(c, k, par.data(), w.data(), 3);
  hex.push_back(kn);
  const std::array<FaceH, 2> old{t, q};
  const std::array<NodeH, 3> tri{a, b, kn};
  if (!ring_quadrangulate(c, old, hex, p, &tri)) return {};
  return m.find_halfedge(a, b).is_valid() ? m.face(m.find_halfedge(a, b)) : FaceH();
}

}  // namespace

bool ring_quadrangulate(Ctx& c, std::span<const FaceH> old, std::span<const NodeH> poly, const Vec2& p,
                        const std::array<NodeH, 3>* extra_tri) {
  Mesh& m = c.m;
  const int n = static_cast<int>(poly.size());
  double rmin = 1e300;
  for (NodeH v : poly) rmin = std::min(rmin, (m.uv(v) - p).norm());
  std::vector<Vec2> in(n);
  std::vector<Vec2> pos(n);
  for (int i = 0; i < n; ++i) pos[i] = m.uv(poly[i]);
  // The inner ring shrinks towards p until every quad is convex, but not below 1/64 of the
  // polygon's inner radius: a smaller ring is a cluster of nearly coincident nodes (down to
  // 1e-10 apart, quads of zero area in floating point), worse than failing here.
  for (double s = 0.5; s >= 1.0 / 64.0; s *= 0.5) {
    for (int i = 0; i < n; ++i) in[i] = p + s * rmin * (pos[i] - p).normalized();
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
      const int j = (i + 1) % n;
      const std::array<Vec2, 4> q{pos[i], pos[j], in[j], in[i]};
      ok = is_convex(q.data(), 4);
    }
    for (int i = 1; i + 2 < n && ok; i += 2) {
      const std::array<Vec2, 4> q{in[0], in[i], in[i + 1], in[i + 2]};
      ok = is_convex(q.data(), 4);
    }
    if (!ok) continue;
    std::vector<NodeH> inner(n);
    const std::vector<NodeH> par(poly.begin(), poly.end());
    const std::vector<double> w(par.size(), 1.0);
    for (int i = 0; i < n; ++i) inner[i] = new_node(c, in[i], par.data(), w.data(), std::min(n, 8));
    c.new_faces.clear();
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      c.new_faces.push_back({poly[i], poly[j], inner[j], inner[i]});
    }
    for (int i = 1; i + 2 < n; i += 2)
      c.new_faces.push_back({inner[0], inner[i], inner[i + 1], inner[i + 2]});
    if (extra_tri) c.new_faces.push_back({(*extra_tri)[0], (*extra_tri)[1], (*extra_tri)[2]});
    m.replace_faces(old, c.new_faces);
    ++c.cnt.fallback_rings;
    return true;
  }
  return false;
}

int finish_leftovers(Ctx& c) {
  Mesh& m = c.m;
  // 1. Convex adjacent pairs.
  for (int i = 0; i < m.n_faces_allocated(); ++i) {
    const FaceH t(i);
    if (!is_tri(m, t)) continue;
    HalfedgeH h = m.halfedge(t), best;
    double ba = -1.0;
    for (int k = 0; k < 3; ++k, h = m.next(h)) {
      const FaceH g = m.face(Mesh::opposite(h));
      if (!is_tri(m, g)) continue;
      const std::array<NodeH, 4> q{m.from_node(h), m.to_node(m.next(Mesh::opposite(h))), m.to_node(h),
                                   m.to_node(m.next(h))};
      std::array<Vec2, 4> p{m.uv(q[0]), m.uv(q[1]), m.uv(q[2]), m.uv(q[3])};
      if (!is_convex(p.data(), 4)) continue;
      double an = 10.0;
      for (int j = 0; j < 4; ++j) an = std::min(an, mangle(m, q[j], q[(j + 1) % 4], q[(j + 3) % 4]));
      if (an > ba) ba = an, best = h;
    }
    if (best.is_valid() && merge_pair(c, best)) ++c.cnt.quads_pairing;
  }
  // 2. Dual paths.
  std::vector<FaceH> path;
  std::vector<std::int32_t> from;
  for (int i = 0; i < m.n_faces_allocated(); ++i) {
    FaceH t(i);
    if (!is_tri(m, t)) continue;
    if (!dual_path(m, t, path, from)) continue;
    for (std::size_t k = 1; k + 1 < path.size() && t.is_valid(); ++k) {
      t = move_triangle(c, t, path[k], path[k + 1]);
      ++c.cnt.fallback_moves;
    }
    if (!t.is_valid()) continue;
    const FaceH t2 = path.back();
    const HalfedgeH hs = shared_halfedge(m, t, t2);
    if (!hs.is_valid()) continue;
    if (merge_pair(c, hs)) {
      ++c.cnt.quads_pairing;
      continue;
    }
    std::vector<NodeH> poly;
    union_polygon(m, hs, poly);
    Vec2 p;
    if (!kernel_point(m, hs, poly, &p)) continue;
    const std::array<FaceH, 2> old{t, t2};
    ring_quadrangulate(c, old, poly, p, nullptr);
  }
  return m.n_triangles();
}

}  // namespace aniquad::smt
