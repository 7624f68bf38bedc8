#include "mesher/smt/local_ops.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>

namespace aniquad::smt {

void set_faces(Ctx& c, std::initializer_list<std::initializer_list<NodeH>> fs) {
  c.new_faces.resize(fs.size());
  std::size_t i = 0;
  for (const auto& f : fs) c.new_faces[i++].assign(f.begin(), f.end());
}

namespace {

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return signed_area(a, b, c);
}

bool crosses(const Vec2& a, const Vec2& b, const Vec2& p, const Vec2& q) {
  return orient(a, b, p) * orient(a, b, q) < 0.0 && orient(p, q, a) * orient(p, q, b) < 0.0;
}

}  // namespace

namespace {

// is_convex for k = K corners (3 or 4): the loops unrolled, the indices without a modulo.
template <int K>
bool convex_k(const Vec2* p) {
  // Every edge at least kMinEdgeRel of the coordinates' magnitude: below that the turn test
  // below is rounding noise (a cluster of nodes 1e-10 apart at coordinates ~1 once passed it
  // as a "convex" quad that was flat in xyz).
  double s = 0.0;
  for (int i = 0; i < K; ++i) s = std::max(s, std::max(std::abs(p[i].x()), std::abs(p[i].y())));
  const double floor2 = (kMinEdgeRel * s) * (kMinEdgeRel * s);
  std::array<double, K> len2{};  // squared edge i → i+1
  for (int i = 0; i < K; ++i) {
    len2[i] = (p[i + 1 < K ? i + 1 : 0] - p[i]).squaredNorm();
    if (len2[i] < floor2) return false;
  }
  // Every corner must turn left by more than a relative margin (sin of the turn > 1e-9): a
  // nearly flat corner would let a later midpoint land exactly on a node. Both sides are
  // positive, so the test is squared (no roots).
  constexpr double t2 = kMinTurnSine * kMinTurnSine;
  for (int i = 0; i < K; ++i) {
    const int a = i > 0 ? i - 1 : K - 1;
    const double o2 = 2.0 * orient(p[a], p[i], p[i + 1 < K ? i + 1 : 0]);
    if (o2 <= 0.0 || o2 * o2 <= t2 * (len2[a] * len2[i])) return false;
  }
  return true;
}

}  // namespace

bool is_convex(const Vec2* p, int k) {
  if (k == 4) return convex_k<4>(p);
  return k == 3 && convex_k<3>(p);  // a mesh face has 3 or 4 corners
}

void Star::gather(const Mesh& m, NodeH n) {
  faces.clear();
  nbr.clear();
  nbr_M.clear();
  nbr_len.clear();
  edge_face.clear();
  self_M = &m.metric(n);
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    const NodeH o = m.to_node(h);
    nbr.push_back(m.uv(o));
    nbr_M.push_back(&m.metric(o));
    nbr_len.push_back(metric::length(m.uv(n), m.uv(o), m.metric(n), m.metric(o)));
    const FaceH f = m.face(h);
    edge_face.push_back(f.is_valid() ? static_cast<int>(faces.size()) : -1);
    if (f.is_valid()) {
      Face& F = faces.emplace_back();
      const auto ns = m.face_nodes(f);
      F.k = m.face_size(f);
      for (int i = 0; i < F.k; ++i) {
        if (ns[i] == n) F.self = i;
        F.x[i] = m.uv(ns[i]);
        const Mat2& M = m.metric(ns[i]);
        F.M[i] = &M;
        F.sdet[i] = std::sqrt(std::max(M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0), 0.0));
      }
      F.fixed_sine = 1.0;
      F.fixed_cos2 = 0.0;
      if (F.k == 4) {
        const int op = (F.self + 2) % 4;
        const CornerCosSin t =
            corner_cos_sin(*F.M[op], F.sdet[op], F.x[(op + 1) % 4] - F.x[op], F.x[(op + 3) % 4] - F.x[op]);
        F.fixed_sine = t.sn;  // metric_corner_sine_sd's value: the same expression
        F.fixed_cos2 = t.cs * t.cs;
      }
    }
    h = m.ccw_rotated(h);
  } while (h != h0);
}

bool Star::valid_with(const Vec2& p) const {
  return faces_valid_with(faces, p) && keeps_lengths(p);
}

