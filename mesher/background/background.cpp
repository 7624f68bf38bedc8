#include "mesher/background/background.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <stdexcept>

#include "mesher/background/initial_tri.hpp"
#include "mesher/background/pole_fix.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/background/tri_store.hpp"
#include "mesher/core/stopwatch.hpp"

namespace aniquad {
namespace {

using bg::orient;  // twice the signed area (tri_store.hpp)

/// A degenerate curve is in no patch's parity row (it is one pole node, no segment): never chosen.
constexpr double kDegenerateCost = 1e3;

/// The metric stored at a pole: the mean of its neighbours' (each triangle counts its two
/// other corners). The pull-back Jᵀ M3D J is singular there (r_u = 0 along the degenerate
/// side); the neighbours' mean is SPD and of the size of the elements around the pole.
std::vector<Mat2> pole_metrics(const bg::TriStore& s) {
  std::vector<Mat2> out(s.pole.size(), Mat2::Zero());
  std::vector<int> n(s.pole.size(), 0);
  for (std::size_t t = 0; t < s.tv.size(); ++t) {
    if (s.tdead[t]) continue;
    for (int i = 0; i < 3; ++i) {
      const int v = s.tv[t][i];
      if (!s.is_pole(v)) continue;
      out[v] += s.M[s.tv[t][bg::nx3(i)]] + s.M[s.tv[t][bg::pv3(i)]];
      n[v] += 2;
    }
  }
  for (std::size_t v = 0; v < out.size(); ++v) out[v] = n[v] > 0 ? Mat2(out[v] / n[v]) : s.M[v];
  return out;
}

Mesh to_mesh(const bg::TriStore& s) {
  const std::vector<Mat2> pole_M = pole_metrics(s);
  std::vector<int> old2new(s.p.size(), -1);
  std::vector<NodeData> nodes;
  std::size_t n_live = 0;  // reserved: growing a vector of 10⁶ nodes copies it ~20 times
  for (std::size_t v = 0; v < s.p.size(); ++v) n_live += !s.vdead[v] && s.vtri[v] >= 0 ? 1 : 0;
  nodes.reserve(n_live);
  for (std::size_t v = 0; v < s.p.size(); ++v) {
    if (s.vdead[v] || s.vtri[v] < 0) continue;
    old2new[v] = static_cast<int>(nodes.size());
    const bool pole = s.is_pole(static_cast<int>(v));
    nodes.push_back({s.p[v], s.x[v], pole ? pole_M[v] : s.M[v], s.cls[v],
                     pole ? s.pole[v] : static_cast<std::int8_t>(-1)});
  }
  std::vector<std::array<int, 3>> tris;
  tris.reserve(static_cast<std::size_t>(s.n_live_tris));
  for (std::size_t t = 0; t < s.tv.size(); ++t) {
    if (s.tdead[t]) continue;
    tris.push_back({old2new[s.tv[t][0]], old2new[s.tv[t][1]], old2new[s.tv[t][2]]});
  }
  return Mesh::from_triangles(std::move(nodes), tris);
}

/// Consecutive curve uses of a loop must meet in (u,v): the end of one is the start of the next.
void check_closed(const CadModel& model, const PatchInfo& patch, const std::vector<CurveUse>& loop,
                  const std::string& what) {
  const double tol = loop_closure_tolerance(patch);  // the one the loops were chained with
  auto end_uv = [&](const CurveUse& u, bool at_end) {
    const CurveInfo& ci = model.curve(u.curve);
    const auto [t0, t1] = ci.geom->range();
    return ci.geom->uv_on(patch.tag, (u.forward == at_end) ? t1 : t0, u.which);
  };
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const CurveUse& a = loop[k];
    const CurveUse& b = loop[(k + 1) % loop.size()];
    const Vec2 pa = end_uv(a, true), pb = end_uv(b, false);
    Vec2 gap = pa - pb;
    // A closed curve's far end may come back wrapped by a period: that node is never used.
    const Vec2 period = patch.uv_max - patch.uv_min;
    if (patch.periodic_u && period.x() > 0) gap.x() -= period.x() * std::round(gap.x() / period.x());
    if (patch.periodic_v && period.y() > 0) gap.y() -= period.y() * std::round(gap.y() / period.y());
    if (gap.norm() > tol)
      throw std::runtime_error(what + ": loop not closed in (u,v) between curve " + std::to_string(a.curve) +
                               " and curve " + std::to_string(b.curve) + " (gap " +
                               std::to_string(gap.norm()) + ")");
  }
}

/// The nodes of one boundary loop, in loop order, each curve use contributing its nodes but
/// the last (the next use's first). A degenerate curve (cone apex, sphere pole: a whole side
/// of the (u,v) rectangle at one 3D point) becomes ONE node, a pole, at the middle of its
/// pcurve, classified on its CAD point; the end nodes of the neighbouring uses, which are the
/// same 3D point, are dropped. So the apex is a single node of the patch, every boundary
/// segment has a non-zero 3D length and no triangle has two nodes at the apex.
std::vector<BoundaryNode> loop_nodes(const CadModel& model, const PatchInfo& patch,
                                     const std::vector<CurveUse>& loop, const CurveSet& curves,
                                     const std::string& what) {
  std::vector<BoundaryNode> out;
  bool after_pole = false;
  for (std::size_t j = 0; j < loop.size(); ++j) {
    const CurveUse& u = loop[j];
    const CurveInfo& ci = model.curve(u.curve);
    if (ci.is_degenerate) {
      const auto [t0, t1] = ci.geom->range();
      const double tm = 0.5 * (t0 + t1);
      const Vec2 d = ci.geom->uv_on(patch.tag, t1, u.which) - ci.geom->uv_on(patch.tag, t0, u.which);
      BoundaryNode b{ci.geom->uv_on(patch.tag, tm, u.which),
                     Vec3::Zero(),
                     {NodeKind::Curve, ci.tag, t0},
                     std::abs(d.x()) >= std::abs(d.y()) ? 0 : 1};
      if (ci.start_point >= 0) {
        b.cls = {NodeKind::Vertex, ci.start_point, 0.0};
        b.xyz = model.point(ci.start_point).xyz;
      } else {
        ci.geom->evaluate({&t0, 1}, {&b.xyz, 1}, {});
      }
      if (after_pole)
        throw std::runtime_error(what + ": two degenerate curves in a row (curve " + std::to_string(ci.tag) +
                                 ")");
      out.push_back(b);
      after_pole = true;
      continue;
    }
    auto it = std::find_if(curves.curves.begin(), curves.curves.end(),
                           [&](const CurveDiscretisation& cd) { return cd.curve == u.curve; });
    if (it == curves.curves.end())
      throw std::runtime_error(what + ": curve " + std::to_string(u.curve) + " is not discretised");
    const std::vector<double>& t = it->t;
    const int nseg = static_cast<int>(t.size()) - 1;
    for (int k = after_pole ? 1 : 0; k < nseg; ++k) {
      const int kk = u.forward ? k : nseg - k;
      const double tk = t[static_cast<std::size_t>(kk)];
      BoundaryNode b{ci.geom->uv_on(patch.tag, tk, u.which), Vec3::Zero(), {NodeKind::Curve, ci.tag, tk}};
      const int point = kk == 0 ? ci.start_point : (kk == nseg ? ci.end_point : -1);
      if (point >= 0) {
        b.cls = {NodeKind::Vertex, point, 0.0};
        b.xyz = model.point(point).xyz;
      } else {
        ci.geom->evaluate({&tk, 1}, {&b.xyz, 1}, {});
      }
      out.push_back(b);
    }
    after_pole = false;
  }
  // A pole closing the loop replaces the first use's first node as well.
  if (after_pole && !out.empty() && out.front().pole_free < 0) out.erase(out.begin());
  return out;
}

/// One chord of a patch boundary in (u,v), with the curve (column) it discretises.
struct Chord {
  Vec2 a, b;
  int curve;
  int loop, pos;  ///< loop index and position in it (neighbours share an end)
};

/// The curves (columns) with a chord that crosses another chord of the same patch in (u,v),
/// for n[c] segments per curve. A thin region meshed coarsely gives them: the chord of a
/// curved side cuts through the side opposite (OCC's sample MODERN_Sink_1.brep, Motor-c.brep at
/// sizes ≥ 3.6 and 7.4), and the initial triangulation cannot recover such a boundary.
/// Sweep over the chords sorted by their smallest u: O(S log S + crossings-candidates).
std::vector<int> crossing_curves(const CadModel& model, const PatchInfo& p, const std::map<int, int>& col_of,
                                 const std::vector<CurveLengthTable>& tables, const std::vector<int>& n) {
  std::vector<Chord> chords;
  std::vector<int> loop_size;
  for (const auto& loop : p.loops) {
    const int l = static_cast<int>(loop_size.size());
    int pos = 0;
    for (const CurveUse& u : loop) {
      const int c = col_of.at(u.curve);
      const CurveInfo& ci = model.curves[static_cast<std::size_t>(c)];
      if (ci.is_degenerate) continue;
      const std::vector<double> t = equal_length_params(tables[static_cast<std::size_t>(c)], n[c]);
      Vec2 prev = ci.geom->uv_on(p.tag, t.front(), u.which);
      for (std::size_t k = 1; k < t.size(); ++k) {
        const Vec2 q = ci.geom->uv_on(p.tag, t[k], u.which);
        chords.push_back({prev, q, c, l, pos++});
        prev = q;
      }
    }
    loop_size.push_back(pos);
  }
  std::sort(chords.begin(), chords.end(), [](const Chord& x, const Chord& y) {
    return std::min(x.a.x(), x.b.x()) < std::min(y.a.x(), y.b.x());
  });
  std::vector<int> out;
  for (std::size_t i = 0; i < chords.size(); ++i) {
    const Chord& s = chords[i];
    const double xmax = std::max(s.a.x(), s.b.x());
    for (std::size_t j = i + 1; j < chords.size(); ++j) {
      const Chord& r = chords[j];
      if (std::min(r.a.x(), r.b.x()) > xmax) break;
      if (std::max(r.a.y(), r.b.y()) < std::min(s.a.y(), s.b.y()) ||
          std::min(r.a.y(), r.b.y()) > std::max(s.a.y(), s.b.y()))
        continue;
      // Neighbours in a loop share an end (to the curves' tolerance, not exactly): they touch.
      if (s.loop == r.loop) {
        const int d = std::abs(s.pos - r.pos);
        if (d == 1 || d == loop_size[static_cast<std::size_t>(s.loop)] - 1) continue;
      }
      const double o1 = orient(s.a, s.b, r.a), o2 = orient(s.a, s.b, r.b);
      const double o3 = orient(r.a, r.b, s.a), o4 = orient(r.a, r.b, s.b);
      // A proper crossing, inside both chords: ends that touch (a neighbour, or a curve of
      // zero length in between) are no crossing.
      if (!(o1 * o2 < 0.0 && o3 * o4 < 0.0)) continue;
      const double ts = o3 / (o3 - o4), tr = o1 / (o1 - o2);
      constexpr double kEnd = 1e-6;
      if (ts > kEnd && ts < 1.0 - kEnd && tr > kEnd && tr < 1.0 - kEnd) {
        out.push_back(s.curve);
        out.push_back(r.curve);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}
}  // namespace

CurveSet discretise_curves(const CadModel& model, const MetricField& field, const BackgroundOptions& opt,
                           BackgroundSeconds* seconds) {
  const auto t_start = thread_cpu_seconds();
  CurveSet out;
  const std::size_t C = model.curves.size();
  std::map<int, int> col_of;
  std::vector<CurveLengthTable> tables(C);
  std::vector<int> n(C);
  for (std::size_t c = 0; c < C; ++c) {
    const CurveInfo& ci = model.curves[c];
    col_of[ci.tag] = static_cast<int>(c);
    tables[c] = curve_length_table(ci, field, opt.curves);
    n[c] = default_segments(ci, tables[c].length());
    if (const auto it = opt.min_segments.find(ci.tag); it != opt.min_segments.end() && !ci.is_degenerate)
      n[c] = std::max(n[c], it->second);
  }
  // Chords that cross the patch boundary elsewhere: their curves get twice the segments until
  // none do (before the parity solve, which then sees the final counts), down to segments of
  // 1/8 of the metric's unit: curves that still cross then (pcurves that really intersect)
  // are left to the triangulation's error.
  {
    std::vector<bool> recheck(model.patches.size(), true);
    for (int round = 0; round < 8; ++round) {
      std::map<int, int> doubled;  // curve column → a patch where it crossed (for the warning)
      for (std::size_t k = 0; k < model.patches.size(); ++k) {
        if (!recheck[k]) continue;
        const PatchInfo& p = model.patches[k];
        for (int c : crossing_curves(model, p, col_of, tables, n))
          if (tables[static_cast<std::size_t>(c)].length() >= 0.25 * n[c]) doubled.emplace(c, p.tag);
      }
      if (doubled.empty()) break;
      for (const auto& [c, patch] : doubled) {
        n[c] *= 2;
        out.warnings.push_back("patch " + std::to_string(patch) + ": chords of curve " +
                               std::to_string(model.curves[static_cast<std::size_t>(c)].tag) +
                               " crossed the boundary in (u,v); " + std::to_string(n[c]) + " segments");
      }
      for (std::size_t k = 0; k < model.patches.size(); ++k) {
        recheck[k] = false;
        for (const auto& loop : model.patches[k].loops)
          for (const CurveUse& u : loop) recheck[k] = recheck[k] || doubled.count(col_of.at(u.curve)) > 0;
      }
    }
  }
  // Parity: A[l][c] = uses of c in loop l mod 2, b[l] = segments of loop l mod 2.
  ParityProblem pb;
  for (const CurveInfo& ci : model.curves) {
    pb.curve_tags.push_back(ci.tag);
    const int c = col_of.at(ci.tag);
    pb.cost.push_back(ci.is_degenerate ? kDegenerateCost : one_more_segment_cost(tables[c].length(), n[c]));
  }
  // One row per boundary loop, not per patch: the SMT's fronts start from every loop and need
  // each of them even (a patch whose outer loop and hole were both odd, an even total, failed
  // in convert_to_quads: OCC's sample face.brep, MODERN_Exhaust_1.brep).
  for (const PatchInfo& p : model.patches)
    for (const auto& loop : p.loops) {
      std::map<int, int> uses;
      long segs = 0;
      for (const CurveUse& u : loop) {
        auto it = col_of.find(u.curve);
        if (it == col_of.end())
          throw std::runtime_error("patch " + std::to_string(p.tag) + " uses curve " +
                                   std::to_string(u.curve) + " which is not in the model");
        // A degenerate curve is one pole node in the patch (mesh_patch): no boundary segment.
        if (model.curves[static_cast<std::size_t>(it->second)].is_degenerate) continue;
        ++uses[it->second];
        segs += n[it->second];
      }
      std::vector<int> odd;
      for (const auto& [c, k] : uses)
        if (k % 2 == 1) odd.push_back(c);
      pb.patch_tags.push_back(p.tag);
      pb.patch_curves.push_back(odd);
      pb.patch_odd.push_back(segs % 2 == 1);
    }
  const auto t_parity = thread_cpu_seconds();
  if (opt.solve_parity) {
    const ParityResult pr = solve_parity(pb, opt.parity);
    for (int c : pr.add) {
      ++n[c];
      out.parity_added.push_back(model.curves[c].tag);
    }
    out.parity_exact = pr.exact;
    out.parity_null_dim = pr.null_dim;
    if (!pr.exact)
      out.warnings.push_back("parity: null space of dimension " + std::to_string(pr.null_dim) +
                             " too big to enumerate, greedy solution (cost " + std::to_string(pr.cost) + ")");
  }
  const double s_parity = cpu_seconds_since(t_parity);
  // A loop needs 3 segments at least; two more on its longest curve keep every parity.
  for (const PatchInfo& p : model.patches)
    for (const auto& loop : p.loops) {
      long segs = 0;
      int longest = -1;
      for (const CurveUse& u : loop) {
        const int c = col_of.at(u.curve);
        if (model.curves[static_cast<std::size_t>(c)].is_degenerate) continue;
        segs += n[c];
        if (longest < 0 || tables[c].length() > tables[longest].length()) longest = c;
      }
      if (segs < 3 && longest >= 0) {
        n[longest] += 2;
        out.warnings.push_back("patch " + std::to_string(p.tag) + ": a loop of " + std::to_string(segs) +
                               " segments; curve " + std::to_string(model.curves[longest].tag) +
                               " gets 2 more");
      }
    }
  for (std::size_t c = 0; c < C; ++c)
    out.curves.push_back({model.curves[c].tag, equal_length_params(tables[c], n[c]), tables[c].length()});
  if (seconds != nullptr) {
    seconds->parity += s_parity;
    seconds->curves += cpu_seconds_since(t_start) - s_parity;
  }
  return out;
}

std::vector<std::vector<BoundaryNode>> patch_boundary(const CadModel& model, int patch_tag,
                                                      const CurveSet& curves) {
  const PatchInfo& patch = model.patch(patch_tag);
  const std::string what = model.source + ": patch " + std::to_string(patch_tag);
  if (!patch.surface) throw std::runtime_error(what + " has no surface");
  if (patch.loops.empty()) throw std::runtime_error(what + " has no boundary loop");
  std::vector<std::vector<BoundaryNode>> out;
  for (const auto& loop : patch.loops) {
    check_closed(model, patch, loop, what);
    out.push_back(loop_nodes(model, patch, loop, curves, what));
  }
  return out;
}

Mesh mesh_patch(const CadModel& model, int patch_tag, const CurveSet& curves, const MetricField& field,
                const BackgroundOptions& opt, bg::RemeshStats* stats, BackgroundSeconds* seconds) {
  const auto t0 = thread_cpu_seconds();
  const std::vector<std::vector<BoundaryNode>> loops = patch_boundary(model, patch_tag, curves);
  if (seconds != nullptr) seconds->initial += cpu_seconds_since(t0);
  return mesh_patch_loops(model, patch_tag, loops, field, opt, stats, seconds);
}

Mesh mesh_patch_loops(const CadModel& model, int patch_tag,
                      std::span<const std::vector<BoundaryNode>> boundary, const MetricField& field,
                      const BackgroundOptions& opt, bg::RemeshStats* stats, BackgroundSeconds* seconds) {
  const PatchInfo& patch = model.patch(patch_tag);
  const std::string what = model.source + ": patch " + std::to_string(patch_tag);
  if (!patch.surface) throw std::runtime_error(what + " has no surface");
  const SurfaceMetric sm(*patch.surface, field);
  auto t0 = thread_cpu_seconds();
  bg::TriStore s;
  std::vector<std::vector<int>> loops;
  for (const std::vector<BoundaryNode>& loop : boundary) {
    std::vector<int> ids;
    for (const BoundaryNode& b : loop) {
      Mat2 M;
      sm.eval(b.uv, nullptr, &M);
      const int free = b.pole_free >= 0
                           ? b.pole_free
                           : bg::collapsed_side(*patch.surface, patch.uv_min, patch.uv_max, b.uv, M);
      if (free == bg::kSingularCorner) M = bg::regularised_corner_metric(M);
      const int v = s.add_vertex(b.uv, M, b.xyz, b.cls, true);
      if (free >= 0) s.set_pole(v, free);
      ids.push_back(v);
    }
    loops.push_back(std::move(ids));
  }
  bg::triangulate_loops(s, loops, what);
  if (seconds != nullptr) seconds->initial += cpu_seconds_since(t0);
  const bg::BatchEval eval = [&sm](std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Mat2> M) {
    sm.eval_batch(uv, xyz, M);
  };
  const bg::RemeshStats st = bg::remesh(s, eval, patch_tag, opt.remesh);
  if (!s.pole.empty()) bg::unfold_at_poles(s, *patch.surface);
  if (stats != nullptr) {
    stats->n_split += st.n_split;
    stats->n_collapse += st.n_collapse;
    stats->n_swap += st.n_swap;
    stats->n_moved += st.n_moved;
    stats->n_passes += st.n_passes;
    stats->n_renumbers += st.n_renumbers;
  }
  t0 = thread_cpu_seconds();
  Mesh m = to_mesh(s);
  if (seconds != nullptr) {
    seconds->refine += st.seconds_refine;
    seconds->improve += st.seconds_improve;
    seconds->to_mesh += cpu_seconds_since(t0);
  }
  return m;
}

BackgroundResult mesh_background(const CadModel& model, const MetricField& field,
                                 const BackgroundOptions& opt) {
  BackgroundResult res;
  const auto t_all = thread_cpu_seconds();
  const auto w_all = std::chrono::steady_clock::now();
  res.curves = discretise_curves(model, field, opt, &res.seconds);
  res.warnings = res.curves.warnings;
  for (const PatchInfo& p : model.patches) {
    Mesh m = mesh_patch(model, p.tag, res.curves, field, opt, &res.remesh, &res.seconds);
    res.n_triangles += m.n_triangles();
    res.n_nodes += m.n_nodes();
    res.patches.push_back({p.tag, std::move(m)});
  }
  res.seconds.total = cpu_seconds_since(t_all);
  res.seconds.wall = seconds_since(w_all);
  return res;
}

}  // namespace aniquad
