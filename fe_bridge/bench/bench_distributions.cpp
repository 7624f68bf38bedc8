// run_bench_distributions(): quality as distributions over perturbed inputs, aniquad against
// the all-quad pipelines a Gmsh user runs on the same model and metric. For each case and
// each of K parameter sets (scale and the case's own parameter within ±spread):
//   aniquad          the unit background (scale s) → the mesh command's conversion (the SMT with
//                      its default options, checked on the surface, with its repairs);
//   gmsh-simple+sub  the background at twice the size (scale 2s) → Gmsh's simple recombination
//   gmsh-blossom+sub   or Blossom, with its topological clean-up (Gmsh's default) or without
//   (…-noopt)          it (Mesh.RecombineOptimizeTopology = 0) → Gmsh's subdivision
//                      (Mesh.SubdivisionAlgorithm 1: every quad into 4, a triangle into 3)
// and every mesh measured the same way in the unit metric (scale s): the subdivided quads are
// about unit size there. The subdivision's new nodes are placed in the patch's (u,v) plane and
// lie on the CAD surface through its parametrisation, like every aniquad node.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>

#include "fe_bridge/bench/bench.hpp"
#include "fe_bridge/driver/patch_work.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/core/surface_check.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {

using bench_detail::DistributionSample;
using bench_detail::quality_of;

struct Pipeline {
  std::string name;
  int algorithm = -1;  ///< −1: aniquad; 2: Gmsh simple + subdivision; 3: Blossom + subdivision
  int topology_passes = -1;
};

const std::vector<Pipeline>& pipelines() {
  static const std::vector<Pipeline> p{{"aniquad", -1, -1},
                                       {"gmsh-simple+sub", 2, -1},
                                       {"gmsh-simple-noopt+sub", 2, 0},
                                       {"gmsh-blossom+sub", 3, -1},
                                       {"gmsh-blossom-noopt+sub", 3, 0}};
  return p;
}

/// The parameter a case is perturbed in besides the scale ("" for none).
std::string second_parameter(const std::string& name) {
  if (name == "plate") return "s";
  if (name == "wing") return "delta";
  if (name == "cylinder") return "c";
  return "";
}

DistributionSample figures_of(const QualityReport& q) {
  DistributionSample s;
  s.ran = true;
  s.quads = q.n_quads;
  s.triangles = q.n_triangles;
  s.inverted = q.n_inverted;
  s.unit_edges = q.n_edges > 0 ? double(q.n_length_in_sqrt2) / double(q.n_edges) : 0.0;
  s.angles_45_135 = q.n_quads > 0 ? double(q.n_quads_45_135) / double(q.n_quads) : 0.0;
  s.min_sj = q.sj_quads.n > 0 ? q.sj_quads.min : std::numeric_limits<double>::quiet_NaN();
  s.irregular_per_quad = q.n_quads > 0 ? double(q.n_irregular_interior) / double(q.n_quads) : 0.0;
  return s;
}

