#pragma once
// The adaptive loop closed for real: solve → metric → quads → transfer → solve, on the model
// problem −Δu = f, u = tanh((x + y − 1)/δ) on [0,1]², with the uniform-grid reference.
//
//   coarse uniform Q1 grid ── solve ──► u_h
//   for each target complexity N (ascending), for each fixed-point cycle:
//     metric_from_solution(mesh, u_h, N)          Hessian → Lp metric (∫√det M = N) → gradation
//     mesh_quads(unit square, metric)             background triangles → SMT → post
//     OutputMesh → FeMesh (quads, CCW)            to_fe_mesh
//     FieldTransfer(old mesh) → u_h at new nodes  transfer error reported
//     solve (Q1), errors vs the exact solution    L2, H1 seminorm
// Each N continues from the last mesh of the previous N (a continuation in N: the first N
// starts from the coarse grid, whose h ≫ δ barely sees the layer, and needs its cycles to
// find it; later N start from a mesh that already resolves it). `descending` runs the N from
// the largest down, for layers the small N cannot find on their own.
#include <functional>
#include <string_view>
#include <vector>

#include "fe_bridge/api/api.hpp"
#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/output_mesh.hpp"

namespace aniquad {

struct CycleRecord;

struct AdaptiveLoopOptions {
  double delta = 0.01;  ///< layer width of the tanh problem (> 0)
  int coarse_n = 16;    ///< the starting mesh: coarse_n × coarse_n uniform quads
  std::vector<double> complexities{250, 500, 1000, 2000, 4000, 8000};  ///< target N, ascending
  int cycles = 3;                                                      ///< fixed-point cycles per N (≥ 1)
  /// Extra cycles at the first N: its loop starts from the coarse uniform grid, the later ones
  /// from the previous N's adapted mesh, so the first needs longer to converge (δ = 0.01,
  /// N = 250: after 3 cycles the L2 error is 7× below the uniform grid's, after 5 cycles 22×).
  int warmup_cycles = 2;
  /// Run the complexities from the largest down (the list itself still ascends): each N then
  /// starts from the mesh of the N above it, whose solution already resolves the layer, and the
  /// warm-up cycles go to the largest N, the one that starts from the coarse grid. Upwards, a
  /// thin layer (δ = 0.001) is not found at the small N: their meshes cannot resolve it, so
  /// their solutions hand an under-resolved Hessian to the next N.
  bool descending = false;
  /// The metric of every cycle (api.hpp's one specification): its Lp norm, size bounds,
  /// anisotropy and gradation; kind and complexity are the loop's (FromSolution, each N).
  MetricSpec metric;
  PipelineOptions pipeline;  ///< background + SMT options of mesh_quads
  /// Uniform reference grids n × n; empty: one per target N, with as many nodes as the
  /// adapted mesh of its last cycle ((n+1)² ≈ nodes).
  std::vector<int> uniform_n;
  /// Composite quadrature piece for the load and the error norms (fe::Quadrature); < 0: δ/2,
  /// so that cells wider than the layer (coarse and uniform grids) integrate it properly.
  double quadrature_piece = -1.0;
  /// Called after every cycle (progress for long runs); optional.
  std::function<void(const CycleRecord&)> on_cycle;
  /// Passed to mesh_quads: a line per pipeline stage and patch (diagnosis of slow stages).
  std::function<void(std::string_view)> pipeline_progress;
};

/// One fixed-point cycle on one target complexity.
struct CycleRecord {
  double target = 0.0;                             ///< N
  int cycle = 0;                                   ///< 0-based within N
  double complexity = 0.0;                         ///< ∫ √det M on the prior mesh after gradation
  long n_nodes = 0, n_quads = 0, n_triangles = 0;  ///< of the new mesh (triangles: partial SMT)
  long quads_first = 0;           ///< the first mesh's quads (= n_quads unless scaled and kept)
  double complexity_scale = 1.0;  ///< the metric's factor of the mesh kept (complexity_count.hpp)
  int meshings = 1;               ///< meshes made for the count (≤ 3: first, scaled, secant)
  double l2 = 0.0, h1 = 0.0;      ///< ‖u − u_h‖_L2, |u − u_h|_H1 on the new mesh
  /// ‖u − u_h‖_L2 away from the layer only (distance to x + y = 1 above 5δ, where u is ±1 to
  /// 1e-6 and the nodal interpolant's error is below 1e-8): the Galerkin error that the layer
  /// spreads over the domain, what limits the L2 rate when the cells along the layer are long.
  double l2_far = 0.0;
  double transfer_l2 = 0.0;          ///< ‖u − T(u_h^prev)‖_L2: the transferred previous solution
  double transfer_max_change = 0.0;  ///< max |T(u_h^prev) − u_h| over the new nodes
  double interp_l2 = 0.0;            ///< ‖u − I_h u‖_L2 of the nodal interpolant on the new mesh
  long n_nonconvex = 0;              ///< quads with a corner cross product ≤ 0 (Q1 Jacobian not > 0)
  bool partial = false;              ///< mesh_quads returned MeshStatus::Partial
  std::string message;               ///< what is left when partial (MeshReport::message)
  double seconds_metric = 0.0;       ///< Hessian recovery, Lp metric, gradation, field
  double seconds_mesh = 0.0;         ///< mesh_quads (curves, background, SMT, post) + to_fe_mesh
  double seconds_transfer = 0.0;     ///< transfer of the previous solution and its error
  double seconds_solve = 0.0;        ///< assembly, factorisation and the error norms
};

/// A uniform n × n quad grid's errors.
struct UniformRecord {
  int n = 0;
  long n_nodes = 0, n_quads = 0;
  double l2 = 0.0, h1 = 0.0;
};

/// A least-squares fit log e = a + rate · log N_nodes.
struct RateFit {
  double l2_rate = 0.0;  ///< expected −1 for Q1 on an optimal mesh
  double h1_rate = 0.0;  ///< expected −1/2
};

struct AdaptiveLoopResult {
  UniformRecord coarse;                ///< the starting grid
  std::vector<CycleRecord> cycles;     ///< every cycle, in order
  std::vector<UniformRecord> uniform;  ///< the reference grids, ascending n
  FeMesh final_mesh;                   ///< the last adapted mesh
  std::vector<double> final_u;         ///< its solution
  /// The last cycle of each N (what tables and plots show), N ascending.
  [[nodiscard]] std::vector<CycleRecord> last_cycles() const;
};

/// Runs the loop. Needs Gmsh (OccBuilder; holds its own session). Throws
/// std::invalid_argument on bad options ("adaptive loop: delta = 0 must be > 0",
/// "adaptive loop: complexities must ascend (500 after 1000)"), and what the stages throw
/// (adapt::AdaptError, fe::SolverError, GmshError). Deterministic.
[[nodiscard]] AdaptiveLoopResult run_adaptive_loop(const AdaptiveLoopOptions& opt = {});

/// The cells of an OutputMesh (quads, then triangles) as an FeMesh in the plane z = 0, each
/// cell counter-clockwise in (x, y) (flipped when the surface's outward side is −z).
/// Throws std::invalid_argument when a node is off z = 0 by more than 1e-9 or a cell has
/// zero area ("quad 12 is degenerate"). O(cells).
[[nodiscard]] FeMesh to_fe_mesh(const OutputMesh& mesh);

/// The unit square [0,1]² as a one-patch CadModel (OccBuilder rectangle). Needs Gmsh.
[[nodiscard]] CadModel unit_square_model();

/// Least-squares slopes of log error against log nodes. Throws std::invalid_argument with
/// fewer than two records or non-positive values.
[[nodiscard]] RateFit fit_rates(const std::vector<long>& n_nodes, const std::vector<double>& l2,
                                const std::vector<double>& h1);

}  // namespace aniquad
