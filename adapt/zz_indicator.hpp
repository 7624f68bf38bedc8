#pragma once
// The a-posteriori Zienkiewicz–Zhu indicator, η_K = ‖G(u_h) − ∇u_h‖_{L2(K)} with G the SPR
// recovered gradient, and the isotropic metric it implies, for users who prefer isotropic
// control. With the gradient error density e_K = η_K/√|K| ≈ c_K h_K (first order), the
// sizes minimising ∫ e² at fixed complexity ∫ h⁻² = N satisfy h⁻² ∝ c; so M = D c I in the
// tangent plane, D chosen so that ∫ √det M = N (same bounds and clipping as lp_metric).
#include <vector>

#include "adapt/hessian.hpp"
#include "adapt/mesh_graph.hpp"
#include "adapt/metric_build.hpp"

namespace aniquad::adapt {

struct ZzResult {
  std::vector<double> eta;  ///< per cell, η_K
  double eta_global = 0.0;  ///< (Σ η_K²)^½, an estimate of the H1-seminorm error
  MetricResult metric;      ///< the isotropic metric, normalised to opt.target_complexity
};

/// Throws AdaptError on an invalid mesh, field or options. opt.p and max_anisotropy are
/// not used (the metric is isotropic). O(n_nodes · patch).
[[nodiscard]] ZzResult zz_indicator(const FeMesh& mesh, const MeshGraph& graph, const NodalField& field,
                                    int component, const MetricOptions& opt, const HessianOptions& hopt = {});

}  // namespace aniquad::adapt
