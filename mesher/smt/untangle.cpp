#include "mesher/smt/untangle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

namespace aniquad::smt {
namespace {

// An edge of metric length l counts as a corner of sine l / kLengthScale: an edge of twice the
// floor (kMinEdgeMetricLength) is as bad as a corner of 30°. The corner sines alone do not see
// a collapsing edge (a quad with a vanishing side keeps good corners), and maximising them
// once drove edges to 1e-5 of the unit.
constexpr double kLengthScale = 4.0 * kMinEdgeMetricLength;

double face_score(const Mesh& m, FaceH f) {
  const auto ns = m.face_nodes(f);
  const int k = m.face_size(f);
  double s = 1.0;
  for (int i = 0; i < k; ++i) {
    const Vec2& p = m.uv(ns[i]);
    const NodeH b = ns[(i + 1) % k];
    s = std::min(s, metric_corner_sine(m.metric(ns[i]), m.uv(b) - p, m.uv(ns[(i + k - 1) % k]) - p));
    s = std::min(s, mlen(m, ns[i], b) / kLengthScale);
  }
  return s;
}

// face_score's terms over n's star with n at p (stop_at: Star::min_sine's).
double star_score(const Star& star, const Vec2& p, double stop_at = -2.0) {
  double s = star.min_sine(p, stop_at);
  for (std::size_t e = 0; e < star.nbr.size() && s > stop_at; ++e)
    s = std::min(s, metric::length(p, star.nbr[e], *star.self_M, *star.nbr_M[e]) / kLengthScale);
  return s;
}

// The 16 compass directions of unit metric length at a node with metric M (uv vectors).
std::array<Vec2, 16> compass(const Mat2& M) {
  const Mat2 Si = metric::inv_sqrt(M);
  std::array<Vec2, 16> d;
  for (int k = 0; k < 16; ++k) {
    const double t = k * std::numbers::pi / 8.0;
    d[k] = Si * Vec2(std::cos(t), std::sin(t));
  }
  return d;
}

}  // namespace

double star_min_sine(const Mesh& m, NodeH n, const Vec2& p) {
  Star st;
  st.gather(m, n);
  return st.min_sine(p);
}

bool maximise_min_sine(Ctx& c, NodeH n, int max_steps, double cap) {
  Mesh& m = c.m;
  if (is_fixed(m, n) || m.is_isolated(n)) return false;
  const Vec2 p0 = m.uv(n);
  // First step: a fifth of the mean metric edge length at n (the shortest edge of a sliver
  // may be tiny; too long a step fails and is halved).
  double lsum = 0.0;
  int ne = 0;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    lsum += mlen(m, n, m.to_node(h)), ++ne;
    h = m.ccw_rotated(h);
  } while (h != h0);
  const std::array<Vec2, 16> dir = compass(m.metric(n));
  Vec2 p = p0;
  Star& star = c.star;
  star.gather(m, n);
  double f = star_score(star, p);
  double step = 0.2 * lsum / ne;
  const double step_min = 1e-3 * step;
  for (int it = 0; it < max_steps && step > step_min && f < cap; ++it) {
    int best = -1;
    double fb = f;
    for (int k = 0; k < 16; ++k) {
      const double fk = star_score(star, p + step * dir[k], fb);  // only a value above fb counts
      if (fk > fb) fb = fk, best = k;
    }
    // Strict convexity (the mesh's validity rule) is checked only for the winner.
    if (best >= 0 && fb > f + 1e-12 && star.valid_with(p + step * dir[best])) {
      p += step * dir[best];
      f = fb;
    } else {
      step *= 0.5;
    }
  }
  if (p == p0) return false;
  const Vec3 x0 = m.xyz(n);
  const Mat2 M0 = m.metric(n);
  const double f0 = star_score(star, p0);
  move_node(c, n, p);
  // With a metric evaluator the node's metric changes with its position: keep the move only
  // when the star is still better than before in the new metric.
  if (!c.pm) return true;
  star.refresh_node(m, n);  // the node's metric is the one at its new place
  if (star_score(star, p) <= f0) {
    m.set_uv(n, p0), m.set_xyz(n, x0), m.set_metric(n, M0);
    return false;
  }
  return true;
}

UntangleResult untangle(Ctx& c, const UntangleOptions& opt) {
  Mesh& m = c.m;
  UntangleResult r;
  std::vector<std::pair<double, int>> bad;
  auto collect = [&]() {
    bad.clear();
    double mn = 1.0;
    m.for_each_face([&](FaceH f) {
      const double s = face_score(m, f);
      mn = std::min(mn, s);
      if (s < opt.target) bad.emplace_back(s, f.idx);
    });
    std::sort(bad.begin(), bad.end());  // worst first, ties by id
    return mn;
  };
  r.min_before = r.min_after = collect();
  // A node whose search found no move stays put until a node of one of its faces moves: its
  // star is the same, so the same search would fail again (untangle only moves nodes). Such a
  // node is skipped — same result, fewer searches (a failed one costs ~10 halvings × 16 stars).
  std::vector<std::uint8_t> stuck(static_cast<std::size_t>(m.n_nodes_allocated()), 0);
  auto unstick_around = [&](NodeH n) {
    const HalfedgeH h0 = m.halfedge(n);
    HalfedgeH h = h0;
    do {
      const FaceH f = m.face(h);
      if (f.is_valid())
        for (NodeH o : m.face_nodes(f))
          if (o.is_valid()) stuck[static_cast<std::size_t>(o.idx)] = 0;
      h = m.ccw_rotated(h);
    } while (h != h0);
  };
  for (int round = 0; round < opt.rounds && !bad.empty(); ++round) {
    int moved = 0;
    for (const auto& [s, fi] : bad) {
      const FaceH f(fi);
      if (m.is_deleted(f)) continue;
      const auto ns = m.face_nodes(f);
      for (int i = 0; i < m.face_size(f); ++i) {
        if (stuck[static_cast<std::size_t>(ns[i].idx)]) continue;
        if (maximise_min_sine(c, ns[i], opt.max_steps, opt.cap)) {
          ++moved;
          unstick_around(ns[i]);
        } else {
          stuck[static_cast<std::size_t>(ns[i].idx)] = 1;
        }
      }
    }
    r.moves += moved;
    r.min_after = collect();
    if (moved == 0) break;
  }
  return r;
}

}  // namespace aniquad::smt
