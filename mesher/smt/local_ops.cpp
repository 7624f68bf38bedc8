#include "mesher/smt/local_ops.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>

#include "mesher/core/ops.hpp"

namespace aniquad::smt {

void set_faces(Ctx& c, std::initializer_list<std::initializer_list<NodeH>> fs) {
  c.new_faces.resize(fs.size());
  std::size_t i = 0;
  for (const auto& f : fs) c.new_faces[i++].assign(f.begin(), f.end());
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

NodeData node_data(const Ctx& c, const Vec2& p, const NodeH* parents, const double* w, int k) {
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
  return d;
}

NodeH new_node(Ctx& c, const Vec2& p, const NodeH* parents, const double* w, int k) {
  return c.m.add_node(node_data(c, p, parents, w, k));
}

double min_angle(const Mesh& m, FaceH f) {
  const auto ns = m.face_nodes(f);
  const int k = m.face_size(f);
  double a = 10.0;
  for (int i = 0; i < k; ++i) a = std::min(a, mangle(m, ns[i], ns[(i + 1) % k], ns[(i + k - 1) % k]));
  return a;
}

// The elementary operations are the core's (mesher/core/ops.hpp: their checks are the
// predicates here); these wrappers add the SMT's metric updates of the nodes they create or
// move, and its counts.

// ---------------------------------------------------------------- swap
bool can_swap(const Mesh& m, EdgeH e) {
  return check_swap(m, e) == OpStatus::Ok;
}

EdgeH do_swap(Ctx& c, EdgeH e) {
  const EdgeH ne = apply_swap(c.m, e);
  ++c.cnt.swaps;
  return ne;
}

// ---------------------------------------------------------------- split
namespace {

Vec2 midpoint(const Mesh& m, EdgeH e) {
  const HalfedgeH h = Mesh::halfedge(e, 0);
  return 0.5 * (m.uv(m.from_node(h)) + m.uv(m.to_node(h)));
}

}  // namespace

bool can_split(const Mesh& m, EdgeH e) {
  return check_split(m, e, midpoint(m, e)) == OpStatus::Ok;
}

NodeH do_split(Ctx& c, EdgeH e) {
  Mesh& m = c.m;
  const HalfedgeH h = Mesh::halfedge(e, 0);
  const std::array<NodeH, 2> par{m.from_node(h), m.to_node(h)};
  const std::array<double, 2> w{0.5, 0.5};
  const NodeH n = apply_split(m, e, node_data(c, midpoint(m, e), par.data(), w.data(), 2));
  ++c.cnt.splits;
  return n;
}

// ---------------------------------------------------------------- collapse
bool can_collapse(const Mesh& m, HalfedgeH h, const Vec2& p) {
  return check_collapse(m, h, p) == OpStatus::Ok;
}

NodeH do_collapse(Ctx& c, HalfedgeH h, const Vec2& p) {
  return apply_collapse(c.m, h, p, [&c](Mesh&, NodeH n, const Vec2& q) { move_node(c, n, q); });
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
  return k == 3 && check_delete_node(m, n) == OpStatus::Ok;
}

void do_delete_node3(Ctx& c, NodeH n) {
  apply_delete_node(c.m, n);
  ++c.cnt.node_deletions;
}

// ---------------------------------------------------------------- recovery
HalfedgeH recover(Ctx& c, NodeH a, NodeH b, const std::array<NodeH, 4>& locked, int* n_swaps) {
  Mesh& m = c.m;
  *n_swaps = 0;
  if (HalfedgeH e = m.find_halfedge(a, b); e.is_valid()) return e;
  auto is_locked = [&](EdgeH e) {
    const HalfedgeH h = Mesh::halfedge(e, 0);
    const NodeH x = m.from_node(h), y = m.to_node(h);
    for (int i = 0; i < 4; i += 2)
      if ((locked[i] == x && locked[i + 1] == y) || (locked[i] == y && locked[i + 1] == x)) return true;
    return false;
  };
  const RecoverResult r = recover_edge(m, a, b, is_locked);
  c.cnt.swaps += r.swaps_total;
  if (r.status != OpStatus::Ok) return {};
  *n_swaps = r.n_swaps;
  return m.find_halfedge(a, b);
}

// ---------------------------------------------------------------- merge
bool can_merge(Ctx& c, const std::array<NodeH, 4>& q, int max_tris) {
  return check_merge_quad(c.m, q, max_tris, &c.faces) == OpStatus::Ok;
}

FaceH do_merge(Ctx& c, const std::array<NodeH, 4>& q) {
  return apply_merge_quad(c.m, q);
}

}  // namespace aniquad::smt
