#pragma once
// Size gradation in metric space (Alauzet, "Size gradation control of anisotropic meshes",
// 2010): the metric of p, propagated to q along the edge pq of metric length ℓ = ‖pq‖_Mp, is
// η² M_p with η = 1 / (1 + ℓ ln β); q keeps M_q ∩ η² M_p. A scalar factor on the whole
// tensor, so the anisotropy (directions and ratios) is kept wherever it does not violate the
// bound. Sizes only ever shrink; the complexity grows.
#include <vector>

#include "adapt/mesh_graph.hpp"
#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::adapt {

struct GradationOptions {
  double beta = 1.3;     ///< largest growth of sizes per unit metric length (≥ 1)
  int max_sweeps = 500;  ///< sweeps over all edges before giving up (result says so)
  /// An edge is satisfied when M_q ⪰ (1 − tol) η² M_p (smallest generalised eigenvalue).
  double tol = 1e-6;
};

struct GradationResult {
  int sweeps = 0;     ///< sweeps over the edges done
  int n_updates = 0;  ///< metric updates (intersections) made
  bool converged = false;
};

/// Sweeps over the mesh edges (id order, alternately forward and backward; both directions
/// of each edge) until no edge violates the
/// gradation bound. β = 1 is accepted (propagates a constant metric, slowly). Throws
/// AdaptError on beta < 1 ("options: gradation 0.9 < 1"), non-positive tol or sweeps, or a
/// size mismatch. O(edges + checks near the changes): an edge whose two metrics have not
/// changed since it held is not checked again (the same result as checking it).
GradationResult gradate(const FeMesh& mesh, const MeshGraph& graph, std::vector<Mat3>& M,
                        const GradationOptions& opt = {});

/// The gradation ratio of the directed edge p→q: the smallest μ with M_q ⪰ μ η² M_p
/// (μ ≥ 1 − tol after gradate). For tests and reports.
[[nodiscard]] double gradation_ratio(const Vec3& xp, const Vec3& xq, const Mat3& Mp, const Mat3& Mq,
                                     double beta);

}  // namespace aniquad::adapt
