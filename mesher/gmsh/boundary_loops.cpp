#include "mesher/gmsh/boundary_loops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesher/gmsh/detail.hpp"

namespace aniquad::gmsh_detail {
namespace {

constexpr int kSamples = 17;  // per curve: enough for the sign of the loop area

/// One use of a curve with its (u,v) polyline sampled from t_min to t_max.
struct Piece {
  CurveUse use;
  std::vector<Vec2> uv;
};

/// Makes a polyline continuous across the period, starting from its middle sample (an end
/// point of a closed curve may come back on either side of the seam).
void unwrap(std::vector<Vec2>& uv, const Vec2& period) {
  const std::size_t mid = uv.size() / 2;
  auto fix = [&](std::size_t k, std::size_t ref) {
    for (int d = 0; d < 2; ++d) {
      if (period[d] <= 0.0) continue;
      const double jump = uv[k][d] - uv[ref][d];
      uv[k][d] -= period[d] * std::round(jump / period[d]);
    }
  };
  for (std::size_t k = mid + 1; k < uv.size(); ++k) fix(k, k - 1);
  for (std::size_t k = mid; k-- > 0;) fix(k, k + 1);
}

Piece sample_piece(const PatchInfo& patch, GmshCurve& curve, bool is_seam, int gmsh_which, const Vec2& period,
                   CurveOnPatch& info) {
  const auto [t0, t1] = curve.range();
  std::vector<double> ts(kSamples);
  for (int k = 0; k < kSamples; ++k) ts[static_cast<std::size_t>(k)] = t0 + (t1 - t0) * k / (kSamples - 1);
  Piece p;
  p.uv = curve.raw_uv(patch.tag, ts, gmsh_which);
  const Vec2 raw_start = p.uv.front(), raw_end = p.uv.back();
  unwrap(p.uv, period);
  if (!is_seam) {
    info.start_shift = p.uv.front() - raw_start;
    info.end_shift = p.uv.back() - raw_end;
  }
  p.use.curve = curve.tag();
  p.use.forward = true;
  p.use.which = is_seam ? ((gmsh_which != 0) != info.swap_which ? 1 : 0) : 0;
  return p;
}

/// Gmsh's which = 0 should be the u_min (v_min) side of a seam; find out whether it is.
bool seam_swapped(GmshCurve& curve, const PatchInfo& patch) {
  const auto [t0, t1] = curve.range();
  const double tm = 0.5 * (t0 + t1);
  const Vec2 a = curve.raw_uv(patch.tag, {tm}, 0)[0];
  const Vec2 b = curve.raw_uv(patch.tag, {tm}, 1)[0];
  const int d = std::abs(a.x() - b.x()) >= std::abs(a.y() - b.y()) ? 0 : 1;
  return a[d] > b[d];
}

double signed_area(const std::vector<Vec2>& poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

struct Loop {
  std::vector<CurveUse> uses;
  std::vector<Vec2> poly;
};

/// Greedy chaining by (u,v) end points; ties break on the piece index.
std::vector<Loop> chain(std::vector<Piece>& pieces, double tol, const std::string& ctx) {
  std::vector<bool> used(pieces.size(), false);
  std::vector<Loop> loops;
  for (std::size_t first = 0; first < pieces.size(); ++first) {
    if (used[first]) continue;
    Loop loop;
    used[first] = true;
    loop.uses.push_back(pieces[first].use);
    loop.poly.assign(pieces[first].uv.begin(), pieces[first].uv.end() - 1);
    const Vec2 start = pieces[first].uv.front();
    Vec2 end = pieces[first].uv.back();
    while ((end - start).norm() > tol) {
      std::size_t best = pieces.size();
      bool best_forward = true;
      double best_d = tol;
      for (std::size_t j = 0; j < pieces.size(); ++j) {
        if (used[j]) continue;
        const double df = (pieces[j].uv.front() - end).norm();
        const double db = (pieces[j].uv.back() - end).norm();
        if (df <= best_d) best = j, best_forward = true, best_d = df;
        if (db < best_d) best = j, best_forward = false, best_d = db;
      }
      if (best == pieces.size())
        throw GmshError(ctx + ": boundary curves do not close in (u,v) at (" + std::to_string(end.x()) +
                        ", " + std::to_string(end.y()) + ")");
      used[best] = true;
      Piece& p = pieces[best];
      if (!best_forward) std::reverse(p.uv.begin(), p.uv.end());
      p.use.forward = best_forward;
      loop.uses.push_back(p.use);
      loop.poly.insert(loop.poly.end(), p.uv.begin(), p.uv.end() - 1);
      end = p.uv.back();
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace

std::vector<std::vector<CurveUse>> derive_loops(const ModelHandle& model, const PatchInfo& patch,
                                                const std::map<int, std::shared_ptr<GmshCurve>>& curves) {
  const std::string ctx = model.source() + ": surface " + entity(2, patch.tag);
  gmsh::vectorpair boundary;
  model.make_current();
  guarded(ctx + ": getBoundary", [&] {
    gmsh::model::getBoundary({{2, patch.tag}}, boundary, false, true, false);
  });
  std::map<int, int> n_uses;
  for (const auto& [dim, tag] : boundary) ++n_uses[std::abs(tag)];
  const Vec2 extent = patch.uv_max - patch.uv_min;
  const Vec2 period(patch.periodic_u ? extent.x() : 0.0, patch.periodic_v ? extent.y() : 0.0);

  std::vector<Piece> pieces;
  std::map<int, int> seen;
  for (const auto& [dim, signed_tag] : boundary) {
    const int c = std::abs(signed_tag);
    const auto it = curves.find(c);
    if (it == curves.end())
      throw GmshError(ctx + ": boundary curve " + entity(1, c) + " is not in the model");
    GmshCurve& curve = *it->second;
    const bool is_seam = n_uses[c] == 2;
    CurveOnPatch info;
    info.is_seam = is_seam;
    if (is_seam) info.swap_which = seam_swapped(curve, patch);
    const int gmsh_which = is_seam ? seen[c]++ : 0;
    pieces.push_back(sample_piece(patch, curve, is_seam, gmsh_which, period, info));
    curve.set_on_patch(patch.tag, info);
  }
  if (pieces.empty()) throw GmshError(ctx + ": has no boundary curve");

  const double tol = 1e-6 * std::max({extent.norm(), 1e-12});
  std::vector<Loop> loops = chain(pieces, tol, ctx);
  std::vector<double> area(loops.size());
  for (std::size_t l = 0; l < loops.size(); ++l) area[l] = signed_area(loops[l].poly);
  // The outer loop encloses the largest area; ties break on the loop order (curve order).
  std::size_t outer = 0;
  for (std::size_t l = 1; l < loops.size(); ++l)
    if (std::abs(area[l]) > std::abs(area[outer])) outer = l;
  std::vector<std::vector<CurveUse>> out;
  auto emit = [&](std::size_t l, bool want_ccw) {
    std::vector<CurveUse> uses = loops[l].uses;
    if ((area[l] > 0.0) != want_ccw) {
      std::reverse(uses.begin(), uses.end());
      for (auto& u : uses) u.forward = !u.forward;
    }
    out.push_back(std::move(uses));
  };
  emit(outer, true);
  for (std::size_t l = 0; l < loops.size(); ++l)
    if (l != outer) emit(l, false);
  return out;
}

}  // namespace aniquad::gmsh_detail
