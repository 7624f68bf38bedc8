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
  GmshCurve* curve = nullptr;
  CurveOnPatch info;     ///< set on the curve once the loops are chained
  Vec3 x_front, x_back;  ///< 3D ends of uv.front(), uv.back()

  void reverse() {
    std::reverse(uv.begin(), uv.end());
    std::swap(x_front, x_back);
    use.forward = !use.forward;
  }
  /// Moves the (u,v) end at the loop's front (back) by d, recorded as the shift of that end of
  /// the curve (t_min when the use runs forward).
  void snap(bool front, const Vec2& d) {
    (front ? uv.front() : uv.back()) += d;
    (front == use.forward ? info.start_shift : info.end_shift) += d;
  }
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
                   const CurveOnPatch& seam_info) {
  const auto [t0, t1] = curve.range();
  std::vector<double> ts(kSamples);
  for (int k = 0; k < kSamples; ++k) ts[static_cast<std::size_t>(k)] = t0 + (t1 - t0) * k / (kSamples - 1);
  Piece p;
  p.curve = &curve;
  p.info = seam_info;
  CurveOnPatch& info = p.info;
  p.uv = curve.raw_uv(patch.tag, ts, gmsh_which);
  const Vec2 raw_start = p.uv.front(), raw_end = p.uv.back();
  unwrap(p.uv, period);
  if (!is_seam) {
    info.start_shift = p.uv.front() - raw_start;
    info.end_shift = p.uv.back() - raw_end;
  }
  p.use.curve = curve.tag();
  p.use.forward = true;
  const std::vector<double> ends{t0, t1};
  Vec3 x[2];
  curve.evaluate(ends, x, {});
  p.x_front = x[0];
  p.x_back = x[1];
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
  std::vector<std::size_t> pieces;
};

/// d reduced to the period in each periodic coordinate (period 0: not periodic).
Vec2 wrapped(Vec2 d, const Vec2& period) {
  for (int k = 0; k < 2; ++k)
    if (period[k] > 0.0) d[k] -= period[k] * std::round(d[k] / period[k]);
  return d;
}

/// Whether the straight (u,v) segment from a to b stays within tol of x on the surface.
bool collapsed_side(const Surface& s, const Vec2& a, const Vec2& b, const Vec3& x, double tol) {
  constexpr int n = 7;
  std::vector<Vec2> uv(n);
  for (int k = 0; k < n; ++k) uv[static_cast<std::size_t>(k)] = a + (b - a) * (k + 1.0) / (n + 1.0);
  std::vector<Vec3> xyz(n);
  s.evaluate(uv, xyz, {}, {});
  return std::all_of(xyz.begin(), xyz.end(), [&](const Vec3& y) { return (y - x).norm() <= tol; });
}