/// One pipeline on one parameter set: every patch converted, the measures combined.
DistributionSample run_one(const Pipeline& pl, const Case& unit, const Case& twice, int gmsh_max_triangles) {
  const BackgroundOptions bopt;
  const Case& bg_case = pl.algorithm < 0 ? unit : twice;
  const CurveSet curves = discretise_curves(bg_case.model, *bg_case.metric, bopt);
  QualityReport total;
  long bad_on_surface = 0;
  for (const PatchInfo& p : bg_case.model.patches) {
    Mesh bg = mesh_patch(bg_case.model, p.tag, curves, *bg_case.metric, bopt);
    bg.compact();
    const SurfaceMetric unit_metric(*unit.model.patch(p.tag).surface, *unit.metric);
    if (pl.algorithm < 0) {  // what the mesh command does: the checked conversion and its repairs
      const CheckedConversion cc =
          convert_checked(bg, SmtOptions{}, &unit_metric, unit.model.patch(p.tag).surface.get(), {});
      combine(total, quality_of(cc.mesh));
      bad_on_surface += cc.surface.n_bad_faces();
      continue;
    }
    if (pl.algorithm == 3 && bg.n_triangles() > gmsh_max_triangles) {
      DistributionSample s;
      s.note = fmt::format("skipped: patch {} has {} > {} triangles (Blossom is super-linear)", p.tag,
                           bg.n_triangles(), gmsh_max_triangles);
      return s;
    }
    std::vector<Vec2> pts;
    std::vector<std::array<int, 3>> tris;
    bench_detail::gmsh_input(bg, pts, tris);
    const GmshRecombineResult r = gmsh_recombine(pts, tris, pl.algorithm, pl.topology_passes);
    Mesh q = bench_detail::mesh_from_gmsh(bg, r, unit_metric, p.tag);
    // Measured in the unit metric: the nodes Gmsh left in place carry the background's
    // (twice the size) metric.
    q.for_each_node([&](NodeH n) {
      Mat2 M;
      unit_metric.eval(q.uv(n), nullptr, &M);
      q.set_metric(n, M);
    });
    combine(total, quality_of(q));
    // Every node its own point (these patches have no seam): the classification mesh_from_gmsh
    // gives a new boundary node next to a CAD point is its neighbour's curve parameter.
    std::vector<std::int64_t> ids(static_cast<std::size_t>(q.n_nodes_allocated()));
    std::iota(ids.begin(), ids.end(), 0);
    bad_on_surface += check_on_surface(q, unit.model.patch(p.tag).surface.get(), {}, ids).n_bad_faces();
  }
  DistributionSample s = figures_of(total);
  s.bad_on_surface = bad_on_surface;
  return s;
}

}  // namespace