bool Star::keeps_lengths(const Vec2& p) const {
  for (std::size_t e = 0; e < nbr.size(); ++e) {
    const double l = metric::length(p, nbr[e], *self_M, *nbr_M[e]);
    if (l < kMinEdgeMetricLength && l < nbr_len[e]) return false;
  }
  return true;
}

void Star::refresh_node(const Mesh& m, NodeH n) {
  const Mat2& M = m.metric(n);
  const double sd = std::sqrt(std::max(M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0), 0.0));
  for (Face& F : faces) {
    F.x[F.self] = m.uv(n);
    F.sdet[F.self] = sd;  // F.M[self] points at the node's metric; the far corner has no n
  }
  for (std::size_t e = 0; e < nbr.size(); ++e) nbr_len[e] = metric::length(m.uv(n), nbr[e], M, *nbr_M[e]);
}

namespace {

// The smallest corner sine of face F (K corners) with its node at p, but its fixed corner.
template <int K>
double moving_min_sine(const Star::Face& F, const Vec2& p) {
  std::array<Vec2, 4> x = F.x;
  x[F.self] = p;
  double s = 1.0;
  for (int i = 0; i < K; ++i) {
    if (K == 4 && i == (F.self + 2) % 4) continue;  // fixed_sine
    s = std::min(s, metric_corner_sine_sd(*F.M[i], F.sdet[i], x[i + 1 < K ? i + 1 : 0] - x[i],
                                          x[i > 0 ? i - 1 : K - 1] - x[i]));
  }
  return s;
}

}  // namespace

double Star::min_sine(const Vec2& p, double stop_at) const {
  double s = 1.0;
  for (const Face& F : faces) {
    if (s <= stop_at) return s;
    s = std::min(s, F.fixed_sine);
    s = std::min(s, F.k == 4 ? moving_min_sine<4>(F, p) : moving_min_sine<3>(F, p));
  }
  return s;
}

bool face_valid_with(const Mesh& m, FaceH f, NodeH n, const Vec2& p) {
  const auto ns = m.face_nodes(f);
  const int k = m.face_size(f);
  std::array<Vec2, 4> q;
  for (int i = 0; i < k; ++i) q[i] = ns[i] == n ? p : m.uv(ns[i]);
  return is_convex(q.data(), k);
}

bool star_valid_with(const Mesh& m, NodeH n, const Vec2& p) {
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    const FaceH f = m.face(h);
    if (f.is_valid() && !face_valid_with(m, f, n, p)) return false;
    h = m.ccw_rotated(h);
  } while (h != h0);
  return true;
}

void move_node(Ctx& c, NodeH n, const Vec2& p) {
  Mesh& m = c.m;
  const Vec2 old = m.uv(n);
  if (c.pm) {
    Vec3 x;
    Mat2 M;
    c.pm->eval(p, &x, &M);
    m.set_uv(n, p);
    m.set_xyz(n, x);
    m.set_metric(n, M);
    return;
  }
  // Affine fit xyz ≈ xyz(n) + J (uv − uv(n)) over the neighbours: exact on planar patches.
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Matrix<double, 3, 2> B = Eigen::Matrix<double, 3, 2>::Zero();
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    const NodeH o = m.to_node(h);
    const Vec2 du = m.uv(o) - old;
    A += du * du.transpose();
    B += (m.xyz(o) - m.xyz(n)) * du.transpose();
    h = m.ccw_rotated(h);
  } while (h != h0);
  if (std::abs(A.determinant()) > 1e-30 * (A.trace() * A.trace() + 1e-300))
    m.set_xyz(n, m.xyz(n) + B * A.inverse() * (p - old));
  m.set_uv(n, p);
}

NodeH new_node(Ctx& c, const Vec2& p, const NodeH* parents, const double* w, int k) {
  NodeData d;
  d.uv = p;
  d.cls = Classification{NodeKind::Surface,
                         c.m.cls(parents[0]).kind == NodeKind::Surface ? c.m.cls(parents[0]).tag : -1, 0.0};
  if (c.pm) {
    c.pm->eval(p, &d.xyz, &d.M);
  } else {
    std::array<Mat2, 8> Ms;
    std::array<double, 8> ws;
    d.xyz = Vec3::Zero();
    double sw = 0.0;
    for (int i = 0; i < k && i < 8; ++i) {
      Ms[i] = c.m.metric(parents[i]);
      ws[i] = w[i];
      sw += w[i];
      d.xyz += w[i] * c.m.xyz(parents[i]);
    }
    d.xyz /= sw;
    const int kk = std::min(k, 8);
    d.M = metric::interpolate(std::span<const Mat2>(Ms.data(), kk), std::span<const double>(ws.data(), kk));
  }
  return c.m.add_node(d);
}

