#include "fe_bridge/transfer/prior_domain.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "fe_bridge/chart/planar.hpp"
#include "mesher/gmsh/occ_builder.hpp"

namespace aniquad {
namespace {

/// Directed boundary edges of the cells chained into closed loops of node ids.
std::vector<std::vector<std::int64_t>> boundary_loops(const FeMesh& m) {
  std::map<std::pair<std::int64_t, std::int64_t>, int> directed;
  for (std::size_t c = 0; c < m.n_cells(); ++c) {
    const auto b = static_cast<std::size_t>(m.cell_offsets[c]);
    const int k = m.cell_size(c);
    for (int i = 0; i < k; ++i)
      ++directed[{m.cell_nodes[b + static_cast<std::size_t>(i)],
                  m.cell_nodes[b + static_cast<std::size_t>((i + 1) % k)]}];
  }
  std::map<std::int64_t, std::int64_t> next;
  for (const auto& [e, n] : directed) {
    if (n > 1)
      throw std::invalid_argument("prior mesh: edge " + std::to_string(e.first) + "-" +
                                  std::to_string(e.second) + " is used twice in the same direction");
    if (directed.count({e.second, e.first}) != 0) continue;
    if (!next.emplace(e.first, e.second).second)
      throw std::invalid_argument("prior mesh: node " + std::to_string(e.first) +
                                  " is non-manifold on the boundary");
  }
  if (next.empty()) throw std::invalid_argument("prior mesh has no boundary");
  std::vector<std::vector<std::int64_t>> loops;
  std::map<std::int64_t, bool> used;
  for (const auto& [start, unused] : next) {
    (void)unused;
    if (used[start]) continue;
    std::vector<std::int64_t> loop;
    for (std::int64_t n = start; !used[n]; n = next.at(n)) {
      used[n] = true;
      loop.push_back(n);
      if (next.count(n) == 0)
        throw std::invalid_argument("prior mesh: open boundary at node " + std::to_string(n));
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

double loop_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& q = p[(i + 1) % p.size()];
    a += p[i].x() * q.y() - p[i].y() * q.x();
  }
  return 0.5 * a;
}

}  // namespace

CadModel prior_domain(const FeMesh& prior, const PriorDomainOptions& opt) {
  const PlanarChart chart = fit_plane(prior.nodes);
  if (!chart.is_planar(1e-6))
    throw std::invalid_argument("prior mesh is not planar (off its plane by " +
                                std::to_string(chart.max_deviation) + "): give --geometry");
  const auto loops = boundary_loops(prior);
  OccBuilder occ("prior mesh boundary");
  std::map<std::int64_t, int> point_of;
  auto point = [&](std::int64_t n) {
    auto it = point_of.find(n);
    if (it != point_of.end()) return it->second;
    const int t = occ.point(prior.nodes[static_cast<std::size_t>(n)]);
    point_of.emplace(n, t);
    return t;
  };
  const double cos_corner = std::cos(opt.corner_angle_deg * std::numbers::pi / 180.0);
  std::vector<std::pair<double, int>> loop_tags;  // |area|, curve loop tag
  for (const auto& loop : loops) {
    const std::size_t n = loop.size();
    std::vector<Vec2> uv(n);
    for (std::size_t i = 0; i < n; ++i) uv[i] = chart.to_uv(prior.nodes[static_cast<std::size_t>(loop[i])]);
    std::vector<std::size_t> corners;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = (uv[i] - uv[(i + n - 1) % n]).normalized();
      const Vec2 b = (uv[(i + 1) % n] - uv[i]).normalized();
      if (a.dot(b) < cos_corner) corners.push_back(i);
    }
    if (corners.size() < 2) corners = {0, n / 3, 2 * n / 3};  // a smooth closed loop: three pieces
    std::vector<int> curves;
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const std::size_t i0 = corners[k];
      const std::size_t i1 = corners[(k + 1) % corners.size()];
      const std::size_t len = (i1 + n - i0) % n == 0 ? n : (i1 + n - i0) % n;
      const Vec2 chord = uv[i1] - uv[i0];
      double dev = 0.0;
      for (std::size_t j = 1; j < len; ++j) {
        const Vec2 d = uv[(i0 + j) % n] - uv[i0];
        dev = std::max(dev, std::abs(chord.x() * d.y() - chord.y() * d.x()) / std::max(chord.norm(), 1e-300));
      }
      if (dev <= opt.straight_tol * std::max(chord.norm(), chart.extent)) {
        curves.push_back(occ.line(point(loop[i0]), point(loop[i1])));
      } else {
        for (std::size_t j = 0; j < len; ++j)
          curves.push_back(occ.line(point(loop[(i0 + j) % n]), point(loop[(i0 + j + 1) % n])));
      }
    }
    loop_tags.emplace_back(std::abs(loop_area(uv)), occ.curve_loop(curves));
  }
  std::stable_sort(loop_tags.begin(), loop_tags.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<int> tags;
  for (const auto& [a, t] : loop_tags) tags.push_back(t);
  occ.plane_surface(tags);
  return occ.finish();
}

}  // namespace aniquad
