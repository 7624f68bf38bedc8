#pragma once
// The small reference FE solver that closes the adaptive loop: −Δu = f on a planar FeMesh
// (z = 0) with u = g on the boundary, P1 on triangles and bilinear Q1 on quads (mixed meshes
// are conforming: a shared edge is linear on both sides). Eigen::SparseMatrix assembled
// from triplets, Dirichlet nodes eliminated, SimplicialLDLT.
//
// Adaptive loop (what the integrator wires up):
//   SolveResult s = fe::solve_poisson(mesh, f, g);                       // solve
//   NodalField u{"u", 1, s.u};
//   auto H = adapt::recover_hessian(mesh, u, 0);                           // estimate
//   auto M = adapt::lp_metric(mesh, H, {.target_complexity = N}).M;
//   adapt::gradate(mesh, adapt::build_graph(mesh), M);
//   auto field = std::make_shared<adapt::MeshMetricField>(mesh, M);        // MetricField
//   ... background → SMT → post gives quads → FeMesh → solve again, fe::errors(...)
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::fe {

/// Invalid input to the solver; one line naming the thing and the value.
class SolverError : public std::invalid_argument {
 public:
  explicit SolverError(const std::string& what) : std::invalid_argument(what) {}
};

using ScalarFn = std::function<double(const Vec3&)>;
using GradFn = std::function<Vec2(const Vec3&)>;

struct SolveResult {
  std::vector<double> u;  ///< nodal solution (boundary nodes hold g)
  int n_unknowns = 0;     ///< interior (free) nodes
  int n_dirichlet = 0;    ///< boundary nodes (edges used by one cell)
  long long nnz = 0;      ///< non-zeros of the reduced stiffness matrix
};

struct ErrorNorms {
  double l2 = 0.0;  ///< ‖u − u_h‖_L2
  double h1 = 0.0;  ///< |u − u_h|_H1 (seminorm)
};

/// Composite quadrature for the integrals of given functions (the load f, the errors against
/// an exact u): a cell longer than max_piece along a reference direction is cut into equal
/// pieces along it (at most 64 per side), each integrated with the cell's rule. A solution
/// with a layer of width δ needs pieces below δ wherever cells are wider, or the load misses
/// the layer and the error norms misjudge it. 0: the plain rule.
struct Quadrature {
  double max_piece = 0.0;
};

/// Solves −Δu = f, u = g on the boundary. Throws SolverError on a non-planar mesh ("mesh:
/// node 5 has z = 0.3, the solver needs z = 0"), a cell that is not a triangle or quad,
/// a cell with non-positive Jacobian ("mesh: cell 17 has non-positive area (-0.25), cells must
/// be counter-clockwise"), or a factorisation failure. O(nnz^~1.5) for the direct solve.
/// The load uses 2 × 2 Gauss (3 points on triangles) on each piece of `quad`. Throws SolverError
/// on max_piece < 0 too.
[[nodiscard]] SolveResult solve_poisson(const FeMesh& mesh, const ScalarFn& f, const ScalarFn& g,
                                        const Quadrature& quad = {});

/// Where an error norm is integrated: true at the points that count (empty: everywhere).
using RegionFn = std::function<bool(const Vec3&)>;

/// L2 and H1-seminorm errors of the FE function uh against the exact solution, by Gauss
/// quadrature (3×3 on quads, 7 points degree 5 on triangles, on each piece of `quad`),
/// restricted to the quadrature points where `where` holds when it is given (the error away
/// from a layer, say). Throws SolverError on an invalid mesh or "solution has 3 values, mesh
/// has 4 nodes".
[[nodiscard]] ErrorNorms errors(const FeMesh& mesh, const std::vector<double>& uh, const ScalarFn& u,
                                const GradFn& grad_u, const Quadrature& quad = {},
                                const RegionFn& where = {});

/// Nodes on the boundary (an edge used by exactly one cell), ascending.
[[nodiscard]] std::vector<int> boundary_nodes(const FeMesh& mesh);

}  // namespace aniquad::fe
