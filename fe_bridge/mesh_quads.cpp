// mesh_quads(): the whole pipeline, serial and in memory.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>

#include "fe_bridge/api.hpp"
#include "fe_bridge/assemble.hpp"
#include "fe_bridge/errors.hpp"
#include "fe_bridge/output_quality.hpp"
#include "fe_bridge/patch_work.hpp"
#include "fe_bridge/progress.hpp"
#include "fe_bridge/report_util.hpp"

namespace aniquad {

std::string version_string() {
  return "aniquad 0.1.0";
}

void finish_patch_report(PatchReport& r, const Mesh& mesh, const MetricField& metric,
                         std::span<const std::int64_t> node_ids) {
  r.quality = on_patch(r.patch, [&] { return patch_quality_on_surface(mesh, r.patch, metric, node_ids); });
  r.n_surface_nodes = count_patch(mesh).surface_nodes;
  if (r.smt.status == SmtStatus::InvalidInput)
    throw InternalError("patch " + std::to_string(r.patch) + ": " + r.smt.message);
}

double default_max_quads() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const double bytes = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
  return 0.5 * bytes / 1500.0;
}

void finish_report(MeshReport& report) {
  report.quality = QualityReport{};
  std::string left;
  for (const PatchReport& p : report.patches) {
    combine(report.quality, p.quality);
    if (p.smt.status == SmtStatus::Partial)
      left +=
          (left.empty() ? "" : "; ") + std::string("patch ") + std::to_string(p.patch) + ": " + p.smt.message;
    if (!p.surface.ok())
      left += fmt::format("{}patch {}: {} faces invalid on the surface ({})", left.empty() ? "" : "; ",
                          p.patch, p.surface.n_bad_faces(), p.surface.summary());
  }
  report.status = left.empty() ? MeshStatus::Done : MeshStatus::Partial;
  report.message = left;
}

QuadMesh mesh_quads(const CadModel& model, const MetricField& metric, const PipelineOptions& opt,
                    const ProgressFn& progress) {
  const auto t_start = Clock::now();
  auto say = [&](const ProgressEvent& e) {
    if (progress) progress(e);
  };
  QuadMesh out;
  MeshReport& report = out.report;
  {
    const double limit = opt.max_quads > 0.0 ? opt.max_quads : default_max_quads();
    const JobSize js = estimate_job_size(model, metric);
    if (!(js.quads <= limit) || !(js.curve_segments <= limit))
      throw std::invalid_argument(
          fmt::format("the metric asks for about {:.3g} quads and {:.3g} curve segments, "
                      "more than max_quads {:.3g}",
                      js.quads, js.curve_segments, limit));
  }
  say(stage_start("curves", fmt::format("{} curves", model.curves.size())));
  auto t0 = Clock::now();
  const CurveSet curves = discretise_curves(model, metric, opt.background);
  report.seconds_curves = seconds_since(t0);
  report.parity_added = curves.parity_added;
  say(stage_done("curves", report.seconds_curves,
                 fmt::format("{} discretised, {} got one more segment for parity", curves.curves.size(),
                             curves.parity_added.size())));
  const BoundaryNumbering numbering(model, curves.curves);
  // Stage by stage over the patches (each patch's result does not depend on the order).
  say(stage_start("background", fmt::format("{} patches", model.patches.size())));
  std::vector<PatchWork> works;
  long n_triangles = 0;
  for (const PatchInfo& p : model.patches) {
    works.push_back(background_patch(model, p.tag, curves, metric, opt.background));
    report.seconds_background += works.back().report.seconds_background;
    n_triangles += works.back().report.n_background_triangles;
    say(background_event(works.back().report));
  }
  say(stage_done("background", report.seconds_background, fmt::format("{} triangles", n_triangles),
                 {{"triangles", static_cast<double>(n_triangles)}}));
  if (opt.stage == Stage::Quads) say(stage_start("quads", fmt::format("{} patches", works.size())));
  double seconds_post = 0.0;
  for (PatchWork& w : works) {
    quads_patch(w, model, metric, opt);
    finish_patch_report(w.report, w.mesh, metric);
    report.seconds_quads += w.report.seconds_quads;
    seconds_post += w.report.smt.seconds_post;
    if (opt.stage == Stage::Quads) {
      say(quads_event(w.report));
      say(post_event(w.report));
    }
    report.patches.push_back(w.report);
  }
  finish_report(report);
  if (opt.stage == Stage::Quads) {
    say(stage_done(
        "quads", report.seconds_quads - seconds_post,
        fmt::format("{} quads, {} triangles left", report.quality.n_quads, report.quality.n_triangles),
        {{"quads", static_cast<double>(report.quality.n_quads)},
         {"triangles_left", static_cast<double>(report.quality.n_triangles)}}));
    say(stage_done("post", seconds_post, "clean-up and smoothing"));
  }
  std::vector<PatchOutput> outs;
  for (const PatchWork& w : works) outs.push_back({w.patch, model.patch(w.patch).orientation, &w.mesh});
  out.mesh = assemble(outs, numbering, model, &metric, numbering.size(), true);
  report.seconds_total = seconds_since(t_start);
  return out;
}

}  // namespace aniquad
