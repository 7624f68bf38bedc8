#include "mesher/smt/smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace aniquad::smt {
namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Angle from a counter-clockwise to b in [0, 2π) (vectors already in metric space).
double ccw_angle(const Vec2& a, const Vec2& b) {
  double t = std::atan2(cross(a, b), a.dot(b));
  return t < 0.0 ? t + 2.0 * std::numbers::pi : t;
}

Vec2 unit(const Vec2& v) {
  const double n = v.norm();
  return n > 0.0 ? Vec2(v / n) : Vec2::Zero();
}

int corner_of(const std::array<NodeH, 4>& ns, NodeH n) {
  for (int i = 0; i < 4; ++i)
    if (ns[i] == n) return i;
  return -1;
}

}  // namespace

Vec2 floating_target(const Mesh& m, NodeH ni, FaceH quad, double omega) {
  const auto ns = m.face_nodes(quad);
  const int i = corner_of(ns, ni);
  const NodeH nj = ns[(i + 1) % 4], nk = ns[(i + 2) % 4], nl = ns[(i + 3) % 4];
  const Mat2 S = metric::sqrt(m.metric(ni));  // eq. 7: work in the metric space at NI
  const Vec2 pi = m.uv(ni);
  const Vec2 pj = S * (m.uv(nj) - pi), pk = S * (m.uv(nk) - pi), pl = S * (m.uv(nl) - pi);
  // eq. 2: length adjustments bring |NI NJ| and |NI NL| to one.
  const double lij = mlen(m, ni, nj), lil = mlen(m, ni, nl);
  const Vec2 dDij = (1.0 - 1.0 / lij) * pj;
  const Vec2 dDil = (1.0 - 1.0 / lil) * pl;
  // eq. 3: arc-length adjustments for the deviations of the angles at NL and NJ from 90°.
  const double ang_l = ccw_angle(-pl, pk - pl);  // interior angle at NL: from NL→NI to NL→NK
  const double ang_j = ccw_angle(pk - pj, -pj);  // interior angle at NJ: from NJ→NK to NJ→NI
  const Vec2 dAij = (kHalfPi - ang_l) * pl.norm() * unit(-pj);
  const Vec2 dAil = (kHalfPi - ang_j) * pj.norm() * unit(-pl);
  // eqs. 4a, 4b, 5.
  const Vec2 d = omega * dDij + (1.0 - omega) * dAij + omega * dDil + (1.0 - omega) * dAil;
  return pi + metric::inv_sqrt(m.metric(ni)) * d;
}

Vec2 row_target(const Mesh& m, NodeH ni, NodeH nj, FaceH q1, FaceH q2) {
  const Vec2 pi = m.uv(ni), pj = m.uv(nj);
  // eq. 6a: isoparametric target from the two quads.
  Vec2 hat = Vec2::Zero();
  std::array<Vec2, 2> pl;
  const std::array<FaceH, 2> qs{q1, q2};
  for (int a = 0; a < 2; ++a) {
    const auto ns = m.face_nodes(qs[a]);
    const int i = corner_of(ns, ni);
    const NodeH nx = ns[(i + 1) % 4] == nj ? ns[(i + 3) % 4] : ns[(i + 1) % 4];
    pl[a] = m.uv(nx);
    hat += pj + m.uv(nx) - m.uv(ns[(i + 2) % 4]);
  }
  hat *= 0.5;
  const Vec2 di = hat - pi;
  // eq. 6b: the new NJ→NI vector of unit metric length (mean of the end metrics).
  const Vec2 v = pi - pj, w = v + di;
  const double lw = 0.5 * (metric::length(w, m.metric(ni)) + metric::length(w, m.metric(nj)));
  const Vec2 dl = lw > 0.0 ? Vec2(w / lw - v) : Vec2::Zero();
  // eqs. 7–8: angular adjustment in the metric space at NI, vectors relative to NJ.
  const Mat2 S = metric::sqrt(m.metric(ni));
  const Vec2 ti = S * v, ta = S * (pl[0] - pj), tb = S * (pl[1] - pj);
  Vec2 b1 = unit(ta) + unit(tb);
  if (b1.norm() < 1e-9) b1 = Vec2(-(tb - ta).y(), (tb - ta).x());
  if (b1.dot(ti) < 0.0) b1 = -b1;
  const Vec2 b2 = unit(unit(ti) + unit(b1));
  const Vec2 e = tb - ta;
  const double den = cross(b2, e);
  Vec2 dc = Vec2::Zero();
  if (std::abs(den) > 1e-12 * e.norm() && b2.norm() > 0.0) {
    const double t = cross(ta, e) / den;  // Q = t·b2 on the line NI-1 NI+1
    if (t > 0.0) {
      const double lq = t;
      const double len = lq < 1.0 ? 0.5 * (lq + 1.0) : 1.0;               // eq. 8a
      const Vec2 pb2 = pj + metric::inv_sqrt(m.metric(ni)) * (len * b2);  // eq. 8b
      dc = pb2 - pi;                                                      // eq. 8c
    }
  }
  return pi + 0.5 * (dl + dc);  // eq. 9, averaged
}

