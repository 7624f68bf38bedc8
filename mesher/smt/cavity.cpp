// Cavity re-quadrangulation on the surface: the last local repair of a face that the fold
// repair (surface_untangle.cpp) could not make valid. See cavity.hpp.
#include "mesher/smt/cavity.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

#include "mesher/core/metric.hpp"
#include "mesher/core/ops.hpp"
#include "mesher/core/surface_check.hpp"

namespace aniquad {
namespace {

/// A corner must turn at least this much on the surface (a sine; the check's flat limit is
/// 1e-6): a new face that is barely valid is no repair.
constexpr double kMinCornerSine = 1e-3;
/// surface_check.cpp's straight corner.
constexpr double kFlatSine = 1e-6;
/// The score of a straight corner between two patch-boundary segments.
constexpr double kFlatScore = 2e-3;
/// The largest cavity boundary looked at (the DP is O(n⁴)).
constexpr int kMaxLoop = 24;
/// The largest loop given a ring of quads inside it (each copy searched for on its own).
constexpr int kMaxRingLoop = 12;
/// Ring searches in one requad_cavities call (each evaluates the surface some thousand times;
/// folds of the CAD surface itself, which no filling mends, would otherwise take them all).
constexpr int kRingSearches = 24;

/// A point of a cavity: a loop node, or the candidate centre of a fan.
struct Pt {
  Vec2 uv = Vec2::Zero();
  Vec3 xyz = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  ///< r_u × r_v
  Mat2 M = Mat2::Identity();
  bool cad = false;  ///< on a CAD curve or point
  /// A pole's free coordinate (Mesh::pole; -1: not a pole): in a quad it sits where its
  /// collapsed line is seen from the quad's other corners; `normal` is the surface's just
  /// inside the cavity.
  int pole = -1;
};

/// The corners of a quad in (u,v) as the quad sees them (a pole along its collapsed line at
/// the other corners' mean), with the metric of each (a pole's: its neighbour's in the quad,
/// as the surface check measures an edge at a pole).
struct LocalQuad {
  std::array<Vec2, 4> uv;
  std::array<Mat2, 4> M;
};
LocalQuad local_quad(const std::array<const Pt*, 4>& q) {
  LocalQuad l;
  for (std::size_t j = 0; j < 4; ++j) {
    l.uv[j] = q[j]->uv;
    l.M[j] = q[j]->M;
    const int f = q[j]->pole;
    if (f < 0) continue;
    double c = 0.0;
    for (std::size_t i = 1; i < 4; ++i) c += q[(j + i) % 4]->uv[f] / 3.0;
    l.uv[j][f] = c;
    l.M[j] = q[(j + 1) % 4]->M;
  }
  return l;
}

/// (smallest face score, sum of face scores): compared lexicographically, larger is better.
struct Score {
  double min = std::numeric_limits<double>::infinity();
  double sum = 0.0;
  [[nodiscard]] bool valid() const { return min > 0.0; }
  [[nodiscard]] bool operator>(const Score& o) const { return min > o.min || (min == o.min && sum > o.sum); }
  [[nodiscard]] Score plus(const Score& o) const { return {std::min(min, o.min), sum + o.sum}; }
};
constexpr Score kInvalid{-1.0, 0.0};

[[nodiscard]] double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// A quad's score, or a negative one when it would be invalid on the surface: every corner
/// strictly convex in (u,v) and turning with the surface normal there (surface_check.hpp's
/// test, with a margin), no edge collapsed by the check's rule. The score is the smallest of the
/// corner sines on the surface, the corner sines in the metric and the edge metric lengths / 0.4
/// (capped at 1), as the fold repair scores a star. A corner with flat_ok (both its sides on the
/// patch boundary) may be straight (|sine| below the check's 1e-6): a CAD point in the middle
/// of a side, as the check counts it; still convex in (u,v)); it scores
/// kFlatScore, so that such a quad is taken only where nothing else is valid.
[[nodiscard]] double quad_score(const std::array<const Pt*, 4>& q, const std::array<bool, 4>& flat_ok) {
  double s = 1.0;
  const LocalQuad lq = local_quad(q);
  std::array<double, 4> len{};
  for (std::size_t j = 0; j < 4; ++j)
    len[j] = metric::length(lq.uv[j], lq.uv[(j + 1) % 4], lq.M[j], lq.M[(j + 1) % 4]);
  const std::array<Vec3, 4> xs{q[0]->xyz, q[1]->xyz, q[2]->xyz, q[3]->xyz};
  const Vec3 area = face_vector_area(xs);
  for (int j = 0; j < 4; ++j) {
    const Pt& p = *q[static_cast<std::size_t>(j)];
    const Pt& nx = *q[static_cast<std::size_t>((j + 1) % 4)];
    const Pt& pv = *q[static_cast<std::size_t>((j + 3) % 4)];
    const auto uj = static_cast<std::size_t>(j);
    const Vec2 d1 = lq.uv[(uj + 1) % 4] - lq.uv[uj], d2 = lq.uv[(uj + 3) % 4] - lq.uv[uj];
    const double c = cross2(d1, d2);
    const Vec3 e1 = nx.xyz - p.xyz, e2 = pv.xyz - p.xyz;
    const double ss = corner_sine_on_surface(e1, e2, p.normal, area);
    if (!(c > 0.0)) return -1.0;  // every face strictly convex in (u,v), as validate() asks
    if (flat_ok[static_cast<std::size_t>(j)] && std::abs(ss) < kFlatSine) {
      s = std::min(s, kFlatScore);  // allowed, but any other valid filling is preferred
    } else {
      if (!(ss > kMinCornerSine)) return -1.0;
      const Mat2& Mp = lq.M[uj];
      const double l1 = metric::length(d1, Mp), l2 = metric::length(d2, Mp);
      const double sm =
          l1 > 0.0 && l2 > 0.0 ? c * std::sqrt(std::max(0.0, Mp.determinant())) / (l1 * l2) : 0.0;
      s = std::min({s, ss, sm});
    }
    const double l = len[static_cast<std::size_t>(j)];
    if (p.cad && nx.cad) continue;  // the check exempts edges between CAD nodes
    if (l < kMinEdgeMetricLength && l < kMinEdgeMetricLength * len[static_cast<std::size_t>((j + 2) % 4)])
      return -1.0;
    s = std::min(s, l / 0.4);
  }
  return s;
}

/// One cavity: a disk of faces, its boundary loop (CCW) and the nodes inside it.
struct Cavity {
  std::vector<FaceH> faces;
  std::vector<NodeH> loop;
  std::vector<NodeH> inner;
  std::vector<Pt> pts;                 ///< per loop node
  std::vector<std::uint8_t> boundary;  ///< per loop edge k → k+1: on the patch boundary

