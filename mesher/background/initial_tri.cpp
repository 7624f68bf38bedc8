#include "mesher/background/initial_tri.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mesher/core/sloan.hpp"

namespace aniquad::bg {
namespace {

/// > 0 when d lies inside the circumcircle of the CCW triangle (a,b,c).
double incircle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double adx = a.x() - d.x(), ady = a.y() - d.y();
  const double bdx = b.x() - d.x(), bdy = b.y() - d.y();
  const double cdx = c.x() - d.x(), cdy = c.y() - d.y();
  return (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) -
         (bdx * bdx + bdy * bdy) * (adx * cdy - cdx * ady) +
         (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
}

std::uint64_t key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

struct Builder {
  TriStore& s;
  const std::string& what;
  std::vector<int> stack;

  /// Lawson: restore the Delaunay property around the new vertex m; stack holds 3·t + (local
  /// index of m) of the triangles to check.
  void legalise(int m) {
    while (!stack.empty()) {
      const int e = stack.back();
      stack.pop_back();
      const int t = e / 3, k = e % 3;
      if (s.tdead[t] || s.tv[t][k] != m) continue;
      const int nb = s.tn[t][k];
      if (nb < 0) continue;
      const auto& v = s.tv[t];
      const int d = s.tv[nb / 3][nb % 3];
      const double scale = (s.p[v[1]] - s.p[v[0]]).squaredNorm() + (s.p[v[2]] - s.p[v[0]]).squaredNorm();
      if (incircle(s.p[v[0]], s.p[v[1]], s.p[v[2]], s.p[d]) <= 1e-12 * scale * scale) continue;
      if (!s.can_swap(t, k)) continue;
      const int t2 = nb / 3;
      s.swap(t, k);  // t = (m, b, d), t2 = (d, c, m)
      stack.push_back(3 * t + 0);
      stack.push_back(3 * t2 + 2);
    }
  }

  int locate(const Vec2& q, int t) const {
    for (long step = 0; step < 4L * static_cast<long>(s.tv.size()) + 16; ++step) {
      bool moved = false;
      for (int r = 0; r < 3 && !moved; ++r) {
        const int k = (r + static_cast<int>(step)) % 3;
        const int a = s.tv[t][nx3(k)], b = s.tv[t][pv3(k)];
        if (orient(s.p[a], s.p[b], q) < 0.0 && s.tn[t][k] >= 0) {
          t = s.tn[t][k] / 3;
          moved = true;
        }
      }
      if (!moved) return t;
    }
    // The walk can circle among near-degenerate triangles (long runs of collinear boundary
    // nodes): then the triangle whose smallest signed edge area towards q is the largest.
    int best = -1;
    double best_min = -1e300;
    for (int u = 0; u < static_cast<int>(s.tv.size()); ++u) {
      if (s.tdead[static_cast<std::size_t>(u)]) continue;
      double worst = 1e300;
      for (int k = 0; k < 3; ++k)
        worst = std::min(worst, orient(s.p[s.tv[u][nx3(k)]], s.p[s.tv[u][pv3(k)]], q));
      if (worst > best_min) best_min = worst, best = u;
    }
    if (best < 0) throw std::runtime_error(what + ": point location found no triangle");
    return best;
  }

