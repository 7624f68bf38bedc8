#pragma once
// The rank-local work on one patch: background triangles, then SMT + post-processing.
#include "fe_bridge/api.hpp"
#include "mesher/core/mesh.hpp"

namespace aniquad {

struct PatchWork {
  int patch = -1;
  Mesh mesh;           ///< compacted
  PatchReport report;  ///< without quality (filled where the patch is written)
};

/// Stage 1 on one patch whose curves are discretised in `curves`: its background triangles
/// (not compacted yet: the SMT sees them as the background stage left them). Throws on bad
/// input.
[[nodiscard]] PatchWork background_patch(const CadModel& model, int patch_tag, const CurveSet& curves,
                                         const MetricField& metric, const BackgroundOptions& opt);

/// Stage 2 on a patch after background_patch: SMT + post-processing when opt.stage is Quads,
/// then compaction. Never throws for a patch that could not be finished (status Partial in
/// report.smt).
void quads_patch(PatchWork& w, const CadModel& model, const MetricField& metric, const PipelineOptions& opt);

/// The expected number of quads of a patch: the metric's complexity ∫ √det M du dv over the
/// patch's (u,v) domain (bounded by its discretised curves), sampled on a grid. Used only to
/// balance the ranks' work, never to decide the result.
[[nodiscard]] double expected_quads(const CadModel& model, int patch_tag, const CurveSet& curves,
                                    const MetricField& metric);

}  // namespace aniquad
