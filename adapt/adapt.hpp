#pragma once
// adapt/: from a prior FE solution to the metric field that drives the mesher — one call.
//
//   prior mesh + nodal fields
//     → recover_hessian (per field and component, tangent plane)         hessian.hpp
//     → lp_metric (Lp-optimal, ∫√det M = N, h_min/h_max/anisotropy)       metric_build.hpp
//     → intersect (all fields/components) → scale_to_complexity (N again)
//     → gradate (metric space, β)                                         gradation.hpp
//     → (lower the Lp target until the graded metric holds N: N counts quads)
//     → MeshMetricField (kd-tree location, log-Euclidean interpolation)   mesh_metric_field.hpp
//
// The adaptive loop (solve → metric → quads → solve), as the integrator closes it:
//   FeMesh mesh = fe::quad_grid(16, 16);                          // fe_bridge/solver/grid.hpp
//   for (int it = 0; it < n_iterations; ++it) {
//     auto s = fe::solve_poisson(mesh, prob.f, prob.u);           // fe_bridge/solver/poisson.hpp
//     auto err = fe::errors(mesh, s.u, prob.u, prob.grad);        // report L2 / H1 vs #nodes
//     NodalField u{"u", 1, s.u};
//     AdaptResult a = build_metric(mesh, {&u, 1}, {.metric = {.target_complexity = N}});
//     mesh = <background → SMT → post on a.field, converted to an FeMesh of quads>;
//   }
// The metric's normal component is 1/h_max² (never constraining); a planar mesh must lie in
// z = 0 for the reference solver, adapt/ itself accepts any surface mesh.
#include <span>
#include <string>
#include <vector>

#include "adapt/gradation.hpp"
#include "adapt/hessian.hpp"
#include "adapt/metric_build.hpp"
#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/metric_field.hpp"

namespace aniquad::adapt {

enum class Estimator {
  Hessian,  ///< anisotropic: recovered Hessian → Lp metric
  Zz,       ///< isotropic: ZZ indicator (zz_indicator.hpp)
};

struct AdaptOptions {
  Estimator estimator = Estimator::Hessian;
  HessianOptions hessian;
  MetricOptions metric;
  bool gradation_on = true;
  GradationOptions gradation;
  /// N counts the graded metric: the target of the Lp normalisation is lowered until the
  /// metric after gradation holds ∫ √det M = N (within calibration_tol in log, at most
  /// calibration_iterations re-normalisations and gradations; the Hessians are recovered
  /// once). A unit quad has metric area 1, so N is then the number of quads the mesher
  /// makes (about 0.95 N: its quads are a little larger than unit). false: N is the Lp
  /// metric's complexity before gradation (the continuous-mesh literature's N), and
  /// gradation adds to it (up to 2× on a thin layer).
  bool count_after_gradation = true;
  double calibration_tol = 0.005;
  int calibration_iterations = 8;
};

struct AdaptResult {
  std::vector<Mat3> M;                       ///< per prior-mesh node
  double complexity_before_gradation = 0.0;  ///< the Lp metric's (≤ N when counted after gradation)
  double complexity = 0.0;                   ///< after gradation: N (count_after_gradation)
  int calibration_steps = 0;                 ///< re-normalisations made to count after gradation
  GradationResult gradation;
  std::vector<std::string> warnings;  ///< prefixed by the field name and component
  MetricFieldPtr field;               ///< a MeshMetricField over a copy of the mesh
};

/// Builds the metric of all components of all `fields` on `mesh` (their intersection,
/// renormalised to opt.metric.target_complexity, then graded; with count_after_gradation the
/// target is lowered until the graded metric holds N). Throws AdaptError on an
/// invalid mesh, field or options, or "build_metric: no fields". O(n_nodes · components).
[[nodiscard]] AdaptResult build_metric(const FeMesh& mesh, std::span<const NodalField> fields,
                                       const AdaptOptions& opt = {});

}  // namespace aniquad::adapt
