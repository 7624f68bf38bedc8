#pragma once
// The metric of a CAD model from its own geometry (`aniquad mesh part.step` without a metric,
// or `--hausd D`): the curvature metric (adapt/curvature_metric.hpp) at the nodes of a sample
// triangulation of every patch, intersected where patches meet, graded along its edges, and
// interpolated between its nodes (adapt::PointMetricField: continuous, so curve lengths
// integrate to tolerance; a mesh-located field jumps where a curve's nearest cell switches).
#include "mesher/core/cad_model.hpp"
#include "mesher/core/metric_field.hpp"

namespace aniquad {

struct MetricSpec;  // fe_bridge/api/api.hpp

struct GeometryMetricOptions {
  double hausd = 0.0;      ///< chord tolerance D; 0: 1e-3 of the model's diagonal
  double h_min = 0.0;      ///< 0: D (no element smaller than the tolerance)
  double h_max = 0.0;      ///< 0: 1/20 of the model's diagonal
  double gradation = 1.3;  ///< size growth per unit metric length (≤ 0: none)
  /// Sample triangulations after the first (at h_max): each at the sizes of the metric before,
  /// so the samples follow the curvature.
  int refinements = 1;
  /// Refuse (before sampling) a metric whose job would exceed this many quads or curve
  /// segments (estimate_job_size; 0: default_max_quads()).
  double max_quads = 0.0;
};

/// The diagonal of the box round the model's CAD points, curves (9 samples each) and surfaces
/// (7 × 7 samples of each patch's (u,v) box: a trimmed patch's underlying surface may reach
/// farther).
[[nodiscard]] double model_diagonal(const CadModel& model);

/// The geometry's metric field (sizes from curvature under opt.hausd, bounded, graded). Needs the
/// model's Gmsh session alive. Throws std::invalid_argument naming a bad option.
/// O(background triangulations at the metric's sizes, 1 + refinements of them).
[[nodiscard]] MetricFieldPtr geometry_metric(const CadModel& model, const GeometryMetricOptions& opt);

/// The field that is `a` ∩ `b` at every point (simultaneous reduction).
[[nodiscard]] MetricFieldPtr intersect_fields(MetricFieldPtr a, MetricFieldPtr b);

/// The geometry metric of a job's spec (spec.hausd, h_min, h_max, gradation) on `model`, with
/// max_quads the job's limit: what `--hausd` adds to any other metric (mesh and adapt).
[[nodiscard]] MetricFieldPtr geometry_metric_of(const CadModel& model, const MetricSpec& spec,
                                                double max_quads);

}  // namespace aniquad
