#pragma once
// Metric construction from recovered Hessians: the Lp-optimal metric of Loseille & Alauzet
// (continuous mesh framework), normalised to a target complexity N, with size bounds and a
// maximum anisotropy; plus complexity and per-node intersection. All metrics are 3×3 SPD:
// the tangent-plane metric T Mₜ Tᵀ plus n nᵀ / h_max² along the node normal n (so the normal
// direction never constrains anything but the tensor stays SPD for MetricField).
#include <limits>
#include <string>
#include <vector>

#include "adapt/mesh_graph.hpp"
#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::adapt {

struct MetricOptions {
  /// Target complexity N = ∫ √det M of this (ungraded) metric: about the number of vertices of
  /// a mesh in it, and of quads of unit metric area. build_metric (adapt.hpp) lowers it so
  /// that the metric after gradation holds the N asked. Must be > 0.
  double target_complexity = 1000.0;
  /// The Lp norm of the interpolation error to minimise: 1, 2 or infinity.
  double p = 2.0;
  /// Size bounds, applied to the eigenvalues: λ ∈ [1/h_max², 1/h_min²]. 0 = automatic:
  /// h_max = the diagonal of the mesh's bounding box, h_min = 1e-6 h_max.
  double h_min = 0.0;
  double h_max = 0.0;
  /// Largest ratio of the largest to the smallest size at a node (≥ 1). 300, not more, for the
  /// error of a Galerkin solution: along a layer whose Hessian vanishes in the tangent direction
  /// the tangential size is set by this bound (or by h_max), and cells as long as the domain
  /// leave the solution's error spread outside the layer unresolved (example 05, δ = 0.01: with
  /// 1e3 the L2 error stalls at 4–6e-4 from N = 4000 to 16,000, mostly outside the layer,
  /// while the nodal interpolant's falls to 2e-6; with 300 the L2 rate is −1.1).
  double max_anisotropy = 300.0;
};

struct MetricResult {
  std::vector<Mat3> M;      ///< one SPD metric per node
  double complexity = 0.0;  ///< ∫ √det M over the prior mesh, tangent plane
  double scale = 0.0;       ///< the factor D of the normalisation
  double h_min = 0.0;       ///< bounds actually used (after "automatic")
  double h_max = 0.0;
  int n_clipped_h_min = 0;            ///< nodes where a size hit h_min
  int n_clipped_h_max = 0;            ///< nodes where a size hit h_max
  int n_clipped_aniso = 0;            ///< nodes where the anisotropy was limited
  std::vector<std::string> warnings;  ///< e.g. N unreachable within the bounds
};

/// Throws AdaptError on contradictory options: "options: h_min 0.5 > h_max 0.1",
/// "options: target complexity N = 0 must be > 0", "options: p = 3 is not 1, 2 or inf",
/// "options: max_anisotropy 0.5 < 1", negative or non-finite sizes.
void check_options(const MetricOptions& opt);

/// The Lp-optimal metric (2D): M = D · det(|H|)^(−1/(2p+2)) · |H| with |H| the absolute
/// value of the tangential Hessian (eigenvalues floored at 1e-12 of the largest in the mesh),
/// D found by bisection so that ∫ √det M = N after clipping (bounds, anisotropy). A field
/// whose Hessian vanishes everywhere gives h_max everywhere and a warning. If N cannot be
/// reached within the bounds the nearest feasible D is used and a warning says so.
/// Throws AdaptError on invalid options, a mesh/Hessian size mismatch, or non-finite H
/// (naming the node). O(n_nodes · 60).
[[nodiscard]] MetricResult lp_metric(const FeMesh& mesh, const MeshGraph& graph, const std::vector<Mat3>& H,
                                     const MetricOptions& opt);
[[nodiscard]] MetricResult lp_metric(const FeMesh& mesh, const std::vector<Mat3>& H,
                                     const MetricOptions& opt);

/// Rescales given metrics M → D·M (tangent part) so that ∫ √det M = N with the same clipping
/// as lp_metric: what the intersection of several fields' metrics needs afterwards, and
/// what the ZZ indicator uses. opt.p is not used.
[[nodiscard]] MetricResult scale_to_complexity(const FeMesh& mesh, const MeshGraph& graph,
                                               const std::vector<Mat3>& M, const MetricOptions& opt);

/// ∫ √det M over the cells of the mesh, M restricted to each node's tangent plane, with
/// √det M interpolated linearly (triangles) or bilinearly (quads) and integrated exactly
/// (2×2 Gauss on quads). Throws AdaptError on a size mismatch.
[[nodiscard]] double complexity(const FeMesh& mesh, const std::vector<Mat3>& M);
[[nodiscard]] double complexity(const FeMesh& mesh, const MeshGraph& graph, const std::vector<Mat3>& M);

/// Per-node intersection (metric::intersect, simultaneous reduction): the result dominates
/// both. Throws AdaptError if the sizes differ.
[[nodiscard]] std::vector<Mat3> intersect(const std::vector<Mat3>& A, const std::vector<Mat3>& B);

/// Quadrature weights wᵢ with ∫ f = Σ wᵢ fᵢ for the nodal interpolant of f (as complexity).
[[nodiscard]] std::vector<double> node_weights(const FeMesh& mesh, const MeshGraph& graph);

}  // namespace aniquad::adapt