double min_angle(const Mesh& m, FaceH f) {
  const auto ns = m.face_nodes(f);
  const int k = m.face_size(f);
  double a = 10.0;
  for (int i = 0; i < k; ++i) a = std::min(a, mangle(m, ns[i], ns[(i + 1) % k], ns[(i + k - 1) % k]));
  return a;
}

// ---------------------------------------------------------------- swap
bool can_swap(const Mesh& m, EdgeH e) {
  if (m.is_deleted(e) || m.is_boundary(e)) return false;
  const HalfedgeH h = Mesh::halfedge(e, 0);
  const FaceH f1 = m.face(h), f2 = m.face(Mesh::opposite(h));
  if (!m.is_triangle(f1) || !m.is_triangle(f2)) return false;
  const NodeH a = m.from_node(h), b = m.to_node(h);
  const NodeH x = m.to_node(m.next(h)), y = m.to_node(m.next(Mesh::opposite(h)));
  if (m.find_halfedge(x, y).is_valid()) return false;
  const std::array<Vec2, 4> q{m.uv(a), m.uv(y), m.uv(b), m.uv(x)};
  return is_convex(q.data(), 4);
}

//      x                x
//     / \              /|\ .
//    a---b    ==>     a | b      inverse: swap of x–y
//     \ /              \|/ .
//      y                y
EdgeH do_swap(Ctx& c, EdgeH e) {
  Mesh& m = c.m;
  const HalfedgeH h = Mesh::halfedge(e, 0);
  const NodeH a = m.from_node(h), b = m.to_node(h);
  const NodeH x = m.to_node(m.next(h)), y = m.to_node(m.next(Mesh::opposite(h)));
  const std::array<FaceH, 2> old{m.face(h), m.face(Mesh::opposite(h))};
  set_faces(c, {{x, a, y}, {x, y, b}});
  m.replace_faces(old, c.new_faces);
  ++c.cnt.swaps;
  return Mesh::edge(m.find_halfedge(x, y));
}

// ---------------------------------------------------------------- split
bool can_split(const Mesh& m, EdgeH e) {
  if (m.is_deleted(e) || m.is_boundary(e)) return false;
  const HalfedgeH h = Mesh::halfedge(e, 0);
  return m.is_triangle(m.face(h)) && m.is_triangle(m.face(Mesh::opposite(h)));
}

NodeH do_split(Ctx& c, EdgeH e) {
  Mesh& m = c.m;
  const HalfedgeH h = Mesh::halfedge(e, 0);
  const NodeH a = m.from_node(h), b = m.to_node(h);
  const NodeH x = m.to_node(m.next(h)), y = m.to_node(m.next(Mesh::opposite(h)));
  const std::array<FaceH, 2> old{m.face(h), m.face(Mesh::opposite(h))};
  const std::array<NodeH, 2> par{a, b};
  const std::array<double, 2> w{0.5, 0.5};
  const NodeH n = new_node(c, 0.5 * (m.uv(a) + m.uv(b)), par.data(), w.data(), 2);
  set_faces(c, {{a, n, x}, {n, b, x}, {b, n, y}, {n, a, y}});
  m.replace_faces(old, c.new_faces);
  ++c.cnt.splits;
  return n;
}

// ---------------------------------------------------------------- collapse
namespace {

void gather_star(const Mesh& m, NodeH n, std::vector<FaceH>& out) {
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    const FaceH f = m.face(h);
    if (f.is_valid() && std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
    h = m.ccw_rotated(h);
  } while (h != h0);
}

}  // namespace