  void insert(int m, int& hint) {
    const Vec2& q = s.p[m];
    const int t = locate(q, hint);
    const auto v = s.tv[t];
    for (int a : v)
      if ((s.p[a] - q).squaredNorm() == 0.0)
        throw std::runtime_error(what + ": boundary nodes " + std::to_string(a) + " and " +
                                 std::to_string(m) + " coincide in (u,v) at (" + std::to_string(q.x()) +
                                 ", " + std::to_string(q.y()) + ")");
    const double area = orient(s.p[v[0]], s.p[v[1]], s.p[v[2]]);
    for (int k = 0; k < 3; ++k) {
      if (orient(s.p[v[nx3(k)]], s.p[v[pv3(k)]], q) > 1e-12 * area) continue;
      // On edge k: 2 → 4.
      s.split(t, k, m);
      hint = t;
      // Every triangle around m is checked.
      s.ball(m);
      stack.assign(s.ball_buf.begin(), s.ball_buf.end());
      legalise(m);
      return;
    }
    // Strictly inside: 1 → 3.
    const int a = v[0], b = v[1], c = v[2];
    const int o_bc = s.tn[t][0], o_ca = s.tn[t][1], o_ab = s.tn[t][2];
    const int t1 = s.new_tri(b, c, m);
    const int t2 = s.new_tri(c, a, m);
    s.tv[t] = {a, b, m};
    s.link(3 * t + 0, 3 * t1 + 1);
    s.link(3 * t + 1, 3 * t2 + 0);
    s.link(3 * t + 2, o_ab);
    s.link(3 * t1 + 0, 3 * t2 + 1);
    s.link(3 * t1 + 2, o_bc);
    s.link(3 * t2 + 2, o_ca);
    s.vtri[a] = s.vtri[b] = s.vtri[m] = t;
    s.vtri[c] = t1;
    hint = t;
    stack = {3 * t + 2, 3 * t1 + 2, 3 * t2 + 2};
    legalise(m);
  }