Vec2 area_target(const Mesh& m, NodeH n) {
  Vec2 s = Vec2::Zero();
  double sa = 0.0;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    const FaceH f = m.face(h);
    if (f.is_valid()) {
      const auto ns = m.face_nodes(f);
      const int k = m.face_size(f);
      std::array<Vec2, 4> x;
      Vec2 cen = Vec2::Zero();
      Mat2 M = Mat2::Zero();
      for (int i = 0; i < k; ++i) {
        x[i] = m.uv(ns[i]);
        cen += x[i];
        M += m.metric(ns[i]);
      }
      cen /= k;
      double area = signed_area(x[0], x[1], x[2]);  // face_area_uv's fan
      if (k == 4) area += signed_area(x[0], x[2], x[3]);
      const double a =
          std::abs(area) * std::sqrt(std::max((M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0)) / (k * k), 0.0));
      s += a * cen;
      sa += a;
    }
    h = m.ccw_rotated(h);
  } while (h != h0);
  return sa > 0.0 ? Vec2(s / sa) : m.uv(n);
}

RoleInfo node_role(const Mesh& m, NodeH n) {
  RoleInfo r;
  if (is_fixed(m, n)) {
    r.role = NodeRole::Fixed;
    return r;
  }
  int nq = 0;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    const FaceH f = m.face(h);
    if (m.is_quad(f)) {
      if (nq == 0) r.q1 = f;
      if (nq == 1) r.q2 = f;
      ++nq;
      if (m.is_quad(m.face(Mesh::opposite(h)))) r.j = m.to_node(h);
    }
    h = m.ccw_rotated(h);
  } while (h != h0);
  if (nq == 1)
    r.role = NodeRole::Floating;
  else if (nq == 2 && r.j.is_valid())
    r.role = NodeRole::Row;
  else
    r.role = NodeRole::Other;
  return r;
}

namespace {

// The sine of corner i of a face of K corners already mapped into a metric space (t).
template <int K>
double mapped_corner_sine(const std::array<Vec2, 4>& t, int i) {
  const Vec2 a = t[i + 1 < K ? i + 1 : 0] - t[i], b = t[i > 0 ? i - 1 : K - 1] - t[i];
  return cross(a, b) / std::max(a.norm() * b.norm(), 1e-300);
}

}  // namespace

double star_quality(const Mesh& m, NodeH n, const Vec2& p) {
  // The smallest corner sine over the faces around n with n at p, all in the metric at n
  // (one M^(1/2) for the whole star keeps it cheap).
  const Mat2 S = metric::sqrt(m.metric(n));
  double q = 1.0;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    const FaceH f = m.face(h);
    if (f.is_valid()) {
      const auto ns = m.face_nodes(f);
      const int k = m.face_size(f);
      std::array<Vec2, 4> t;
      for (int i = 0; i < k; ++i) t[i] = S * (ns[i] == n ? p : m.uv(ns[i]));
      for (int i = 0; i < k; ++i)
        q = std::min(q, k == 4 ? mapped_corner_sine<4>(t, i) : mapped_corner_sine<3>(t, i));
    }
    h = m.ccw_rotated(h);
  } while (h != h0);
  return q;
}

void GuardStar::gather(const Mesh& m, NodeH n) {
  S_ = metric::sqrt(m.metric(n));
  faces_.clear();
  fixed_ = 1.0;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    const FaceH f = m.face(h);
    if (f.is_valid()) {
      Face& F = faces_.emplace_back();
      const auto ns = m.face_nodes(f);
      F.k = m.face_size(f);
      for (int i = 0; i < F.k; ++i) {
        if (ns[i] == n) F.self = i;
        F.x[i] = m.uv(ns[i]);
        F.t[i] = S_ * F.x[i];
      }
      if (F.k == 4) fixed_ = std::min(fixed_, mapped_corner_sine<4>(F.t, (F.self + 2) % 4));
    }
    h = m.ccw_rotated(h);
  } while (h != h0);
}