bool can_collapse(const Mesh& m, HalfedgeH h, const Vec2& p) {
  const NodeH a = m.from_node(h), b = m.to_node(h);
  if (is_fixed(m, b)) return false;
  if (is_fixed(m, a) && p != m.uv(a)) return false;
  const FaceH t1 = m.face(h), t2 = m.face(Mesh::opposite(h));
  if (!t1.is_valid() || !t2.is_valid() || !m.is_triangle(t1) || !m.is_triangle(t2)) return false;
  const NodeH x = m.to_node(m.next(h)), y = m.to_node(m.next(Mesh::opposite(h)));
  // Link condition: a and b share exactly the neighbours x and y, and no other face.
  const HalfedgeH hb0 = m.halfedge(b);
  HalfedgeH g = hb0;
  do {
    const NodeH o = m.to_node(g);
    if (o != a && o != x && o != y && m.find_halfedge(a, o).is_valid()) return false;
    const FaceH f = m.face(g);
    if (f.is_valid() && f != t1 && f != t2) {
      const auto ns = m.face_nodes(f);
      for (int i = 0; i < m.face_size(f); ++i)
        if (ns[i] == a) return false;
      // The face re-attached to a must stay valid.
      std::array<Vec2, 4> q;
      for (int i = 0; i < m.face_size(f); ++i) q[i] = ns[i] == b ? p : m.uv(ns[i]);
      if (!is_convex(q.data(), m.face_size(f))) return false;
    }
    g = m.ccw_rotated(g);
  } while (g != hb0);
  const HalfedgeH ha0 = m.halfedge(a);
  g = ha0;
  do {
    const FaceH f = m.face(g);
    if (f.is_valid() && f != t1 && f != t2 && !face_valid_with(m, f, a, p)) return false;
    g = m.ccw_rotated(g);
  } while (g != ha0);
  return true;
}

NodeH do_collapse(Ctx& c, HalfedgeH h, const Vec2& p) {
  Mesh& m = c.m;
  const NodeH a = m.from_node(h), b = m.to_node(h);
  const FaceH t1 = m.face(h), t2 = m.face(Mesh::opposite(h));
  std::vector<FaceH> region;
  gather_star(m, a, region);
  gather_star(m, b, region);
  c.new_faces.clear();
  for (FaceH f : region) {
    if (f == t1 || f == t2) continue;
    const auto ns = m.face_nodes(f);
    std::vector<NodeH> v(ns.begin(), ns.begin() + m.face_size(f));
    for (NodeH& n : v)
      if (n == b) n = a;
    c.new_faces.push_back(std::move(v));
  }
  m.replace_faces(region, c.new_faces);
  if (m.uv(a) != p) move_node(c, a, p);
  return a;
}

// ---------------------------------------------------------------- node deletion
bool can_delete_node3(const Mesh& m, NodeH n) {
  if (is_fixed(m, n) || m.is_isolated(n)) return false;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  int k = 0;
  do {
    if (!m.is_triangle(m.face(h))) return false;
    ++k;
    h = m.ccw_rotated(h);
  } while (h != h0 && k < 4);
  return k == 3;
}

void do_delete_node3(Ctx& c, NodeH n) {
  Mesh& m = c.m;
  const HalfedgeH h0 = m.halfedge(n);
  const HalfedgeH h1 = m.ccw_rotated(h0), h2 = m.ccw_rotated(h1);
  const std::array<FaceH, 3> old{m.face(h0), m.face(h1), m.face(h2)};
  set_faces(c, {{m.to_node(h0), m.to_node(h1), m.to_node(h2)}});
  m.replace_faces(old, c.new_faces);
  ++c.cnt.node_deletions;
}

