// mesh_quads(): the whole pipeline, serial and in memory.
#include <chrono>
#include <stdexcept>

#include "fe_bridge/api.hpp"
#include "fe_bridge/assemble.hpp"
#include "fe_bridge/errors.hpp"
#include "fe_bridge/patch_work.hpp"
#include "fe_bridge/report_util.hpp"

namespace aniquad {

std::string version_string() {
  return "aniquad 0.1.0";
}

void finish_patch_report(PatchReport& r, const Mesh& mesh) {
  QualityOptions qo;
  qo.keep_values = false;
  r.quality = measure_quality(mesh, qo);
  r.n_surface_nodes = count_patch(mesh).surface_nodes;
  if (r.smt.status == SmtStatus::InvalidInput)
    throw InternalError("patch " + std::to_string(r.patch) + ": " + r.smt.message);
}

void finish_report(MeshReport& report) {
  report.quality = QualityReport{};
  std::string left;
  for (const PatchReport& p : report.patches) {
    combine(report.quality, p.quality);
    if (p.smt.status == SmtStatus::Partial)
      left +=
          (left.empty() ? "" : "; ") + std::string("patch ") + std::to_string(p.patch) + ": " + p.smt.message;
  }
  report.status = left.empty() ? MeshStatus::Done : MeshStatus::Partial;
  report.message = left;
}

QuadMesh mesh_quads(const CadModel& model, const MetricField& metric, const PipelineOptions& opt,
                    const std::function<void(std::string_view)>& progress) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  QuadMesh out;
  MeshReport& report = out.report;
  auto t0 = Clock::now();
  const CurveSet curves = discretise_curves(model, metric, opt.background);
  report.seconds_curves = seconds_since(t0);
  report.parity_added = curves.parity_added;
  say("curves: " + std::to_string(curves.curves.size()) + " discretised, " +
      std::to_string(curves.parity_added.size()) + " got one more segment for parity");
  const BoundaryNumbering numbering(model, curves.curves);
  std::vector<PatchWork> works;
  for (const PatchInfo& p : model.patches) {
    works.push_back(process_patch(model, p.tag, curves, metric, opt));
    PatchWork& w = works.back();
    finish_patch_report(w.report, w.mesh);
    report.seconds_background += w.report.seconds_background;
    report.seconds_quads += w.report.seconds_quads;
    say(patch_line(w.report, opt.stage));
    report.patches.push_back(w.report);
  }
  std::vector<PatchOutput> outs;
  for (const PatchWork& w : works) outs.push_back({w.patch, model.patch(w.patch).orientation, &w.mesh});
  out.mesh = assemble(outs, numbering, model, &metric, numbering.size(), true);
  finish_report(report);
  report.seconds_total = seconds_since(t_start);
  return out;
}

}  // namespace aniquad