double GuardStar::quality(const Vec2& p) const {
  double q = fixed_;
  const Vec2 sp = S_ * p;
  for (const Face& F : faces_) {
    std::array<Vec2, 4> t = F.t;
    t[F.self] = sp;
    if (F.k == 4) {
      for (int i = 0; i < 4; ++i)
        if (i != (F.self + 2) % 4) q = std::min(q, mapped_corner_sine<4>(t, i));
    } else {
      for (int i = 0; i < 3; ++i) q = std::min(q, mapped_corner_sine<3>(t, i));
    }
  }
  return q;
}

bool smooth_node(Ctx& c, NodeH n, NodeRole as) {
  Mesh& m = c.m;
  const RoleInfo r = node_role(m, n);
  if (r.role == NodeRole::Fixed) return false;
  Vec2 p;
  if (as == NodeRole::Floating && r.role == NodeRole::Floating) {
    p = floating_target(m, n, r.q1, c.opt->omega);
  } else if (as == NodeRole::Row && r.role == NodeRole::Row) {
    p = row_target(m, n, r.j, r.q1, r.q2);
  } else {
    as = NodeRole::Other;
    p = area_target(m, n);
  }
  // A move must keep every element valid and, when opt.guarded_smoothing, must not lower the
  // worst corner of the star (in the metric): otherwise the area-weighted move is tried, then
  // the node stays (§3.5.2 (4)).
  GuardStar& st = c.guard;
  st.gather(m, n);
  const double q0 = c.opt->guarded_smoothing ? st.quality(m.uv(n)) : -2.0;
  auto good = [&](const Vec2& x) {
    return x.allFinite() && st.valid_with(x) && (q0 < -1.0 || st.quality(x) >= q0);
  };
  if (as != NodeRole::Other && !good(p)) {
    ++c.cnt.smooth_rejected;
    as = NodeRole::Other;
    p = area_target(m, n);
  }
  if (!good(p)) {
    ++c.cnt.smooth_rejected;
    return false;
  }
  move_node(c, n, p);
  if (as == NodeRole::Floating)
    ++c.cnt.smooth_floating;
  else if (as == NodeRole::Row)
    ++c.cnt.smooth_row;
  else
    ++c.cnt.smooth_area;
  return true;
}

void local_smoothing(Ctx& c, FaceH quad, std::vector<NodeH>& moved) {
  Mesh& m = c.m;
  const auto qn = m.face_nodes(quad);
  std::array<NodeH, 48> nb;
  int k = 0;
  for (int i = 0; i < 4; ++i) {
    const HalfedgeH h0 = m.halfedge(qn[i]);
    HalfedgeH h = h0;
    do {
      const NodeH o = m.to_node(h);
      if (std::find(qn.begin(), qn.end(), o) == qn.end() &&
          std::find(nb.begin(), nb.begin() + k, o) == nb.begin() + k && k < 48)
        nb[k++] = o;
      h = m.ccw_rotated(h);
    } while (h != h0);
  }
  std::array<NodeRole, 4> qrole;
  for (int i = 0; i < 4; ++i) qrole[i] = node_role(m, qn[i]).role;
  std::array<NodeRole, 48> nrole;
  for (int i = 0; i < k; ++i) nrole[i] = node_role(m, nb[i]).role;
  const std::array<NodeRole, 3> order{NodeRole::Floating, NodeRole::Row, NodeRole::Other};
  for (int pass = 0; pass < c.opt->smoothing_passes; ++pass) {
    for (NodeRole want : order)  // (i): the new quad's nodes, floating, row, others
      for (int i = 0; i < 4; ++i)
        if (qrole[i] == want && smooth_node(c, qn[i], want)) moved.push_back(qn[i]);
    for (NodeRole want : order)  // (ii), (iii), (iv): the neighbours
      for (int i = 0; i < k; ++i)
        if (nrole[i] == want && (want != NodeRole::Other || c.opt->smooth_neighbours) &&
            smooth_node(c, nb[i], want))
          moved.push_back(nb[i]);
  }
}

}  // namespace aniquad::smt
