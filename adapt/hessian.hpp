#pragma once
// Gradient and Hessian recovery of a nodal (P1 / Q1) solution on triangle, quad and mixed
// meshes, planar or on a surface. Values live in the node's tangent plane and are returned in
// global coordinates: a gradient g with g·n = 0, a symmetric 3×3 H with H n = 0.
#include <vector>

#include "adapt/mesh_graph.hpp"
#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::adapt {

enum class HessianMethod {
  /// (a) least-squares quadratic fit u ≈ a + bξ + cη + dξ² + eξη + fη² over a node patch in
  /// the tangent plane. Exact (to round-off) for quadratic fields on any planar mesh.
  QuadraticFit,
  /// (b) superconvergent patch recovery (Zienkiewicz–Zhu) of the gradient, then the same
  /// recovery applied to the recovered gradient, symmetrised. Converges on regular meshes.
  GradientRecovery,
};

struct HessianOptions {
  HessianMethod method = HessianMethod::QuadraticFit;
  /// Least number of patch points (quadratic fit, ≥ 6) or sample cells (gradient fit, ≥ 3);
  /// rings are added until reached and the fit is well posed.
  int min_points = 7;
  /// Rings added to the patch of a boundary node: a one-sided patch needs more points to
  /// keep the fit well conditioned (the same polynomial, only a larger patch).
  int boundary_extra_rings = 1;
  /// Largest patch tried, in rings, before AdaptError.
  int max_rings = 6;
  /// Reciprocal condition number (smallest / largest singular value of the scaled
  /// Vandermonde matrix) below which the patch is enlarged.
  double min_rcond = 1e-3;
};

/// The recovered Hessian of `field` component `component` at every node (the field is the
/// nodal interpolant; the Hessian is the tangential one, T Hₜ Tᵀ with T = [t₁ t₂]).
/// Throws AdaptError on an invalid mesh or field (see build_graph, check_field) or when no
/// well-posed patch exists within max_rings (e.g. a mesh of fewer than 6 nodes).
/// O(n_nodes · patch²).
[[nodiscard]] std::vector<Mat3> recover_hessian(const FeMesh& mesh, const NodalField& field, int component,
                                                const HessianOptions& opt = {});
[[nodiscard]] std::vector<Mat3> recover_hessian(const FeMesh& mesh, const MeshGraph& graph,
                                                const NodalField& field, int component,
                                                const HessianOptions& opt = {});

/// The ZZ / SPR recovered gradient at every node: the cell gradients of the interpolant,
/// sampled at the cell centroids (superconvergent for Q1 on parallelograms), fitted by a
/// linear polynomial over the node's cell patch and evaluated at the node. Tangential.
[[nodiscard]] std::vector<Vec3> recover_gradient(const FeMesh& mesh, const NodalField& field, int component,
                                                 const HessianOptions& opt = {});
[[nodiscard]] std::vector<Vec3> recover_gradient(const FeMesh& mesh, const MeshGraph& graph,
                                                 const NodalField& field, int component,
                                                 const HessianOptions& opt = {});

/// Gradient of the interpolant (P1 on triangles, Q1 at the centroid of quads), per cell,
/// in the cell's plane. The "raw" gradient the ZZ estimator compares against.
/// Precondition: a valid mesh (build_graph does not throw); checks the field only.
[[nodiscard]] std::vector<Vec3> cell_gradients(const FeMesh& mesh, const NodalField& field, int component);

}  // namespace aniquad::adapt
