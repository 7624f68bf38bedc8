// run_bench(): every case through curves → background → SMT, and Gmsh's recombination
// (algorithms 0–3) of the very same per-patch background triangles, measured the same way.
#include "fe_bridge/bench/bench.hpp"

#include <fmt/format.h>
#include <time.h>

#include <algorithm>
#include <exception>

#include "fe_bridge/api/api.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {

using bench_detail::CaseRun;
using bench_detail::cpu_now;
using bench_detail::MethodFigures;
using bench_detail::quality_of;

struct PatchBg {
  int tag = -1;
  Mesh mesh;  ///< compacted background triangles
};

/// Gmsh algorithm `alg` on every patch's background, the same measures as aniquad's.
MethodFigures run_gmsh(const CadModel& model, const MetricField& metric, const std::vector<PatchBg>& bgs,
                       int alg, int max_triangles) {
  MethodFigures fig;
  fig.method = "gmsh-" + std::to_string(alg);
  const bool blossom = alg == 1 || alg == 3;
  for (const PatchBg& b : bgs)
    if (blossom && b.mesh.n_triangles() > max_triangles) {
      fig.note = fmt::format("skipped: patch {} has {} > {} triangles (Blossom is super-linear)", b.tag,
                             b.mesh.n_triangles(), max_triangles);
      return fig;
    }
  std::vector<Vec2> pts;
  std::vector<std::array<int, 3>> tris;
  try {
    for (const PatchBg& b : bgs) {
      bench_detail::gmsh_input(b.mesh, pts, tris);
      double seconds = 0.0;
      const GmshRecombineResult r = bench_detail::timed_gmsh_recombine(pts, tris, alg, seconds);
      fig.seconds += seconds;
      const SurfaceMetric sm(*model.patch(b.tag).surface, metric);
      combine(fig.quality, quality_of(bench_detail::mesh_from_gmsh(b.mesh, r, sm, b.tag)));
    }
  } catch (const std::exception& e) {
    fig.note = std::string("failed: ") + e.what();
    return fig;
  }
  fig.ran = true;
  return fig;
}

CaseRun run_case(const std::string& label, const Case& c, const BenchOptions& opt, const SmtOptions& smt,
                 const std::function<void(std::string_view)>& say) {
  CaseRun run;
  run.label = label;
  run.aniquad.method = "aniquad";
  const BackgroundOptions bopt;
  double t0 = cpu_now();
  const CurveSet curves = discretise_curves(c.model, *c.metric, bopt);
  run.s_curves = cpu_now() - t0;
  std::vector<PatchBg> bgs;
  for (const PatchInfo& p : c.model.patches) {
    t0 = cpu_now();
    PatchBg b{p.tag, mesh_patch(c.model, p.tag, curves, *c.metric, bopt)};
    b.mesh.compact();
    run.s_background += cpu_now() - t0;
    run.nt += b.mesh.n_triangles();
    Mesh q = b.mesh;
    const SurfaceMetric sm(*p.surface, *c.metric);
    t0 = cpu_now();
    const SmtResult r = convert_to_quads(q, smt, &sm);
    run.aniquad.seconds += cpu_now() - t0;
    run.s_front += r.seconds_front;
    run.s_fallback += r.seconds_fallback;
    run.s_post += r.seconds_post;
    q.compact();
    combine(run.aniquad.quality, quality_of(q));
    if (opt.with_gmsh) bgs.push_back(std::move(b));
  }
  run.aniquad.ran = true;
  if (say)
    say(fmt::format("bench: {}: NT {} NQ {} in {:.3f} s", label, run.nt, run.aniquad.quality.n_quads,
                    run.aniquad.seconds));
  if (opt.with_gmsh)
    for (int alg = 0; alg <= 3; ++alg) {
      run.gmsh.push_back(run_gmsh(c.model, *c.metric, bgs, alg, opt.gmsh_max_triangles));
      if (say)
        say(fmt::format("bench: {}: gmsh-{} {:.3f} s {}", label, alg, run.gmsh.back().seconds,
                        run.gmsh.back().note));
    }
  return run;
}

}  // namespace

namespace bench_detail {

QualityReport quality_of(const Mesh& m) {
  QualityOptions qo;
  qo.keep_values = false;
  return measure_quality(m, qo);
}

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

void gmsh_input(const Mesh& bg, std::vector<Vec2>& pts, std::vector<std::array<int, 3>>& tris) {
  pts.clear();
  tris.clear();
  std::vector<int> dense(bg.n_nodes_allocated(), -1);
  bg.for_each_node([&](NodeH n) {
    dense[n.idx] = static_cast<int>(pts.size());
    pts.push_back(bg.uv(n));
  });
  bg.for_each_face([&](FaceH f) {
    const auto v = bg.face_nodes(f);
    tris.push_back({dense[v[0].idx], dense[v[1].idx], dense[v[2].idx]});
  });
}

GmshRecombineResult timed_gmsh_recombine(const std::vector<Vec2>& pts,
                                         const std::vector<std::array<int, 3>>& tris, int alg,
                                         double& seconds) {
  const double t0 = cpu_now();
  GmshRecombineResult r = gmsh_recombine(pts, tris, alg);
  seconds = std::min(r.seconds, cpu_now() - t0);  // scratch model included in the CPU time
  return r;
}

}  // namespace bench_detail

BenchResult run_bench(const BenchOptions& opt, const std::function<void(std::string_view)>& progress) {
  GmshSession session;
  BenchResult r;
  std::vector<CaseRun> runs;
  for (const std::string& name : opt.cases) {
    if (progress) progress("bench: " + name);
    std::map<std::string, double> params;
    if (name == "cylinder") params["c"] = opt.cylinder_c;
    const Case c = make_case(name, params);
    SmtOptions smt;
    if (opt.fast) use_fast_preset(smt);
    if (name == "plate") {
      runs.push_back(run_case("plate/HValue", c, opt, smt, progress));
      smt.selection = BaseSelection::Level;
      runs.push_back(run_case("plate/Level", c, opt, smt, progress));
    } else {
      runs.push_back(run_case(name == "cylinder" ? fmt::format("cyl c={}", opt.cylinder_c) : name, c, opt,
                              smt, progress));
    }
  }
  if (!runs.empty()) {
    r.table = bench_detail::format_cases(runs);
    r.json["cases"] = bench_detail::cases_json(runs);
  }
  if (opt.sweep_steps > 0) {
    bench_detail::SweepOptions so;
    so.steps = opt.sweep_steps;
    so.with_gmsh = opt.with_gmsh;
    so.gmsh0_max_triangles = opt.sweep_gmsh_max_triangles;
    so.gmsh1_max_triangles = opt.gmsh_max_triangles;
    so.fast = opt.fast;
    const auto rows = bench_detail::run_sweep(so, progress);
    r.table += (r.table.empty() ? "" : "\n") + bench_detail::format_sweep(rows);
    r.json["sweep"] = bench_detail::sweep_json(rows);
  }
  return r;
}

}  // namespace aniquad
