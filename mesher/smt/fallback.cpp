#include "mesher/smt/fallback.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "mesher/core/ops.hpp"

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
double kernel_margin(std::span<const Vec2> poly, const Vec2& p) {
  const std::size_t n = poly.size();
  double d = 1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n];
    d = std::min(d, 2.0 * signed_area(a, b, p) / std::max((b - a).norm(), 1e-300));
  }
  return d;
}

std::vector<Vec2> positions(const Mesh& m, std::span<const NodeH> poly) {
  std::vector<Vec2> pos;
  pos.reserve(poly.size());
  for (NodeH v : poly) pos.push_back(m.uv(v));
  return pos;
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
  const std::vector<Vec2> pos = positions(m, poly);
  double best = 0.0;
  bool found = false;
  for (double w1 : {0.0, 0.15, 0.3, 0.5})
    for (double w2 : {0.0, 0.15, 0.3, 0.5}) {
      const Vec2 p = (1.0 - w1 - w2) * k0 + w1 * c1 + w2 * c2;
      const double d = kernel_margin(pos, p);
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
// `from` (−2: not reached) is kept between calls and only its visited entries are reset, so a
// search costs its own size, not the mesh's (resetting it all cost 5 s for the 1400 leftovers of
// a 934k-quad mesh).
struct DualSearch {
  std::vector<std::int32_t> from;
  std::vector<std::int32_t> visited;  ///< faces whose from is set
  std::deque<FaceH> queue;
};

bool dual_path(const Mesh& m, FaceH t, std::vector<FaceH>& path, DualSearch& s) {
  if (s.from.size() < static_cast<std::size_t>(m.n_faces_allocated()))
    s.from.resize(static_cast<std::size_t>(m.n_faces_allocated()), -2);
  for (const std::int32_t i : s.visited) s.from[static_cast<std::size_t>(i)] = -2;
  s.visited.clear();
  s.queue.assign(1, t);
  s.from[t.idx] = -1;
  s.visited.push_back(t.idx);
  FaceH goal;
  while (!s.queue.empty() && !goal.is_valid()) {
    const FaceH f = s.queue.front();
    s.queue.pop_front();
    HalfedgeH h = m.halfedge(f);
    for (int k = 0; k < m.face_size(f); ++k, h = m.next(h)) {
      const FaceH g = m.face(Mesh::opposite(h));
      if (!g.is_valid() || s.from[g.idx] != -2) continue;
      s.from[g.idx] = f.idx;
      s.visited.push_back(g.idx);
      if (m.is_triangle(g)) {
        goal = g;
        break;
      }
      s.queue.push_back(g);
    }
  }
  if (!goal.is_valid()) return false;
  path.clear();
  for (FaceH f = goal; f.is_valid(); f = s.from[f.idx] >= 0 ? FaceH(s.from[f.idx]) : FaceH())
    path.push_back(f);
  std::reverse(path.begin(), path.end());
  return true;
}

HalfedgeH shared_halfedge(const Mesh& m, FaceH f, FaceH g) {
  HalfedgeH h = m.halfedge(f);
  for (int k = 0; k < m.face_size(f); ++k, h = m.next(h))
    if (m.face(Mesh::opposite(h)) == g) return h;
  return {};
}

// Inner ring positions of the ring quadrangulation of pos from the kernel point p (see
// fallback.hpp); false when no allowed radius makes every face strictly convex.
bool ring_plan(std::span<const Vec2> pos, const Vec2& p, std::vector<Vec2>& in) {
  const int n = static_cast<int>(pos.size());
  double rmin = 1e300, rmax = 0.0;
  for (const Vec2& v : pos) rmin = std::min(rmin, (v - p).norm()), rmax = std::max(rmax, (v - p).norm());
  in.resize(n);
  // The inner ring shrinks towards p until every quad is convex, but not below 1/64 of the
  // polygon's inner radius, nor below 1e-4 of its outer one: a smaller ring is a cluster of
  // nearly coincident nodes (down to 1e-10 apart, quads of zero area in floating point), worse
  // than failing here.
  for (double s = 0.5; s >= 1.0 / 64.0 && s * rmin >= 1e-4 * rmax; s *= 0.5) {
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
    if (ok) return true;
  }
  return false;
}

// Applies a ring quadrangulation of poly planned by ring_plan (inner positions `in`) in place
// of the faces `old`, plus the triangle extra_tri when given.
void apply_ring(Ctx& c, std::span<const FaceH> old, std::span<const NodeH> poly, std::span<const Vec2> in,
                const std::array<NodeH, 3>* extra_tri) {
  const int n = static_cast<int>(poly.size());
  std::vector<NodeH> inner(n);
  const std::vector<double> w(poly.size(), 1.0);
  for (int i = 0; i < n; ++i) inner[i] = new_node(c, in[i], poly.data(), w.data(), std::min(n, 8));
  c.new_faces.clear();
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    c.new_faces.push_back({poly[i], poly[j], inner[j], inner[i]});
  }
  for (int i = 1; i + 2 < n; i += 2) c.new_faces.push_back({inner[0], inner[i], inner[i + 1], inner[i + 2]});
  if (extra_tri) c.new_faces.push_back({(*extra_tri)[0], (*extra_tri)[1], (*extra_tri)[2]});
  c.m.replace_faces(old, c.new_faces);
  validate_if_paranoid(c.m, "fallback ring");
  ++c.cnt.fallback_rings;
}

// Moves triangle t across quad q (sharing an edge) to the edge q shares with `toward`.
// Returns the new triangle or invalid.
FaceH move_triangle(Ctx& c, FaceH t, FaceH q, FaceH toward, bool allow_new_nodes) {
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
      validate_if_paranoid(m, "fallback move");
      return m.face(m.find_halfedge(a, b));
    }
  }
  if (!allow_new_nodes) return {};
  Vec2 p;
  if (!kernel_point(m, hs, poly, &p)) return {};
  const Vec2 k = 0.5 * (p + 0.5 * (m.uv(a) + m.uv(b)));
  // The ring is planned first: K is created only for a ring that will be made.
  std::vector<Vec2> pos = positions(m, poly), in;
  pos.push_back(k);
  if (!ring_plan(pos, p, in)) return {};
  const std::array<NodeH, 3> par{a, b, m.from_node(hs)};
  const std::array<double, 3> w{1.0, 1.0, 1.0};
  const NodeH kn = new_node(c, k, par.data(), w.data(), 3);
  std::vector<NodeH> hex(poly);
  hex.push_back(kn);
  const std::array<FaceH, 2> old{t, q};
  const std::array<NodeH, 3> tri{a, b, kn};
  apply_ring(c, old, hex, in, &tri);
  return m.find_halfedge(a, b).is_valid() ? m.face(m.find_halfedge(a, b)) : FaceH();
}

