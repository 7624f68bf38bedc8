// recover_uv() / chart_on_cad(): plain-mesh nodes back into their CAD patch's (u,v).
#include "fe_bridge/chart/cad_chart.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "mesher/core/metric.hpp"

namespace aniquad {
namespace {

/// n × n samples of the patch's (u,v) box, corners included.
std::vector<Vec2> sample_grid(const PatchInfo& p, int n) {
  std::vector<Vec2> uv;
  const Vec2 span = p.uv_max - p.uv_min;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) uv.push_back(p.uv_min + Vec2(span.x() * i / (n - 1), span.y() * j / (n - 1)));
  return uv;
}

/// Keeps a (u,v) in the box: wrapped along a periodic direction, clamped otherwise.
Vec2 into_box(const PatchInfo& p, Vec2 uv) {
  const bool periodic[2] = {p.periodic_u, p.periodic_v};
  for (int d = 0; d < 2; ++d) {
    const double lo = p.uv_min[d], hi = p.uv_max[d], period = hi - lo;
    if (periodic[d] && period > 0) {
      uv[d] = lo + std::fmod(uv[d] - lo, period);
      if (uv[d] < lo) uv[d] += period;
    } else {
      uv[d] = std::clamp(uv[d], lo, hi);
    }
  }
  return uv;
}

/// Gauss–Newton on |r(u,v) − x|² for the points `active` (indices into pts / uv), batched:
/// one Surface::evaluate per iteration for all unconverged points.
void gauss_newton(const PatchInfo& p, std::span<const Vec3> pts, std::vector<Vec2>& uv,
                  std::vector<std::size_t> active, int max_iterations) {
  const Vec2 span = p.uv_max - p.uv_min;
  const double step_max = 0.25 * span.maxCoeff();
  const double step_done = 1e-14 * std::max(span.maxCoeff(), 1e-300);
  for (int it = 0; it < max_iterations && !active.empty(); ++it) {
    std::vector<Vec2> q(active.size());
    for (std::size_t k = 0; k < active.size(); ++k) q[k] = uv[active[k]];
    std::vector<Vec3> x(q.size()), ru(q.size()), rv(q.size());
    p.surface->evaluate(q, x, ru, rv);
    std::vector<std::size_t> next;
    for (std::size_t k = 0; k < active.size(); ++k) {
      const Vec3 r = pts[active[k]] - x[k];
      Mat2 JtJ;
      JtJ << ru[k].dot(ru[k]), ru[k].dot(rv[k]), ru[k].dot(rv[k]), rv[k].dot(rv[k]);
      const double det = JtJ.determinant();
      if (!(det > 1e-300)) continue;  // a degenerate point of the chart: keep the last guess
      Vec2 d = JtJ.inverse() * Vec2(ru[k].dot(r), rv[k].dot(r));
      const double dn = d.cwiseAbs().maxCoeff();
      if (dn > step_max) d *= step_max / dn;  // damped far from the solution
      uv[active[k]] = into_box(p, uv[active[k]] + d);
      if (dn > step_done) next.push_back(active[k]);
    }
    active = std::move(next);
  }
}

/// First guesses: the nearest sample of an n × n grid (ties: the first sample).
void nearest_samples(const PatchInfo& p, std::span<const Vec3> pts, const std::vector<std::size_t>& which,
                     int n, std::vector<Vec2>& uv) {
  const std::vector<Vec2> s_uv = sample_grid(p, n);
  std::vector<Vec3> s_xyz(s_uv.size());
  p.surface->evaluate(s_uv, s_xyz, {}, {});
  for (std::size_t i : which) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < s_uv.size(); ++s) {
      const double d = (s_xyz[s] - pts[i]).squaredNorm();
      if (d < best) best = d, uv[i] = s_uv[s];
    }
  }
}

/// Distances |r(uv_i) − x_i| of the points `which`.
std::vector<double> distances(const PatchInfo& p, std::span<const Vec3> pts, const std::vector<Vec2>& uv,
                              const std::vector<std::size_t>& which) {
  std::vector<Vec2> q;
  for (std::size_t i : which) q.push_back(uv[i]);
  std::vector<Vec3> x(q.size());
  p.surface->evaluate(q, x, {}, {});
  std::vector<double> d(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) d[k] = (x[k] - pts[which[k]]).norm();
  return d;
}

}  // namespace

std::vector<Vec2> recover_uv(const PatchInfo& patch, std::span<const Vec3> points,
                             const UvRecoveryOptions& opt) {
  if (!patch.surface) throw std::invalid_argument(fmt::format("patch {} has no surface", patch.tag));
  std::vector<Vec2> uv(points.size(), patch.uv_min);
  std::vector<std::size_t> todo(points.size());
  for (std::size_t i = 0; i < todo.size(); ++i) todo[i] = i;
  // The patch size the tolerance is relative to: the extent of its samples.
  std::vector<Vec2> corners = sample_grid(patch, 5);
  std::vector<Vec3> cx(corners.size());
  patch.surface->evaluate(corners, cx, {}, {});
  Vec3 lo = cx[0], hi = cx[0];
  for (const Vec3& x : cx) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  const double tol = opt.tolerance * std::max((hi - lo).norm(), 1e-300);
  // A coarse grid first; a point it leaves off the surface (a guess in the wrong basin) is
  // tried again from a grid four times finer.
  std::vector<double> d;
  for (int n : {opt.grid, 4 * opt.grid}) {
    nearest_samples(patch, points, todo, std::max(n, 2), uv);
    gauss_newton(patch, points, uv, todo, opt.max_iterations);
    d = distances(patch, points, uv, todo);
    std::vector<std::size_t> miss;
    std::vector<double> miss_d;
    for (std::size_t k = 0; k < todo.size(); ++k)
      if (!(d[k] <= tol)) miss.push_back(todo[k]), miss_d.push_back(d[k]);
    todo = std::move(miss);
    d = std::move(miss_d);
    if (todo.empty()) return uv;
  }
  const Vec3& x = points[todo[0]];
  throw std::invalid_argument(fmt::format(
      "patch {} ({}): node at ({:.6g}, {:.6g}, {:.6g}) is {:.3g} off the surface (tolerance {:.3g}); {} "
      "node(s) off it in all: is this the right geometry?",
      patch.tag, patch.type, x.x(), x.y(), x.z(), d[0], tol, todo.size()));
}