  /// Makes a–b an edge by swapping the edges crossing the segment.
  void recover(int a, int b) {
    const Vec2 A = s.p[a], B = s.p[b];
    auto side = [&](int v) { return orient(A, B, s.p[v]); };
    std::vector<std::pair<int, int>> crossing;  // (right of a→b, left of a→b)
    s.ball(a);
    int t = -1, k = -1;
    for (int e : s.ball_buf) {
      const int T = e / 3, li = e % 3;
      const int u = s.tv[T][nx3(li)], w = s.tv[T][pv3(li)];
      if (side(u) == 0.0 && (s.p[u] - A).dot(B - A) > 0.0)
        throw std::runtime_error(what + ": boundary segment " + std::to_string(a) + "-" + std::to_string(b) +
                                 " passes through node " + std::to_string(u));
      if (side(u) < 0.0 && side(w) > 0.0) {
        t = T;
        k = li;
        break;
      }
    }
    if (t < 0)
      throw std::runtime_error(what + ": cannot start recovering boundary segment " + std::to_string(a) +
                               "-" + std::to_string(b));
    int r = s.tv[t][nx3(k)], l = s.tv[t][pv3(k)];
    for (;;) {
      crossing.emplace_back(r, l);
      const int nb = s.tn[t][k];
      t = nb / 3;
      const int v = s.tv[t][nb % 3];
      if (v == b) break;
      const double sv = side(v);
      if (sv == 0.0)
        throw std::runtime_error(what + ": boundary segment " + std::to_string(a) + "-" + std::to_string(b) +
                                 " passes through node " + std::to_string(v));
      if (sv > 0.0)
        l = v;
      else
        r = v;
      // The exit edge (r, l) is the one opposite the third vertex of t.
      for (int q = 0; q < 3; ++q)
        if (s.tv[t][q] != r && s.tv[t][q] != l) k = q;
    }
    // Sloan's queue (mesher/core/sloan.hpp) on the TriStore: an edge by its two nodes.
    struct StoreTri {
      TriStore& s;
      int a, b;
      const decltype(side)& side_of;
      bool locked(const std::pair<int, int>&) const { return false; }
      bool alive(const std::pair<int, int>& e) const { return s.find_edge(e.first, e.second) >= 0; }
      bool can_swap(const std::pair<int, int>& e) const {
        const int h = s.find_edge(e.first, e.second);
        return s.can_swap(h / 3, h % 3);
      }
      std::optional<std::pair<int, int>> swap(const std::pair<int, int>& e) {
        const int h = s.find_edge(e.first, e.second);
        const int T = h / 3;
        s.swap(T, h % 3);
        const int x = s.tv[T][0], y = s.tv[T][2];  // the new edge x–y (edge 1 of T)
        const double sx = side_of(x), sy = side_of(y);
        const bool crosses = (sx < 0.0 && sy > 0.0) || (sx > 0.0 && sy < 0.0);
        if (crosses && x != a && x != b && y != a && y != b)
          return std::pair{sx < 0.0 ? x : y, sx < 0.0 ? y : x};
        return std::nullopt;
      }
    } tri{s, a, b, side};
    const std::size_t max_pops = 1000 * crossing.size() + 1000;
    if (sloan_queue(tri, crossing, max_pops) == SloanEnd::Limit)
      throw std::runtime_error(what + ": boundary segment " + std::to_string(a) + "-" + std::to_string(b) +
                               " could not be recovered");
  }
};

}  // namespace

void triangulate_loops(TriStore& s, const std::vector<std::vector<int>>& loops, const std::string& what) {
  const int nb = static_cast<int>(s.p.size());
  if (nb < 3) throw std::runtime_error(what + ": " + std::to_string(nb) + " boundary nodes (3 at least)");
  Vec2 lo = s.p[0], hi = s.p[0];
  for (const Vec2& q : s.p) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vec2 c = 0.5 * (lo + hi);
  const double r = std::max(1e-300, (hi - lo).maxCoeff());
  const Classification none{};
  const int s0 = s.add_vertex(c + r * Vec2(-30.0, -30.0), Mat2::Identity(), Vec3::Zero(), none, true);
  const int s1 = s.add_vertex(c + r * Vec2(30.0, -30.0), Mat2::Identity(), Vec3::Zero(), none, true);
  const int s2 = s.add_vertex(c + r * Vec2(0.0, 30.0), Mat2::Identity(), Vec3::Zero(), none, true);
  int hint = s.new_tri(s0, s1, s2);
  s.vtri[s0] = s.vtri[s1] = s.vtri[s2] = hint;
  Builder b{s, what, {}};
  for (int m = 0; m < nb; ++m) b.insert(m, hint);
  std::vector<std::uint64_t> constrained;
  for (const auto& loop : loops)
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const int a = loop[k], bb = loop[(k + 1) % loop.size()];
      if (s.find_edge(a, bb) < 0 && s.find_edge(bb, a) < 0) b.recover(a, bb);
      constrained.push_back(key(a, bb));
    }
  std::sort(constrained.begin(), constrained.end());
  auto is_constrained = [&](int u, int w) {
    return std::binary_search(constrained.begin(), constrained.end(), key(u, w));
  };
  // Flood from the triangle on the left of every boundary segment, never across one.
  std::vector<std::uint8_t> inside(s.tv.size(), 0);
  std::vector<int> todo;
  for (const auto& loop : loops)
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const int h = s.find_edge(loop[k], loop[(k + 1) % loop.size()]);
      if (h < 0)
        throw std::runtime_error(what + ": boundary segment " + std::to_string(loop[k]) +
                                 " was not recovered");
      if (!inside[h / 3]) {
        inside[h / 3] = 1;
        todo.push_back(h / 3);
      }
    }
  while (!todo.empty()) {
    const int t = todo.back();
    todo.pop_back();
    for (int k = 0; k < 3; ++k) {
      const int nbh = s.tn[t][k];
      if (nbh < 0 || inside[nbh / 3] || is_constrained(s.tv[t][nx3(k)], s.tv[t][pv3(k)])) continue;
      inside[nbh / 3] = 1;
      todo.push_back(nbh / 3);
    }
  }
  for (int t = 0; t < static_cast<int>(s.tv.size()); ++t) {
    if (s.tdead[t]) continue;
    if (!inside[t]) {
      s.kill_tri(t);
      continue;
    }
    for (int v : s.tv[t])
      if (v >= nb)
        throw std::runtime_error(
            what + ": the boundary loops do not enclose a region (outer loop not counter-clockwise?)");
  }
  for (int t = 0; t < static_cast<int>(s.tv.size()); ++t) {
    if (s.tdead[t]) continue;
    for (int k = 0; k < 3; ++k) {
      const int nbh = s.tn[t][k];
      if (nbh >= 0 && (s.tdead[nbh / 3] || is_constrained(s.tv[t][nx3(k)], s.tv[t][pv3(k)]))) s.tn[t][k] = -1;
    }
    for (int v : s.tv[t]) s.vtri[v] = t;
  }
  s.vdead[s0] = s.vdead[s1] = s.vdead[s2] = 1;
  s.vtri[s0] = s.vtri[s1] = s.vtri[s2] = -1;
}

}  // namespace aniquad::bg