// ---- path splitting: the two triangles at the ends of a dual path become quads together ----
//
// The path t, q1 … qk, t' is cut into regions of six corners each: for k ≥ 2, t ∪ q1 and
// qk ∪ t' (pentagons) and every inner qi (a quad), each with the midpoints of the edges
// qi–q(i+1) inserted (one per pentagon, two per inner quad); for k = 1, t ∪ q1 ∪ t'. Every
// hexagon becomes two quads (a diagonal) or three around a centre node. The new nodes are edge
// midpoints and centres: sizes halve once, unlike moving the triangle along the path, whose
// kernel points crept towards the edges and, over long paths under strong anisotropy, put
// nodes 1e-15 apart.

struct Corner {
  NodeH node;  ///< invalid: the midpoint of split edge `split`
  int split = -1;
  Vec2 p;
};

// The CCW boundary of a region of faces with the midpoints of the split edges inserted; false
// when the boundary is not one simple loop through every node of the region.
bool region_polygon(const Mesh& m, std::span<const FaceH> region,
                    std::span<const std::array<NodeH, 2>> splits, std::vector<Corner>& poly) {
  poly.clear();
  auto in_region = [&](FaceH f) { return std::find(region.begin(), region.end(), f) != region.end(); };
  std::vector<HalfedgeH> bnd;
  std::vector<NodeH> nodes;
  for (FaceH f : region) {
    HalfedgeH h = m.halfedge(f);
    for (int k = 0; k < m.face_size(f); ++k, h = m.next(h)) {
      if (std::find(nodes.begin(), nodes.end(), m.from_node(h)) == nodes.end())
        nodes.push_back(m.from_node(h));
      if (!in_region(m.face(Mesh::opposite(h)))) bnd.push_back(h);
    }
  }
  if (bnd.size() != nodes.size()) return false;  // a node inside, or a pinch
  HalfedgeH h = bnd.front();
  for (std::size_t step = 0; step < bnd.size(); ++step) {
    const NodeH a = m.from_node(h), b = m.to_node(h);
    poly.push_back({a, -1, m.uv(a)});
    for (std::size_t s = 0; s < splits.size(); ++s)
      if ((splits[s][0] == a && splits[s][1] == b) || (splits[s][0] == b && splits[s][1] == a))
        poly.push_back({NodeH(), static_cast<int>(s), 0.5 * (m.uv(a) + m.uv(b))});
    // the next boundary half-edge from b
    HalfedgeH nx;
    for (HalfedgeH g : bnd)
      if (m.from_node(g) == b) {
        if (nx.is_valid()) return false;
        nx = g;
      }
    if (!nx.is_valid()) return false;
    h = nx;
    if (h == bnd.front() && step + 1 != bnd.size()) return false;
  }
  return h == bnd.front();
}

