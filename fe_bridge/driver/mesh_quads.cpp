// mesh_quads(): the pipeline (pipeline.hpp) on one rank, assembled in memory.
#include "fe_bridge/api/api.hpp"
#include "fe_bridge/driver/assemble.hpp"
#include "fe_bridge/driver/pipeline.hpp"
#include "fe_bridge/driver/report_util.hpp"
#include "mesher/core/stopwatch.hpp"

namespace aniquad {

QuadMesh mesh_quads(const CadModel& model, const MetricField& metric, const PipelineOptions& opt,
                    const ProgressFn& progress) {
  const auto t_start = Clock::now();
  StagesResult s = run_stages(model, metric, opt, SerialTeam{}, progress);
  QuadMesh out;
  out.report = std::move(s.report);
  const BoundaryNumbering numbering(model, s.curves.curves);
  std::vector<PatchOutput> outs;
  for (const PatchWork& w : s.mine) outs.push_back({w.patch, model.patch(w.patch).orientation, &w.mesh});
  std::vector<CurvedDefect> curved;
  out.mesh = assemble_model(
      outs, numbering, s.metric ? s.metric.get() : &metric, first_surface_id(numbering, opt.order), true,
      opt.order, model, [](const std::vector<std::size_t>& w) { return w; }, curved);
  add_curved_defects(out.report, curved);
  out.mesh.names = model.names;
  out.report.seconds_total = seconds_since(t_start);
  return out;
}

}  // namespace aniquad
