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

/// Meshes one patch whose curves are discretised in `curves`. Never throws for a patch that
/// could not be finished (status Partial in report.smt); throws on bad input.
[[nodiscard]] PatchWork process_patch(const CadModel& model, int patch_tag, const CurveSet& curves,
                                      const MetricField& metric, const PipelineOptions& opt);

/// The expected number of quads of a patch: the metric's complexity ∫ √det M du dv over the
/// patch's (u,v) domain (bounded by its discretised curves), sampled on a grid. Used only to
/// balance the ranks' work, never to decide the result.
[[nodiscard]] double expected_quads(const CadModel& model, int patch_tag, const CurveSet& curves,
                                    const MetricField& metric);

}  // namespace aniquad