// Smallest metric corner sine of the polygon (corners in the metric M).
double poly_min_sine(const Mat2& M, std::span<const Vec2> q) {
  const int k = static_cast<int>(q.size());
  double s = 1.0;
  for (int i = 0; i < k; ++i)
    s = std::min(s, metric_corner_sine(M, q[(i + 1) % k] - q[i], q[(i + k - 1) % k] - q[i]));
  return s;
}

// The best split of a hexagon: faces as indices into the hexagon, 6 for the new centre (its
// position in *extra, left empty by the diagonal splits).
bool split_hexagon(const std::vector<Corner>& hx, const Mat2& M, std::vector<std::array<int, 4>>& faces,
                   std::vector<Vec2>* extra) {
  double best = 0.0;
  bool found = false;
  auto pos = [&](int i, const Vec2& x) { return i == 6 ? x : hx[i % 6].p; };
  for (int d = 0; d < 3; ++d) {
    const std::array<int, 4> f1{d, d + 1, d + 2, (d + 3) % 6}, f2{(d + 3) % 6, (d + 4) % 6, (d + 5) % 6, d};
    std::array<Vec2, 4> a, b;
    for (int i = 0; i < 4; ++i) a[i] = pos(f1[i], {}), b[i] = pos(f2[i], {});
    if (!is_convex(a.data(), 4) || !is_convex(b.data(), 4)) continue;
    const double s = std::min(poly_min_sine(M, a), poly_min_sine(M, b));
    if (s > best) best = s, faces = {f1, f2}, extra->clear(), found = true;
  }
  if (found && best > 0.3) return true;  // two quads without a new node, when not poor
  Vec2 c = Vec2::Zero();
  for (const Corner& k : hx) c += k.p;
  c /= 6.0;
  for (int r = 0; r < 2; ++r)
    for (double w : {0.0, 0.25, 0.5})
      for (int t = 0; t < 6; ++t) {
        // the centroid, or pulled towards one of the corners
        const Vec2 x = (1.0 - w) * c + w * hx[t].p;
        const std::array<std::array<int, 4>, 3> fs{
            {{r, r + 1, r + 2, 6}, {r + 2, r + 3, r + 4, 6}, {r + 4, (r + 5) % 6, r, 6}}};
        double s = 1.0;
        bool ok = true;
        for (const auto& f : fs) {
          std::array<Vec2, 4> q;
          for (int i = 0; i < 4; ++i) q[i] = pos(f[i], x);
          ok = ok && is_convex(q.data(), 4);
          if (ok) s = std::min(s, poly_min_sine(M, q));
        }
        if (ok && s > best) best = s, faces.assign(fs.begin(), fs.end()), extra->assign(1, x), found = true;
        if (w == 0.0) break;
      }
  return found;
}

// A star-shaped hexagon that neither split handles: its ring quadrangulation (8 quads) from
// the kernel point farthest from its edges' lines among a few candidates.
bool ring_hexagon(const std::vector<Corner>& hx, std::vector<std::array<int, 4>>& faces,
                  std::vector<Vec2>& ring) {
  std::array<Vec2, 6> pos;
  for (int i = 0; i < 6; ++i) pos[i] = hx[i].p;
  Vec2 c = Vec2::Zero();
  for (const Vec2& q : pos) c += q / 6.0;
  Vec2 best_p = c;
  double best = 0.0;
  std::vector<Vec2> cand{c};
  for (int i = 0; i < 6; ++i)
    for (int j = i + 2; j < 6; ++j) cand.push_back(0.5 * (pos[i] + pos[j]));
  for (int i = 0; i < 6; ++i) cand.push_back(0.5 * (c + pos[i]));
  for (const Vec2& p : cand) {
    const double d = kernel_margin(pos, p);
    if (d > best) best = d, best_p = p;
  }
  if (best <= 0.0 || !ring_plan(pos, best_p, ring)) return false;
  faces.clear();
  for (int i = 0; i < 6; ++i) faces.push_back({i, (i + 1) % 6, 6 + (i + 1) % 6, 6 + i});
  faces.push_back({6, 7, 8, 9});
  faces.push_back({6, 9, 10, 11});
  return true;
}

}  // namespace