/// Greedy chaining by (u,v) end points; ties break on the piece index. Where no piece starts
/// or ends at the loop's end, one (not a seam) that does so a whole period away is moved by
/// that period (Gmsh gives such curves of periodic patches: OCC's Pump_Nut.brep, Top.brep,
/// Motor-c.brep). Where nothing continues it, a collapsed side without a curve becomes a pole
/// piece (derive_loops).
std::vector<Loop> chain(std::vector<Piece>& pieces, double tol, const Vec2& period, double gap3d,
                        const Surface& surface, int patch_tag, int& next_tag, std::vector<PoleSide>& poles,
                        const std::string& ctx) {
  std::vector<bool> used(pieces.size(), false);
  // A collapsed side from the loop's end to `to` (3D point x) as a piece of its own.
  auto add_pole = [&](const Vec2& from, const Vec2& to, const Vec3& x) {
    Piece p;
    p.use.curve = next_tag;
    p.use.forward = true;
    p.uv = {from, to};
    p.x_front = p.x_back = x;
    poles.push_back({next_tag++, patch_tag, from, to, x});
    pieces.push_back(std::move(p));
    used.push_back(false);
    return pieces.size() - 1;
  };
  std::vector<Loop> loops;
  // Moves piece p by the whole periods that bring its end (front or back) nearest to `to`.
  auto move_by_periods = [&](Piece& p, bool front, const Vec2& to) {
    const Vec2 off = to - (front ? p.uv.front() : p.uv.back());
    const Vec2 shift = off - wrapped(off, period);
    if (shift == Vec2::Zero()) return;
    for (Vec2& q : p.uv) q += shift;
    p.info.shift += shift;
  };
  for (std::size_t first = 0; first < pieces.size(); ++first) {
    if (used[first]) continue;
    Loop loop;
    used[first] = true;
    loop.uses.push_back(pieces[first].use);
    loop.pieces.push_back(first);
    loop.poly.assign(pieces[first].uv.begin(), pieces[first].uv.end() - 1);
    const Vec2 start = pieces[first].uv.front();
    Vec2 end = pieces[first].uv.back();
    std::size_t last = first;
    while ((end - start).norm() > tol) {
      std::size_t best = pieces.size();
      bool best_forward = true;
      double best_d = tol;
      auto consider = [&](std::size_t j, double df, double db) {
        if (df <= best_d) best = j, best_forward = true, best_d = df;
        if (db < best_d) best = j, best_forward = false, best_d = db;
      };
      // 1. (u,v) ends that meet.
      for (std::size_t j = 0; j < pieces.size(); ++j)
        if (!used[j]) consider(j, (pieces[j].uv.front() - end).norm(), (pieces[j].uv.back() - end).norm());
      // 2. Ends a whole period apart (not a seam's): the piece moves by it.
      if (best == pieces.size() && period.maxCoeff() > 0.0) {
        for (std::size_t j = 0; j < pieces.size(); ++j)
          if (!used[j] && !pieces[j].info.is_seam)
            consider(j, wrapped(pieces[j].uv.front() - end, period).norm(),
                     wrapped(pieces[j].uv.back() - end, period).norm());
        if (best < pieces.size()) move_by_periods(pieces[best], best_forward, end);
      }
      // 3. 3D ends within the model's tolerance (not a seam's): the piece's (u,v) end is
      //    snapped onto the loop's end. The loop's own start competes: it may close here.
      if (best == pieces.size()) {
        const Vec3& x_end = pieces[last].x_back;
        const double d_close = (pieces[first].x_front - x_end).norm();
        const bool can_close = d_close <= gap3d;
        best_d = std::min(gap3d, d_close);
        for (std::size_t j = 0; j < pieces.size(); ++j)
          if (!used[j] && !pieces[j].info.is_seam)
            consider(j, (pieces[j].x_front - x_end).norm(), (pieces[j].x_back - x_end).norm());
        if (best < pieces.size()) {
          move_by_periods(pieces[best], best_forward, end);
          Piece& p = pieces[best];
          p.snap(best_forward, end - (best_forward ? p.uv.front() : p.uv.back()));
        } else if (can_close && !pieces[last].info.is_seam) {
          pieces[last].snap(false, start - end);
          end = start;
          break;
        }
      }
      // 4. A collapsed side without a curve: the surface stays at the loop end's 3D point
      //    along the straight (u,v) segment to an end of another piece (or the loop's start).
      if (best == pieces.size()) {
        const Vec3& x_end = pieces[last].x_back;
        double best_uv = std::numeric_limits<double>::infinity();
        Vec2 to = end;
        bool to_start = false;
        auto try_end = [&](std::size_t j, bool front, const Vec2& uv, const Vec3& x) {
          const double d = (uv - end).norm();
          if (!((x - x_end).norm() <= gap3d) || !(d < best_uv) ||
              !collapsed_side(surface, end, uv, x_end, gap3d))
            return;
          best_uv = d, to = uv, best = j, best_forward = front, to_start = j == pieces.size();
        };
        const std::size_t n_pieces = pieces.size();
        for (std::size_t j = 0; j < n_pieces; ++j)
          if (!used[j]) {
            try_end(j, true, pieces[j].uv.front(), pieces[j].x_front);
            try_end(j, false, pieces[j].uv.back(), pieces[j].x_back);
          }
        try_end(n_pieces, true, start, pieces[first].x_front);
        if (best < n_pieces || to_start) {
          const std::size_t next = best, k = add_pole(end, to, x_end);
          loop.uses.push_back(pieces[k].use);
          loop.pieces.push_back(k);
          loop.poly.push_back(end);
          used[k] = true;
          end = to;
          last = k;
          if (to_start) break;
          best = next;
        }
      }
      if (best == pieces.size())
        throw GmshError(ctx + ": boundary curves do not close in (u,v) at (" + std::to_string(end.x()) +
                        ", " + std::to_string(end.y()) + ")");
      used[best] = true;
      Piece& p = pieces[best];
      if (!best_forward) p.reverse();
      loop.uses.push_back(p.use);
      loop.pieces.push_back(best);
      loop.poly.insert(loop.poly.end(), p.uv.begin(), p.uv.end() - 1);
      end = p.uv.back();
      last = best;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace

std::vector<std::vector<CurveUse>> derive_loops(const ModelHandle& model, const PatchInfo& patch,
                                                const std::map<int, std::shared_ptr<GmshCurve>>& curves,
                                                double gap3d, int& next_tag, std::vector<PoleSide>& poles) {
  const std::string ctx = model.source() + ": surface " + entity(2, patch.tag);
  gmsh::vectorpair boundary;
  model.make_current();
  guarded(ctx + ": getBoundary", [&] {
    gmsh::model::getBoundary({{2, patch.tag}}, boundary, false, true, false);
  });
  std::map<int, int> n_uses;
  for (const auto& [dim, tag] : boundary) ++n_uses[std::abs(tag)];
  const Vec2 period = patch.period;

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
  }
  if (pieces.empty()) throw GmshError(ctx + ": has no boundary curve");

  const double tol = loop_closure_tolerance(patch);
  const std::size_t first_pole = poles.size();
  std::vector<Loop> loops =
      chain(pieces, tol, period, gap3d, *patch.surface, patch.tag, next_tag, poles, ctx);
  // A loop chained from a curve given one period off lies off the patch's (u,v) box: move it
  // back by whole periods (not a loop with a seam, which spans the period).
  for (Loop& l : loops) {
    if (std::any_of(l.pieces.begin(), l.pieces.end(), [&](std::size_t j) { return pieces[j].info.is_seam; }))
      continue;
    Vec2 lo = l.poly.front(), hi = l.poly.front();
    for (const Vec2& q : l.poly) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    const Vec2 off = 0.5 * (patch.uv_min + patch.uv_max) - 0.5 * (lo + hi);
    const Vec2 shift = off - wrapped(off, period);
    if (shift == Vec2::Zero()) continue;
    for (Vec2& q : l.poly) q += shift;
    for (std::size_t j : l.pieces) pieces[j].info.shift += shift;
  }
  for (const Piece& p : pieces)
    if (p.curve != nullptr) p.curve->set_on_patch(patch.tag, p.info);
  // The pole sides made by chain(), with their loop's whole-period shift.
  for (std::size_t k = first_pole; k < poles.size(); ++k)
    for (const Piece& p : pieces)
      if (p.curve == nullptr && p.use.curve == poles[k].tag)
        poles[k].a += p.info.shift, poles[k].b += p.info.shift;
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