ChartedPatch chart_on_cad(const PatchInfo& patch, std::span<const Vec3> nodes,
                          std::span<const std::vector<std::int64_t>> faces, const NodeMetric3& metric3,
                          bool refuse_folds, const UvRecoveryOptions& opt) {
  std::vector<std::int64_t> globals;
  for (const auto& f : faces) globals.insert(globals.end(), f.begin(), f.end());
  std::sort(globals.begin(), globals.end());
  globals.erase(std::unique(globals.begin(), globals.end()), globals.end());
  std::vector<Vec3> pts;
  for (std::int64_t g : globals) pts.push_back(nodes[static_cast<std::size_t>(g)]);
  const std::vector<Vec2> uv = recover_uv(patch, pts, opt);
  auto uv_of = [&](std::int64_t g) {
    return uv[static_cast<std::size_t>(std::lower_bound(globals.begin(), globals.end(), g) -
                                       globals.begin())];
  };
  // Each face's copy of a node: shifted by whole periods towards the face's node farthest
  // from the seam, so no face straddles it. A copy is keyed by (node, shift u, shift v).
  const bool periodic[2] = {patch.periodic_u, patch.periodic_v};
  std::map<std::tuple<std::int64_t, int, int>, int> copy_id;
  std::vector<std::tuple<std::int64_t, int, int>> copies;
  std::vector<std::vector<int>> local_faces;
  for (const auto& f : faces) {
    std::vector<std::array<int, 2>> shift(f.size(), {0, 0});
    for (int d = 0; d < 2; ++d) {
      const double lo = patch.uv_min[d], hi = patch.uv_max[d], period = hi - lo;
      if (!periodic[d] || !(period > 0)) continue;
      std::size_t ref = 0;
      double ref_margin = -1.0;
      for (std::size_t k = 0; k < f.size(); ++k) {
        const double u = uv_of(f[k])[d];
        const double margin = std::min(u - lo, hi - u);
        if (margin > ref_margin) ref_margin = margin, ref = k;
      }
      const double u_ref = uv_of(f[ref])[d];
      for (std::size_t k = 0; k < f.size(); ++k)
        shift[k][static_cast<std::size_t>(d)] =
            static_cast<int>(std::lround((u_ref - uv_of(f[k])[d]) / period));
    }
    std::vector<int> lf;
    for (std::size_t k = 0; k < f.size(); ++k) {
      const auto key = std::make_tuple(f[k], shift[k][0], shift[k][1]);
      auto [it, is_new] = copy_id.emplace(key, static_cast<int>(copies.size()));
      if (is_new) copies.push_back(key);
      lf.push_back(it->second);
    }
    local_faces.push_back(std::move(lf));
  }
  // Local numbering in (node, shift) order, so the result does not depend on the face order.
  std::vector<int> old2new(copies.size());
  {
    std::size_t i = 0;
    for (auto& [key, id] : copy_id) old2new[static_cast<std::size_t>(id)] = static_cast<int>(i++);
  }
  std::vector<NodeData> nd(copies.size());
  std::vector<std::int64_t> l2g(copies.size());
  std::vector<Vec2> q(copies.size());
  for (std::size_t c = 0; c < copies.size(); ++c) {
    const auto [g, su, sv] = copies[c];
    const auto i = static_cast<std::size_t>(old2new[c]);
    l2g[i] = g;
    q[i] = uv_of(g) +
           Vec2(su * (patch.uv_max.x() - patch.uv_min.x()), sv * (patch.uv_max.y() - patch.uv_min.y()));
  }
  std::vector<Vec3> x(q.size()), ru(q.size()), rv(q.size());
  patch.surface->evaluate(q, x, ru, rv);
  for (std::size_t i = 0; i < nd.size(); ++i) {
    const Vec3& p = nodes[static_cast<std::size_t>(l2g[i])];
    nd[i].uv = q[i];
    nd[i].xyz = p;  // the node stays where it is (within the tolerance of r(u,v))
    nd[i].M = metric::surface_metric(metric3(l2g[i], p), ru[i], rv[i]);
  }
  std::vector<std::vector<NodeH>> lf;
  for (const auto& f : local_faces) {
    std::vector<NodeH> v;
    for (int c : f) v.emplace_back(old2new[static_cast<std::size_t>(c)]);
    lf.push_back(std::move(v));
  }
  return make_charted_patch(patch.tag, std::move(nd), std::move(lf), std::move(l2g), refuse_folds);
}

}  // namespace aniquad
