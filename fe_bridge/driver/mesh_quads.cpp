// mesh_quads(): the pipeline (pipeline.hpp) on one rank, assembled in memory.
#include <algorithm>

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
  AssembleOptions ao;
  ao.order = opt.order;
  ao.model = &model;
  std::vector<CurvedDefect> curved;
  ao.curved_defects = &curved;
  const std::int64_t first_surface =
      numbering.size() + (opt.order == 2 ? static_cast<std::int64_t>(numbering.edges().size()) : 0);
  std::vector<std::size_t> want;
  ao.want_straight = &want;
  out.mesh = assemble(outs, numbering, s.metric ? s.metric.get() : &metric, first_surface, true, ao);
  if (!want.empty()) {  // curve edges that fold a thin quad: straightened, then again (order2.hpp)
    std::sort(want.begin(), want.end());
    want.erase(std::unique(want.begin(), want.end()), want.end());
    const std::vector<CurvedDefect> first = std::move(curved);
    curved.clear();
    ao.straight_curve_edges = want;
    ao.want_straight = nullptr;
    out.mesh = assemble(outs, numbering, s.metric ? s.metric.get() : &metric, first_surface, true, ao);
    curved = merge_passes(first, curved, want.size());
  }
  add_curved_defects(out.report, curved);
  out.mesh.names = model.names;
  out.report.seconds_total = seconds_since(t_start);
  return out;
}

}  // namespace aniquad