namespace bench_detail {

std::vector<std::map<std::string, double>> perturbed_parameters(const std::string& name, int samples,
                                                                double spread, double cylinder_c) {
  std::map<std::string, double> base = case_parameters(name);
  if (name == "cylinder") base["c"] = cylinder_c;
  const std::string second = second_parameter(name);
  std::vector<std::map<std::string, double>> out;
  for (int i = 0; i < samples; ++i) {
    // scale on a uniform grid over [1 − spread, 1 + spread], the second parameter on a
    // golden-ratio sequence over the same range (so the two are not correlated)
    const double t = samples > 1 ? -1.0 + 2.0 * i / (samples - 1) : 0.0;
    const double u = 2.0 * std::fmod(0.6180339887498949 * (i + 1), 1.0) - 1.0;
    std::map<std::string, double> p = base;
    p["scale"] = base.at("scale") * (1.0 + spread * t);
    if (!second.empty()) p[second] = base.at(second) * (1.0 + spread * u);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace bench_detail

namespace bench_detail {
namespace {

struct Measure {
  const char* name;
  const char* key;  ///< in the JSON
  double DistributionSample::*field;
  bool higher_is_better;
};

const std::vector<Measure>& measures() {
  static const std::vector<Measure> m{
      {"L\u221a2", "unit_edges", &DistributionSample::unit_edges, true},
      {"A45", "angles_45_135", &DistributionSample::angles_45_135, true},
      {"minSJ", "min_sj", &DistributionSample::min_sj, true},
      {"irr/q", "irregular_per_quad", &DistributionSample::irregular_per_quad, false}};
  return m;
}

struct Summary {
  int ran = 0, all_quad = 0, valid = 0, valid_on_surface = 0;
  double quads = 0.0;
  std::vector<double> mean, worst, best;
  std::string note;
};

Summary summarise(const std::vector<DistributionSample>& v) {
  Summary s;
  const auto& ms = measures();
  s.mean.assign(ms.size(), 0.0);
  s.worst.assign(ms.size(), std::numeric_limits<double>::quiet_NaN());
  s.best = s.worst;
  for (const DistributionSample& d : v) {
    if (!d.ran) {
      if (s.note.empty()) s.note = d.note;
      continue;
    }
    ++s.ran;
    s.all_quad += d.triangles == 0;
    s.valid += d.inverted == 0;
    s.valid_on_surface += d.bad_on_surface == 0;
    s.quads += double(d.quads);
    for (std::size_t k = 0; k < ms.size(); ++k) {
      const double x = d.*ms[k].field;
      s.mean[k] += x;
      const bool hb = ms[k].higher_is_better;
      if (std::isnan(s.worst[k]) || (hb ? x < s.worst[k] : x > s.worst[k])) s.worst[k] = x;
      if (std::isnan(s.best[k]) || (hb ? x > s.best[k] : x < s.best[k])) s.best[k] = x;
    }
  }
  if (s.ran > 0) {
    s.quads /= s.ran;
    for (double& m : s.mean) m /= s.ran;
  }
  return s;
}

}  // namespace

std::string format_distributions(const std::vector<DistributionCase>& cases,
                                 const DistributionBenchOptions& opt) {
  std::string out = fmt::format(
      "quality over {} perturbed parameter sets per case (scale and the case's parameter within ±{:g} %); "
      "aniquad on its unit background, Gmsh on the background at twice the size, recombined and subdivided; "
      "all measured in the unit metric\n",
      opt.samples, 100.0 * opt.spread);
  const auto& ms = measures();
  for (const DistributionCase& c : cases) {
    const std::string second = second_parameter(c.name);
    out += fmt::format("\n{}: {} sets, scale ±{:g} %{}\n", c.name, c.params.size(), 100.0 * opt.spread,
                       second.empty() ? "" : fmt::format(", {} ±{:g} %", second, 100.0 * opt.spread));
    out += fmt::format("  {:24} {:>4} {:>4} {:>5} {:>5} {:>7}", "method", "ran", "allq", "noinv", "surf",
                       "quads");
    for (const Measure& m : ms) out += fmt::format(" | {:>6} {:>6} {:>6}", m.name, "worst", "best");
    out += "\n";
    std::vector<Summary> sums;
    for (std::size_t k = 0; k < c.methods.size(); ++k) {
      const Summary s = summarise(c.samples[k]);
      sums.push_back(s);
      out += fmt::format("  {:24} {:>4} {:>4} {:>5} {:>5} {:>7.0f}", c.methods[k], s.ran, s.all_quad, s.valid,
                         s.valid_on_surface, s.quads);
      for (std::size_t j = 0; j < ms.size(); ++j)
        out += fmt::format(" | {:6.3f} {:6.3f} {:6.3f}", s.mean[j], s.worst[j], s.best[j]);
      if (s.ran < static_cast<int>(c.samples[k].size())) out += "  (" + s.note + ")";
      out += "\n";
    }
    // aniquad (method 0) against the best Gmsh pipeline of each figure, for the mean and the worst
    std::string verdict;
    for (std::size_t j = 0; j < ms.size(); ++j)
      for (const bool worst : {false, true}) {
        double best_gmsh = std::numeric_limits<double>::quiet_NaN();
        std::string who;
        for (std::size_t k = 1; k < sums.size(); ++k) {
          if (sums[k].ran == 0) continue;
          const double x = worst ? sums[k].worst[j] : sums[k].mean[j];
          if (std::isnan(best_gmsh) || (ms[j].higher_is_better ? x > best_gmsh : x < best_gmsh))
            best_gmsh = x, who = c.methods[k];
        }
        if (who.empty()) continue;
        const double a = worst ? sums[0].worst[j] : sums[0].mean[j];
        const bool ahead = ms[j].higher_is_better ? a > best_gmsh : a <= best_gmsh;
        verdict += fmt::format("{}{} {}: {} ({:.3f} vs {:.3f} {})", verdict.empty() ? "" : "; ", ms[j].name,
                               worst ? "worst" : "mean", ahead ? "ahead" : "behind", a, best_gmsh, who);
      }
    out += "  aniquad against the best Gmsh pipeline of each figure: " + verdict + "\n";
  }
  out +=
      "\nL√2 = fraction of metric edge lengths in [1/√2, √2]; A45 = fraction of quads with every "
      "metric angle in [45°, 135°]; minSJ = smallest metric scaled Jacobian; irr/q = interior vertices "
      "of valence ≠ 4 per quad; worst/best over the sets; allq = sets whose mesh is all quads; noinv = sets "
      "with no inverted quad; "
      "-noopt = Mesh.RecombineOptimizeTopology 0\n";
  return out;
}

nlohmann::json distributions_json(const std::vector<DistributionCase>& cases,
                                  const DistributionBenchOptions& opt) {
  nlohmann::json j;
  j["samples"] = opt.samples;
  j["spread"] = opt.spread;
  for (const DistributionCase& c : cases) {
    nlohmann::json jc;
    jc["case"] = c.name;
    jc["params"] = c.params;
    for (std::size_t k = 0; k < c.methods.size(); ++k) {
      nlohmann::json jm;
      jm["method"] = c.methods[k];
      for (const DistributionSample& d : c.samples[k]) {
        nlohmann::json js;
        js["ran"] = d.ran;
        if (!d.ran) js["note"] = d.note;
        js["quads"] = d.quads;
        js["triangles"] = d.triangles;
        js["inverted"] = d.inverted;
        js["bad_on_surface"] = d.bad_on_surface;
        js["unit_edges"] = d.unit_edges;
        js["angles_45_135"] = d.angles_45_135;
        js["min_sj"] = d.min_sj;
        js["irregular_per_quad"] = d.irregular_per_quad;
        jm["samples"].push_back(js);
      }
      const Summary s = summarise(c.samples[k]);
      for (std::size_t m = 0; m < measures().size(); ++m)
        jm["summary"][measures()[m].key] = {{"mean", s.mean[m]}, {"worst", s.worst[m]}, {"best", s.best[m]}};
      jc["methods"].push_back(jm);
    }
    j["cases"].push_back(jc);
  }
  return j;
}

}  // namespace bench_detail

BenchResult run_bench_distributions(const DistributionBenchOptions& opt,
                                    const std::function<void(std::string_view)>& progress) {
  GmshSession session;
  std::vector<bench_detail::DistributionCase> cases;
  for (const std::string& name : opt.cases) {
    bench_detail::DistributionCase dc;
    dc.name = name;
    for (const Pipeline& pl : pipelines()) dc.methods.push_back(pl.name);
    dc.samples.assign(pipelines().size(), {});
    for (const auto& params :
         bench_detail::perturbed_parameters(name, opt.samples, opt.spread, opt.cylinder_c)) {
      dc.params.push_back(params);
      const Case unit = make_case(name, params);
      std::map<std::string, double> p2 = params;
      p2["scale"] *= 2.0;
      const Case twice = make_case(name, p2);
      for (std::size_t k = 0; k < pipelines().size(); ++k) {
        DistributionSample s;
        try {
          s = run_one(pipelines()[k], unit, twice, opt.gmsh_max_triangles);
        } catch (const std::exception& e) {
          s = DistributionSample{};
          s.note = std::string("failed: ") + e.what();
        }
        dc.samples[k].push_back(s);
      }
      if (progress)
        progress(fmt::format("bench: {} sample {} of {}: aniquad {} quads, min SJ {:.3f}", name,
                             dc.params.size(), opt.samples, dc.samples[0].back().quads,
                             dc.samples[0].back().min_sj));
    }
    cases.push_back(std::move(dc));
  }
  BenchResult r;
  r.table = bench_detail::format_distributions(cases, opt);
  r.json["distributions"] = bench_detail::distributions_json(cases, opt);
  return r;
}

}  // namespace aniquad