bool split_path(Ctx& c, std::span<const FaceH> path) {
  Mesh& m = c.m;
  const std::size_t n = path.size();
  if (n < 3) return false;
  std::vector<std::array<NodeH, 2>> splits;  // the edges q_i–q_(i+1), i = 1 … k−1
  for (std::size_t i = 1; i + 2 < n; ++i) {
    const HalfedgeH h = shared_halfedge(m, path[i], path[i + 1]);
    if (!h.is_valid()) return false;
    splits.push_back({m.from_node(h), m.to_node(h)});
  }
  std::vector<std::vector<FaceH>> regions;
  if (n == 3) {
    regions.push_back({path[0], path[1], path[2]});
  } else {
    regions.push_back({path[0], path[1]});
    for (std::size_t i = 2; i + 2 < n; ++i) regions.push_back({path[i]});
    regions.push_back({path[n - 2], path[n - 1]});
  }
  struct Plan {
    std::vector<Corner> hx;
    std::vector<std::array<int, 4>> faces;  ///< indices into hx; 6 + i: new node i
    std::vector<Vec2> extra;                ///< the new nodes: a centre, or a ring, or none
  };
  std::vector<Plan> plans(regions.size());
  for (std::size_t r = 0; r < regions.size(); ++r) {
    Plan& pl = plans[r];
    if (!region_polygon(m, regions[r], splits, pl.hx) || pl.hx.size() != 6) return false;
    std::array<Mat2, 8> Ms;
    std::array<double, 8> ws;
    int k = 0;
    for (const Corner& co : pl.hx)
      if (co.node.is_valid() && k < 8) Ms[k] = m.metric(co.node), ws[k++] = 1.0;
    const Mat2 M =
        metric::interpolate(std::span<const Mat2>(Ms.data(), k), std::span<const double>(ws.data(), k));
    if (!split_hexagon(pl.hx, M, pl.faces, &pl.extra) && !ring_hexagon(pl.hx, pl.faces, pl.extra))
      return false;
  }
  // Everything checked: create the nodes, replace the path's faces.
  std::vector<NodeH> mid(splits.size());
  for (std::size_t s = 0; s < splits.size(); ++s) {
    const std::array<double, 2> w{1.0, 1.0};
    mid[s] = new_node(c, 0.5 * (m.uv(splits[s][0]) + m.uv(splits[s][1])), splits[s].data(), w.data(), 2);
  }
  c.new_faces.clear();
  for (const Plan& pl : plans) {
    auto corner = [&](int j) { return pl.hx[j].node.is_valid() ? pl.hx[j].node : mid[pl.hx[j].split]; };
    std::vector<NodeH> extra(pl.extra.size());
    if (!extra.empty()) {
      std::array<NodeH, 6> par;
      for (int j = 0; j < 6; ++j) par[j] = corner(j);
      const std::array<double, 6> w{1, 1, 1, 1, 1, 1};
      for (std::size_t i = 0; i < extra.size(); ++i)
        extra[i] = new_node(c, pl.extra[i], par.data(), w.data(), 6);
    }
    for (const auto& f : pl.faces) {
      std::vector<NodeH> v(4);
      for (int i = 0; i < 4; ++i) v[i] = f[i] >= 6 ? extra[f[i] - 6] : corner(f[i]);
      c.new_faces.push_back(std::move(v));
    }
  }
  m.replace_faces(path, c.new_faces);
  validate_if_paranoid(m, "fallback path");
  ++c.cnt.fallback_paths;
  return true;
}

bool ring_quadrangulate(Ctx& c, std::span<const FaceH> old, std::span<const NodeH> poly, const Vec2& p,
                        const std::array<NodeH, 3>* extra_tri) {
  std::vector<Vec2> in;
  if (!ring_plan(positions(c.m, poly), p, in)) return false;
  apply_ring(c, old, poly, in, extra_tri);
  return true;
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
  DualSearch search;
  for (int i = 0; i < m.n_faces_allocated(); ++i) {
    FaceH t(i);
    if (!is_tri(m, t)) continue;
    if (!dual_path(m, t, path, search)) continue;
    // Along the path: moves without new nodes while they are possible, then the rest of the
    // path split at edge midpoints; moves with a ring only where that fails.
    bool done = false;
    for (std::size_t k = 1; k + 1 < path.size() && t.is_valid(); ++k) {
      const FaceH t1 = move_triangle(c, t, path[k], path[k + 1], false);
      if (t1.is_valid()) {
        t = t1;
        ++c.cnt.fallback_moves;
        continue;
      }
      std::vector<FaceH> rest{t};
      rest.insert(rest.end(), path.begin() + static_cast<std::ptrdiff_t>(k), path.end());
      if (split_path(c, rest)) {
        done = true;
        break;
      }
      t = move_triangle(c, t, path[k], path[k + 1], true);
      ++c.cnt.fallback_moves;
    }
    if (done || !t.is_valid()) continue;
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