// ---------------------------------------------------------------- recovery
HalfedgeH recover(Ctx& c, NodeH a, NodeH b, const std::array<NodeH, 4>& locked, int* n_swaps) {
  Mesh& m = c.m;
  *n_swaps = 0;
  if (HalfedgeH e = m.find_halfedge(a, b); e.is_valid()) return e;
  const Vec2 pa = m.uv(a), pb = m.uv(b);
  // Walk from a along a→b collecting the crossed edges as (right, left) node pairs.
  auto& q = c.pairs;
  q.clear();
  HalfedgeH cur;  // crossed half-edge r→l inside the current triangle
  const HalfedgeH g0 = m.halfedge(a);
  HalfedgeH g = g0;
  do {
    const FaceH f = m.face(g);
    if (f.is_valid() && m.is_triangle(f)) {
      const NodeH x = m.to_node(g), y = m.to_node(m.next(g));
      if (orient(pa, m.uv(x), pb) > 0.0 && orient(pa, pb, m.uv(y)) > 0.0) {
        cur = m.next(g);
        break;
      }
    }
    g = m.ccw_rotated(g);
  } while (g != g0);
  if (!cur.is_valid()) return {};
  for (int guard = 0; guard < 64; ++guard) {
    const NodeH r = m.from_node(cur), l = m.to_node(cur);
    q.push_back({r, l});
    const HalfedgeH o = Mesh::opposite(cur);
    if (!m.face(o).is_valid() || !m.is_triangle(m.face(o))) return {};
    const NodeH z = m.to_node(m.next(o));
    if (z == b) break;
    const double s = orient(pa, pb, m.uv(z));
    if (s == 0.0) return {};
    cur = s > 0.0 ? m.next(o) : m.next(m.next(o));
    if (guard == 63) return {};
  }
  auto is_locked = [&](NodeH x, NodeH y) {
    for (int i = 0; i < 4; i += 2)
      if ((locked[i] == x && locked[i + 1] == y) || (locked[i] == y && locked[i + 1] == x)) return true;
    return false;
  };
  // Sloan's queue: swap what is convex, re-queue what still crosses.
  std::vector<std::array<NodeH, 2>> done;
  std::size_t head = 0;
  const std::size_t cap = 20 * q.size() + 40;
  for (std::size_t it = 0; head < q.size() && it < cap; ++it) {
    const auto [x, y] = q[head++];
    if (is_locked(x, y)) break;
    const HalfedgeH e = m.find_halfedge(x, y);
    if (!e.is_valid()) continue;
    if (!can_swap(m, Mesh::edge(e))) {
      q.push_back({x, y});
      continue;
    }
    const EdgeH ne = do_swap(c, Mesh::edge(e));
    ++*n_swaps;
    const HalfedgeH nh = Mesh::halfedge(ne, 0);
    const NodeH p = m.from_node(nh), s = m.to_node(nh);
    done.push_back({p, s});
    if (crosses(pa, pb, m.uv(p), m.uv(s))) q.push_back({p, s});
  }
  if (HalfedgeH e = m.find_halfedge(a, b); e.is_valid()) return e;
  for (auto it = done.rbegin(); it != done.rend(); ++it) {
    const HalfedgeH e = m.find_halfedge((*it)[0], (*it)[1]);
    if (e.is_valid() && can_swap(m, Mesh::edge(e))) do_swap(c, Mesh::edge(e));
  }
  *n_swaps = 0;
  return {};
}

// ---------------------------------------------------------------- merge
bool can_merge(Ctx& c, const std::array<NodeH, 4>& q, int max_tris) {
  Mesh& m = c.m;
  std::array<HalfedgeH, 4> loop;
  std::array<Vec2, 4> p;
  for (int i = 0; i < 4; ++i) {
    loop[i] = m.find_halfedge(q[i], q[(i + 1) % 4]);
    if (!loop[i].is_valid()) return false;
    p[i] = m.uv(q[i]);
  }
  if (!is_convex(p.data(), 4)) return false;
  auto& fs = c.faces;
  fs.clear();
  const FaceH f0 = m.face(loop[0]);
  if (!f0.is_valid() || !m.is_triangle(f0)) return false;
  fs.push_back(f0);
  for (std::size_t i = 0; i < fs.size(); ++i) {
    HalfedgeH h = m.halfedge(fs[i]);
    for (int k = 0; k < 3; ++k, h = m.next(h)) {
      if (std::find(loop.begin(), loop.end(), h) != loop.end()) continue;
      const FaceH g = m.face(Mesh::opposite(h));
      if (!g.is_valid() || !m.is_triangle(g)) return false;
      if (std::find(fs.begin(), fs.end(), g) == fs.end()) {
        if (static_cast<int>(fs.size()) >= max_tris) return false;
        fs.push_back(g);
      }
    }
  }
  for (HalfedgeH h : loop)
    if (std::find(fs.begin(), fs.end(), m.face(h)) == fs.end()) return false;
  // Enclosed nodes are deleted: they must be plain surface nodes.
  for (FaceH f : fs) {
    const auto ns = m.face_nodes(f);
    for (int k = 0; k < 3; ++k)
      if (std::find(q.begin(), q.end(), ns[k]) == q.end() && is_fixed(m, ns[k])) return false;
  }
  return true;
}

FaceH do_merge(Ctx& c, const std::array<NodeH, 4>& q) {
  set_faces(c, {{q[0], q[1], q[2], q[3]}});
  return c.m.replace_faces(c.faces, c.new_faces)[0];
}

}  // namespace aniquad::smt
