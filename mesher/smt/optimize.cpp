#include "mesher/smt/optimize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesher/smt/smoothing.hpp"

namespace aniquad::smt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The corner terms of face F (K corners) with its node at p, added to r in corner order.
template <int K>
void add_face_terms(const Star::Face& F, const Vec2& p, StarEval& r) {
  std::array<Vec2, 4> x = F.x;
  x[F.self] = p;
  constexpr double target = K == 4 ? 0.0 : 0.5;
  const int op = K == 4 ? (F.self + 2) % 4 : -1;  // a quad's corner opposite the node: fixed
  for (int i = 0; i < K; ++i) {
    if (i == op) {
      r.energy += F.fixed_cos2;
      r.min_sine = std::min(r.min_sine, F.fixed_sine);
      continue;
    }
    const Vec2 a = x[i + 1 < K ? i + 1 : 0] - x[i], b = x[i > 0 ? i - 1 : K - 1] - x[i];
    const CornerCosSin t = corner_cos_sin(*F.M[i], F.sdet[i], a, b);
    r.energy += (t.cs - target) * (t.cs - target);
    r.min_sine = std::min(r.min_sine, t.sn);
  }
}

// E and the smallest corner sine of a gathered star with its node at p, in the node metric Mn.
// The terms of E are never negative and the sine only falls: once E ≥ loses_at or the sine is
// below floor the candidate has lost, and the partial values, which say so too, are returned.
StarEval evaluate(const Star& st, const Mat2& Mn, const Vec2& p, double w_len, double loses_at = kInf,
                  double floor = -kInf) {
  StarEval r;
  for (std::size_t e = 0; e < st.nbr.size(); ++e) {
    if (r.energy >= loses_at || r.min_sine < floor) return r;
    const double l = metric::length(p, st.nbr[e], Mn, *st.nbr_M[e]);
    const double ll = std::log(std::max(l, 1e-300));
    r.energy += w_len * ll * ll;
    if (st.edge_face[e] < 0) continue;
    const Star::Face& F = st.faces[static_cast<std::size_t>(st.edge_face[e])];
    if (F.k == 4)
      add_face_terms<4>(F, p, r);
    else
      add_face_terms<3>(F, p, r);
  }
  return r;
}

}  // namespace

StarEval star_eval(const Mesh& m, NodeH n, const Vec2& p, double w_len) {
  Star st;
  st.gather(m, n);
  return evaluate(st, m.metric(n), p, w_len);
}

bool optimize_node(Ctx& c, NodeH n, const OptimizeOptions& o) {
  Mesh& m = c.m;
  if (is_fixed(m, n) || m.is_isolated(n)) return false;
  const Vec2 p0 = m.uv(n);
  const Mat2& Mn = m.metric(n);
  // Candidate targets.
  std::array<Vec2, 8> cand;
  int nc = 0;
  cand[nc++] = area_target(m, n);
  Vec2 spring = Vec2::Zero(), iso = Vec2::Zero();
  int ne = 0, nq = 0;
  bool all_quads = true;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    const NodeH j = m.to_node(h);
    const Vec2 pj = m.uv(j);
    const double l = metric::length(p0, pj, Mn, m.metric(j));
    spring += pj + (p0 - pj) / std::max(l, 1e-12);  // the point at unit metric length from j
    ++ne;
    const FaceH f = m.face(h);
    if (f.is_valid() && m.is_quad(f)) {
      // h = n→j is in f: the corners after j are k (opposite) and l.
      const HalfedgeH hk = m.next(h);
      const NodeH k = m.to_node(hk), l2 = m.to_node(m.next(hk));
      iso += pj + m.uv(l2) - m.uv(k);
      ++nq;
    } else {
      all_quads = false;
    }
    h = m.ccw_rotated(h);
  } while (h != h0);
  if (ne > 0) cand[nc++] = spring / ne;
  if (nq > 0 && all_quads) cand[nc++] = iso / nq;
  const int nfull = nc;
  for (int i = 0; i < nfull; ++i) cand[nc++] = 0.5 * (p0 + cand[i]);
  Star& star = c.star;
  star.gather(m, n);
  const StarEval e0 = evaluate(star, Mn, p0, o.w_len);
  const double floor = std::min(e0.min_sine, o.sine_floor);
  double best = e0.energy * (1.0 - 1e-6);
  int bi = -1;
  for (int i = 0; i < nc; ++i) {
    if (!cand[i].allFinite()) continue;
    const StarEval e = evaluate(star, Mn, cand[i], o.w_len, best, floor);
    // The validity check (the costlier one) only for a candidate that would win.
    if (e.min_sine < floor || e.energy >= best || !star.valid_with(cand[i])) continue;
    best = e.energy, bi = i;
  }
  if (bi < 0) return false;
  const Vec3 x0 = m.xyz(n);
  const Mat2 M0 = Mn;
  move_node(c, n, cand[bi]);
  // An evaluator gives the node a new metric at its new place: the guard must hold in it too,
  // or the mesh's worst element could get worse after all.
  if (!c.pm) return true;
  star.refresh_node(m, n);  // the node's metric is the one at its new place
  if (evaluate(star, m.metric(n), cand[bi], 0.0).min_sine < floor) {
    m.set_uv(n, p0), m.set_xyz(n, x0), m.set_metric(n, M0);
    return false;
  }
  return true;
}

}  // namespace aniquad::smt