  /// Which corners of the quad (loop indices; size() = a centre) may be straight.
  [[nodiscard]] std::array<bool, 4> flat_ok(const std::array<int, 4>& q) const {
    const int n = static_cast<int>(loop.size());
    auto side = [&](int x, int y) {
      return x < n && y == (x + 1) % n && boundary[static_cast<std::size_t>(x)] != 0;
    };
    std::array<bool, 4> ok{};
    for (int j = 0; j < 4; ++j)
      ok[static_cast<std::size_t>(j)] =
          side(q[static_cast<std::size_t>((j + 3) % 4)], q[static_cast<std::size_t>(j)]) &&
          side(q[static_cast<std::size_t>(j)], q[static_cast<std::size_t>((j + 1) % 4)]);
    return ok;
  }
};

/// The faces sharing a node with any face of `seed`.
std::vector<FaceH> grow(const Mesh& m, const std::vector<FaceH>& seed) {
  std::vector<FaceH> out = seed;
  for (const FaceH f : seed) {
    const auto fn = m.face_nodes(f);
    for (int j = 0; j < m.face_size(f); ++j)
      for (const FaceH g : m.faces_around(fn[static_cast<std::size_t>(j)])) out.push_back(g);
  }
  std::sort(out.begin(), out.end(), [](FaceH a, FaceH b) { return a.idx < b.idx; });
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool contains(const std::vector<FaceH>& sorted, FaceH f) {
  return f.is_valid() &&
         std::binary_search(sorted.begin(), sorted.end(), f, [](FaceH a, FaceH b) { return a.idx < b.idx; });
}

/// The cavity of the faces, when they form a disk with one simple boundary loop of at most
/// kMaxLoop nodes, all quads, with nothing inside but free surface nodes of a regular chart.
std::optional<Cavity> cavity_of(const Mesh& m, const Surface& surface, std::vector<FaceH> faces) {
  Cavity c;
  c.faces = std::move(faces);
  std::unordered_map<int, HalfedgeH> out_of;        // loop node → its boundary half-edge
  std::unordered_map<int, bool> on_patch_boundary;  // … and whether that edge is the patch's
  int n_boundary = 0;
  for (const FaceH f : c.faces) {
    if (!m.is_quad(f)) return std::nullopt;
    for (const HalfedgeH h : m.face_halfedges(f)) {
      const HalfedgeH o = Mesh::opposite(h);
      if (!m.is_boundary(o) && contains(c.faces, m.face(o))) continue;
      ++n_boundary;
      if (!out_of.emplace(m.from_node(h).idx, h).second) return std::nullopt;  // pinched
      on_patch_boundary.emplace(m.from_node(h).idx, m.is_boundary(o));
    }
  }
  if (n_boundary < 4 || n_boundary > kMaxLoop || out_of.empty()) return std::nullopt;
  // Start at the smallest node id: the same cavity gives the same loop (deterministic).
  NodeH start(std::min_element(out_of.begin(), out_of.end(), [](const auto& a, const auto& b) {
                return a.first < b.first;
              })->first);
  NodeH v = start;
  do {
    c.loop.push_back(v);
    c.boundary.push_back(on_patch_boundary[v.idx] ? 1 : 0);
    const auto it = out_of.find(v.idx);
    if (it == out_of.end()) return std::nullopt;
    v = m.to_node(it->second);
  } while (v != start && static_cast<int>(c.loop.size()) <= n_boundary);
  if (static_cast<int>(c.loop.size()) != n_boundary) return std::nullopt;  // several loops
  for (const FaceH f : c.faces) {
    const auto fn = m.face_nodes(f);
    for (int j = 0; j < 4; ++j) {
      const NodeH u = fn[static_cast<std::size_t>(j)];
      if (out_of.contains(u.idx) || std::find(c.inner.begin(), c.inner.end(), u) != c.inner.end()) continue;
      if (m.cls(u).kind != NodeKind::Surface || m.is_pole(u)) return std::nullopt;
      c.inner.push_back(u);
    }
  }
  std::vector<Vec2> uv;
  for (const NodeH u : c.loop) uv.push_back(m.uv(u));
  std::vector<Vec3> ru(uv.size()), rv(uv.size());
  surface.evaluate(uv, {}, ru, rv);
  for (std::size_t i = 0; i < uv.size(); ++i) {
    const NodeH u = c.loop[i];
    // A pole of the loop (a strip's tip at a collapsed side: CrankArm): the surface check's
    // normal just inside its cavity face.
    const Vec3 n = m.is_pole(u) ? normal_inside(m, surface, m.face(out_of.at(u.idx)), u, m.pole(u))
                                : Vec3(ru[i].cross(rv[i]));
    if (!m.is_pole(u) && !(n.norm() > 1e-7 * ru[i].norm() * rv[i].norm()))
      return std::nullopt;  // chart collapses
    if (!(n.norm() > 0.0)) return std::nullopt;
    c.pts.push_back({m.uv(u), m.xyz(u), n, m.metric(u), m.cls(u).kind != NodeKind::Surface, m.pole(u)});
  }
  return c;
}

/// A filling of a cavity: quads over loop indices (n, n + 1, …: the new nodes, `added`).
struct Filling {
  std::vector<std::array<int, 4>> quads;
  Score score = kInvalid;
  std::vector<Pt> added;
};

/// The new point at (u,v): on the surface, with its metric and normal.
Pt point_at(const Surface& surface, const PatchMetric& pm, const Vec2& uv) {
  Pt p;
  p.uv = uv;
  Vec3 ru, rv;
  surface.evaluate({&uv, 1}, {&p.xyz, 1}, {&ru, 1}, {&rv, 1});
  pm.eval(uv, nullptr, &p.M);
  p.normal = ru.cross(rv);
  return p;
}

/// The best quadrangulation with no node inside of the polygon pts[0], …, pts[n-1] (CCW), by
/// dynamic programming over its chords: best(i, j) fills the polygon i, i+1, …, j closed by the
/// chord j → i with one quad (i, a, b, j) and the fillings of (i, a), (a, b), (b, j); a chord
/// (i, j) is used only where chord_ok(i, j). All quads positive and convex in (u,v) ⇒ they tile
/// the polygon without overlap. Quads over polygon indices; score invalid when none.
template <class ChordOk, class FlatOk>
Filling fill_polygon(const std::vector<const Pt*>& pts, const ChordOk& chord_ok, const FlatOk& flat_ok) {
  const int n = static_cast<int>(pts.size());
  auto side_ok = [&](int i, int j) { return j == i + 1 || chord_ok(i, j); };
  std::vector<Score> best(static_cast<std::size_t>(n * n), kInvalid);
  std::vector<std::array<int, 2>> pick(static_cast<std::size_t>(n * n), {-1, -1});
  auto at = [&](int i, int j) -> Score& { return best[static_cast<std::size_t>(i * n + j)]; };
  for (int i = 0; i + 1 < n; ++i) at(i, i + 1) = Score{};
  for (int d = 3; d < n; d += 2)
    for (int i = 0; i + d < n; ++i) {
      const int j = i + d;
      for (int a = i + 1; a < j; a += 2)
        for (int b = a + 1; b < j; b += 2) {
          if (!side_ok(i, a) || !side_ok(a, b) || !side_ok(b, j)) continue;
          const Score rest = at(i, a).plus(at(a, b)).plus(at(b, j));
          if (!rest.valid()) continue;
          const double q = quad_score({pts[static_cast<std::size_t>(i)], pts[static_cast<std::size_t>(a)],
                                       pts[static_cast<std::size_t>(b)], pts[static_cast<std::size_t>(j)]},
                                      flat_ok({i, a, b, j}));
          if (!(q > 0.0)) continue;
          const Score s = rest.plus(Score{q, q});
          if (s > at(i, j)) at(i, j) = s, pick[static_cast<std::size_t>(i * n + j)] = {a, b};
        }
    }
  Filling out;
  if (n < 4) return out;
  out.score = at(0, n - 1);
  if (!out.score.valid()) return out;
  std::vector<std::array<int, 2>> todo{{0, n - 1}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if (j == i + 1) continue;
    const auto [a, b] = pick[static_cast<std::size_t>(i * n + j)];
    out.quads.push_back({i, a, b, j});
    todo.push_back({i, a});
    todo.push_back({a, b});
    todo.push_back({b, j});
  }
  return out;
}

/// The best quadrangulation of the loop polygon with no node inside (fill_polygon). A chord
/// must not be an edge already used outside the cavity.
Filling fill_without_nodes(const Mesh& m, const Cavity& c) {
  const int n = static_cast<int>(c.loop.size());
  std::vector<std::uint8_t> chord_ok(static_cast<std::size_t>(n * n), 1);
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      const HalfedgeH h =
          m.find_halfedge(c.loop[static_cast<std::size_t>(i)], c.loop[static_cast<std::size_t>(j)]);
      const bool inside = h.is_valid() && !m.is_boundary(h) && !m.is_boundary(Mesh::opposite(h)) &&
                          contains(c.faces, m.face(h)) && contains(c.faces, m.face(Mesh::opposite(h)));
      if (h.is_valid() && !inside) chord_ok[static_cast<std::size_t>(i * n + j)] = 0;
    }
  std::vector<const Pt*> pts;
  for (const Pt& p : c.pts) pts.push_back(&p);
  return fill_polygon(
      pts, [&](int i, int j) { return chord_ok[static_cast<std::size_t>(i * n + j)] != 0; },
      [&](const std::array<int, 4>& q) { return c.flat_ok(q); });
}

/// The search's value of a quad: its score when valid, else below every valid one and graded
/// by its worst corner (so that a straight corner can be turned by the search); `hard`: the
/// score alone.
double search_value(const std::array<const Pt*, 4>& q, bool hard) {
  const double v = quad_score(q, {});
  if (v > 0.0 || hard) return v;
  const std::array<Vec3, 4> xs{q[0]->xyz, q[1]->xyz, q[2]->xyz, q[3]->xyz};
  const Vec3 area = face_vector_area(xs);
  const LocalQuad lq = local_quad(q);
  double worst = 1.0;
  for (std::size_t j = 0; j < 4; ++j) {
    const Pt &p = *q[j], &nx = *q[(j + 1) % 4], &pv = *q[(j + 3) % 4];
    const Vec2 d1 = lq.uv[(j + 1) % 4] - lq.uv[j], d2 = lq.uv[(j + 3) % 4] - lq.uv[j];
    const double l = d1.norm() * d2.norm();
    worst = std::min({worst, l > 0.0 ? cross2(d1, d2) / l : -1.0,
                      corner_sine_on_surface(nx.xyz - p.xyz, pv.xyz - p.xyz, p.normal, area)});
  }
  return worst - 2.0;
}

/// The quads over pts (the loop's n points, then the new ones) with the new points moved by a
/// compass search in (u,v), point after point (first steps `steps`), while the filling's value
/// rises, each move scored on the quads it touches. The filling when every quad is valid then.
Filling search_filling(const Cavity& c, const Surface& surface, const PatchMetric& pm, std::vector<Pt> pts,
                       const std::vector<std::array<int, 4>>& quads, const std::vector<double>& steps) {
  const int n = static_cast<int>(c.loop.size());
  const int added = static_cast<int>(pts.size()) - n;
  std::vector<std::vector<int>> touching(static_cast<std::size_t>(added));  // per new point: its quads
  for (std::size_t i = 0; i < quads.size(); ++i)
    for (const int v : quads[i])
      if (v >= n) touching[static_cast<std::size_t>(v - n)].push_back(static_cast<int>(i));
  auto quad_value = [&](std::size_t i, bool hard) {
    const auto& q = quads[i];
    return search_value({&pts[static_cast<std::size_t>(q[0])], &pts[static_cast<std::size_t>(q[1])],
                         &pts[static_cast<std::size_t>(q[2])], &pts[static_cast<std::size_t>(q[3])]},
                        hard);
  };
  std::vector<double> values(quads.size());
  for (std::size_t i = 0; i < quads.size(); ++i) values[i] = quad_value(i, false);
  auto total = [&] {
    Score s;
    for (const double v : values) s = s.plus(Score{v, v});
    return s;
  };
  Score s = total();
  for (int sweep = 0; sweep < 2; ++sweep)
    for (int k = 0; k < added; ++k) {
      Pt& p = pts[static_cast<std::size_t>(n + k)];
      const std::vector<int>& mine = touching[static_cast<std::size_t>(k)];
      std::vector<double> keep_values(mine.size());
      double step = steps[static_cast<std::size_t>(k)];
      const double floor = 1e-3 * step;
      for (int it = 0; it < 16 && step > floor; ++it) {
        bool moved = false;
        for (const Vec2& dir : {Vec2(1, 0), Vec2(-1, 0), Vec2(0, 1), Vec2(0, -1)}) {
          const Pt keep = p;
          for (std::size_t j = 0; j < mine.size(); ++j)
            keep_values[j] = values[static_cast<std::size_t>(mine[j])];
          p = point_at(surface, pm, keep.uv + step * dir);
          for (const int i : mine)
            values[static_cast<std::size_t>(i)] = quad_value(static_cast<std::size_t>(i), false);
          const Score st = total();
          if (st > s) {
            s = st, moved = true;
          } else {
            p = keep;
            for (std::size_t j = 0; j < mine.size(); ++j)
              values[static_cast<std::size_t>(mine[j])] = keep_values[j];
          }
        }
        if (!moved) step *= 0.5;
      }
    }
  Filling out;
  Score hard;
  for (std::size_t i = 0; i < quads.size() && hard.valid(); ++i) {
    const double v = quad_value(i, true);
    hard = v > 0.0 ? hard.plus(Score{v, v}) : kInvalid;
  }
  if (!hard.valid()) return out;
  out.score = hard;
  out.added.assign(pts.begin() + n, pts.end());
  out.quads = quads;
  return out;
}

/// The loop with a ring of n quads inside it (loop nodes k, k+1 and their inner copies k+1',
/// k'), the inner polygon filled with no node inside (fill_polygon): the filling a CAD face
/// smaller than the size needs when its loop has a straight corner (a triangle's side in two
/// segments: its one quad would have a corner of 180°; a fan of two quads shares two edges).
/// Each copy starts at a fraction of the way from its loop node to the loop's centroid and is
/// moved by a compass search in (u,v), node after node, while the filling's score rises.
Filling fill_with_ring(const Cavity& c, const Surface& surface, const PatchMetric& pm) {
  const int n = static_cast<int>(c.loop.size());
  Filling out;
  if (n < 4 || n > kMaxRingLoop) return out;
  Vec2 mean = Vec2::Zero();
  for (const Pt& p : c.pts) mean += p.uv / n;
  std::vector<double> steps;
  for (const Pt& p : c.pts) steps.push_back(0.25 * (p.uv - mean).norm());
  for (const double t : {0.5, 0.35, 0.65}) {
    // Points 0 … n-1: the loop; n … 2n-1: the copies.
    std::vector<Pt> pts = c.pts;
    for (const Pt& p : c.pts) pts.push_back(point_at(surface, pm, mean + t * (p.uv - mean)));
    std::vector<const Pt*> inner;
    for (int k = 0; k < n; ++k) inner.push_back(&pts[static_cast<std::size_t>(n + k)]);
    // The inner polygon's filling, chosen at the start and kept while its nodes move; where
    // none is valid at the start (a straight corner copied from the loop), a strip of quads
    // (k, k+1, n-2-k, n-1-k), whose corners the search then turns.
    Filling in = fill_polygon(
        inner, [](int, int) { return true; },
        [](const std::array<int, 4>&) { return std::array<bool, 4>{}; });
    if (!in.score.valid()) {
      in.quads.clear();
      for (int k = 0; k + 2 <= n / 2; ++k) in.quads.push_back({k, k + 1, n - 2 - k, n - 1 - k});
    }
    std::vector<std::array<int, 4>> quads;
    for (int k = 0; k < n; ++k) quads.push_back({k, (k + 1) % n, n + (k + 1) % n, n + k});
    for (const auto& q : in.quads) quads.push_back({n + q[0], n + q[1], n + q[2], n + q[3]});
    Filling f = search_filling(c, surface, pm, std::move(pts), quads, steps);
    if (f.score.valid()) return f;  // the first start that gives a valid ring
  }
  return out;
}

/// A hexagonal loop h0 … h5 as four quads round two new nodes a, b, with h_r and h_{r+3} in one
/// quad each and the other four loop nodes in two: (h_{r+2}, h_{r+3}, h_{r+4}, a),
/// (h_{r+1}, h_{r+2}, a, b), (h_r, h_{r+1}, b, h_{r+5}), (b, a, h_{r+4}, h_{r+5}). The tip of a
/// strip one quad wide needs it where the tip's quad has a straight corner on a side (CrankArm
/// at 1/80: a corner 0.004 concave on the surface; no ring fits in an 11° tip): the straight
/// node gets an edge inside. Best of the three r, the new nodes placed by the compass search.
Filling fill_with_ladder(const Cavity& c, const Surface& surface, const PatchMetric& pm) {
  Filling out;
  if (c.loop.size() != 6) return out;
  Vec2 mean = Vec2::Zero();
  for (const Pt& p : c.pts) mean += p.uv / 6.0;
  double radius = 0.0;
  for (const Pt& p : c.pts) radius += (p.uv - mean).norm() / 6.0;
  auto h = [](int r, int k) { return (r + k) % 6; };
  for (int r = 0; r < 3; ++r) {
    std::vector<Pt> pts = c.pts;
    const Vec2 a =
        (c.pts[static_cast<std::size_t>(h(r, 2))].uv + c.pts[static_cast<std::size_t>(h(r, 4))].uv + mean) /
        3.0;
    const Vec2 b =
        (c.pts[static_cast<std::size_t>(h(r, 1))].uv + c.pts[static_cast<std::size_t>(h(r, 5))].uv + mean) /
        3.0;
    pts.push_back(point_at(surface, pm, a));
    pts.push_back(point_at(surface, pm, b));
    const std::vector<std::array<int, 4>> quads{{h(r, 2), h(r, 3), h(r, 4), 6},
                                                {h(r, 1), h(r, 2), 6, 7},
                                                {h(r, 0), h(r, 1), 7, h(r, 5)},
                                                {7, 6, h(r, 4), h(r, 5)}};
    Filling f = search_filling(c, surface, pm, std::move(pts), quads, {0.25 * radius, 0.25 * radius});
    if (f.score > out.score) out = std::move(f);
  }
  return out;
}

/// The loop as a fan of n/2 quads round one new node (loop nodes k, k+1, k+2 and the centre,
/// k of the given parity), the centre placed by a compass search in (u,v) from the loop's
/// centroid and from each node it replaces.
Filling fill_with_fan(const Cavity& c, const Mesh& m, const Surface& surface, const PatchMetric& pm,
                      int parity) {
  const int n = static_cast<int>(c.loop.size());
  Filling out;
  if (n < 6) return out;  // a fan of two quads shares two edges
  auto make = [&](const Vec2& uv) { return point_at(surface, pm, uv); };
  auto score_at = [&](const Pt& centre) {
    Score s;
    for (int k = parity; k < n + parity; k += 2) {
      const double q =
          quad_score({&c.pts[static_cast<std::size_t>(k % n)], &c.pts[static_cast<std::size_t>((k + 1) % n)],
                      &c.pts[static_cast<std::size_t>((k + 2) % n)], &centre},
                     c.flat_ok({k % n, (k + 1) % n, (k + 2) % n, n}));
      if (!(q > 0.0)) return kInvalid;
      s = s.plus(Score{q, q});
    }
    return s;
  };
  Vec2 mean = Vec2::Zero();
  double radius = 0.0;
  for (const Pt& p : c.pts) mean += p.uv / n;
  for (const Pt& p : c.pts) radius += (p.uv - mean).norm() / n;
  std::vector<Vec2> starts{mean};
  for (const NodeH u : c.inner) starts.push_back(m.uv(u));
  for (const Vec2& s0 : starts) {
    Pt p = make(s0);
    Score s = score_at(p);
    double step = 0.25 * radius;
    for (int it = 0; it < 24 && step > 1e-4 * radius; ++it) {
      bool moved = false;
      for (const Vec2& dir : {Vec2(1, 0), Vec2(-1, 0), Vec2(0, 1), Vec2(0, -1)}) {
        const Pt t = make(p.uv + step * dir);
        const Score st = score_at(t);
        if (st > s) p = t, s = st, moved = true;
      }
      if (!moved) step *= 0.5;
    }
    if (s > out.score) out.score = s, out.added = {p};
  }
  if (!out.score.valid()) return out;
  for (int k = parity; k < n + parity; k += 2) out.quads.push_back({k % n, (k + 1) % n, (k + 2) % n, n});
  return out;
}

/// No interior node of the patch may be left with two faces (a doublet).
bool leaves_no_doublet(const Mesh& m, const Cavity& c, const Filling& fl) {
  const int n = static_cast<int>(c.loop.size());
  std::vector<int> uses(static_cast<std::size_t>(n), 0);
  for (const auto& q : fl.quads)
    for (const int k : q)
      if (k < n) ++uses[static_cast<std::size_t>(k)];
  for (int k = 0; k < n; ++k) {
    const NodeH u = c.loop[static_cast<std::size_t>(k)];
    if (m.is_boundary(u)) continue;
    int outside = 0;
    for (const FaceH f : m.faces_around(u)) outside += contains(c.faces, f) ? 0 : 1;
    if (outside + uses[static_cast<std::size_t>(k)] <= 2) return false;
  }
  return true;
}

/// The score of the faces the cavity holds now, as a filling's is counted (a face with a node
/// where the chart collapses counts as invalid: the cavity is not taken then anyway).
Score current_score(const Mesh& m, const Cavity& c, const Surface& surface) {
  std::unordered_map<int, int> loop_index;
  for (std::size_t k = 0; k < c.loop.size(); ++k) loop_index.emplace(c.loop[k].idx, static_cast<int>(k));
  std::unordered_map<int, Pt> inner;
  for (const NodeH u : c.inner) {
    Pt p;
    const Vec2 uv = m.uv(u);
    Vec3 ru, rv;
    surface.evaluate({&uv, 1}, {}, {&ru, 1}, {&rv, 1});
    inner.emplace(u.idx, Pt{uv, m.xyz(u), ru.cross(rv), m.metric(u), false});
  }
  Score s;
  for (const FaceH f : c.faces) {
    const auto fn = m.face_nodes(f);
    std::array<const Pt*, 4> q{};
    std::array<int, 4> idx{};
    for (std::size_t j = 0; j < 4; ++j) {
      const auto it = loop_index.find(fn[j].idx);
      idx[j] = it != loop_index.end() ? it->second : static_cast<int>(c.loop.size());
      q[j] = it != loop_index.end() ? &c.pts[static_cast<std::size_t>(it->second)] : &inner.at(fn[j].idx);
    }
    const double v = quad_score(q, c.flat_ok(idx));
    if (!(v > 0.0)) return kInvalid;
    s = s.plus(Score{v, v});
  }
  return s;
}

/// The classification of a node added inside the patch: an inner node's, else any surface
/// node's of the mesh, else a surface node of unknown tag (as the SMT gives a node it places
/// from boundary nodes).
Classification surface_class(const Mesh& m, const Cavity& c) {
  if (!c.inner.empty()) return m.cls(c.inner.front());
  for (int i = 0; i < m.n_nodes_allocated(); ++i)
    if (!m.is_deleted(NodeH(i)) && m.cls(NodeH(i)).kind == NodeKind::Surface) return m.cls(NodeH(i));
  return Classification{NodeKind::Surface, -1, 0.0};
}

/// Fills the cavity with its best valid filling when that scores above the faces it holds;
/// false when there is none. While `ring` (a budget: searches left) is positive, a cavity
/// invalid now that no filling without inner nodes makes valid may get a ring of quads inside
/// its loop (fill_with_ring; each search takes one from the budget).
bool refill(Mesh& m, const Cavity& c, const Surface& surface, const PatchMetric* pm, int& ring) {
  const Score now = current_score(m, c, surface);
  std::vector<Filling> options{fill_without_nodes(m, c)};
  if (pm != nullptr && !c.inner.empty())
    for (const int parity : {0, 1}) options.push_back(fill_with_fan(c, m, surface, *pm, parity));
  if (pm != nullptr && ring > 0 && !now.valid() && !options.front().score.valid()) {
    --ring;
    options.push_back(fill_with_ring(c, surface, *pm));
    options.push_back(fill_with_ladder(c, surface, *pm));
  }
  std::sort(options.begin(), options.end(),
            [](const Filling& a, const Filling& b) { return a.score > b.score; });
  for (const Filling& fl : options) {
    if (!fl.score.valid() || !(fl.score.min > now.min) || !leaves_no_doublet(m, c, fl)) continue;
    std::vector<NodeH> nodes = c.loop;
    for (const Pt& p : fl.added) {
      NodeData d;
      d.uv = p.uv;
      d.xyz = p.xyz;
      d.M = p.M;
      d.cls = surface_class(m, c);
      nodes.push_back(m.add_node(d));
    }
    std::vector<std::vector<NodeH>> faces;
    for (const auto& q : fl.quads) {
      std::vector<NodeH> f;
      for (const int k : q) f.push_back(nodes[static_cast<std::size_t>(k)]);
      faces.push_back(std::move(f));
    }
    m.replace_faces(c.faces, faces);
    validate_if_paranoid(m, "cavity re-fill");
    return true;
  }
  return false;
}

/// Re-fills the cavity of `region`, grown by one ring of faces before each of `rings` tries
/// (before the first only with grow_first): whether one was re-filled.
bool refill_growing(Mesh& mesh, const Surface& surface, const PatchMetric* metric, std::vector<FaceH> region,
                    int rings, bool grow_first, int& with_ring) {
  for (int ring = 0; ring < rings; ++ring) {
    if (grow_first || ring > 0) region = grow(mesh, region);
    const std::optional<Cavity> c = cavity_of(mesh, surface, region);
    if (c && refill(mesh, *c, surface, metric, with_ring)) return true;
  }
  return false;
}

}  // namespace

int requad_cavities(Mesh& mesh, const Surface& surface, const PatchMetric* metric, std::span<const int> faces,
                    bool ring) {
  int refilled = 0;
  int budget = ring ? kRingSearches : 0;
  for (const int fi : faces)
    if (fi >= 0 && fi < mesh.n_faces_allocated() && !mesh.is_deleted(FaceH(fi)) && mesh.is_quad(FaceH(fi)))
      refilled += refill_growing(mesh, surface, metric, {FaceH(fi)}, 3, true, budget) ? 1 : 0;
  return refilled;
}

int requad_node_stars(Mesh& mesh, const Surface& surface, const PatchMetric* metric,
                      std::span<const int> nodes) {
  int refilled = 0;
  int no_ring = 0;
  for (const int ni : nodes) {
    if (ni < 0 || ni >= mesh.n_nodes_allocated() || mesh.is_deleted(NodeH(ni))) continue;
    const NodeH u(ni);
    if (mesh.cls(u).kind != NodeKind::Surface || mesh.is_boundary(u)) continue;
    std::vector<FaceH> star = mesh.faces_around(u);
    std::sort(star.begin(), star.end(), [](FaceH a, FaceH b) { return a.idx < b.idx; });
    refilled += refill_growing(mesh, surface, metric, std::move(star), 2, false, no_ring) ? 1 : 0;
  }
  return refilled;
}

}  // namespace aniquad
