#pragma once
// The benchmark behind `aniquad bench`: the built-in cases through the whole pipeline, with
// seconds per stage and the quality measures, and Gmsh's own recombination (algorithms 0–3)
// on the very same background triangles in the same process, so every comparison is a ratio
// from one run; plus the cylinder sweep with the fitted exponent of time ∝ NQᵏ, and the MPI
// speedup of a many-patch model.
#include <mpi.h>

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "fe_bridge/api/api.hpp"
#include "mesher/core/mesh.hpp"
#include "mesher/core/patch_metric.hpp"
#include "mesher/core/quality.hpp"
#include "mesher/gmsh/gmsh_recombine.hpp"

namespace aniquad {

struct BenchOptions {
  /// Cases of the comparison table; "plate" runs twice (base segment HValue and Level).
  std::vector<std::string> cases{"plate", "wing", "nozzle", "cylinder"};
  double cylinder_c = 0.0884;  ///< the cylinder case of the comparison table
  int sweep_steps = 0;         ///< cylinder sweep rows k = 0 … sweep_steps−1, c = sweep_c(k) (0: none)
  bool with_gmsh = true;       ///< also Gmsh's recombination on the same triangles
  int gmsh_max_triangles = 25000;  ///< Blossom (1, 3) is super-linear: skipped above this per patch
  /// Sweep rows up to this many background triangles also time Gmsh's simple recombination
  /// (algorithm 0) on the same triangles, Blossom (1) up to gmsh_max_triangles. Bounded so that
  /// Gmsh's memory stays below aniquad's in the largest rows, whose peak RSS is reported.
  long sweep_gmsh_max_triangles = 300000;
  bool fast = false;  ///< aniquad with use_fast_preset (smt.hpp), in the table and the sweep
};

struct BenchResult {
  std::string table;    ///< for the terminal
  nlohmann::json json;  ///< the same figures
};

/// The comparison table and the sweep. Needs Gmsh (holds its own session). Serial.
[[nodiscard]] BenchResult run_bench(const BenchOptions& opt,
                                    const std::function<void(std::string_view)>& progress = {});

struct SurfaceBenchOptions {
  bool families = true;  ///< sphere, ellipsoid, cone, torus, hemisphere, capped cylinder (.geo)
  /// CAD files (.step/.stp/.iges/.igs/.brep) of these folders, each at --metric-iso = its
  /// bounding-box diagonal / each of corpus_divisions.
  std::vector<std::string> corpus_dirs{"/usr/share/opencascade/data/step", "/usr/share/opencascade/data/iges",
                                       "/usr/share/opencascade/data/occ"};
  std::vector<double> corpus_divisions{40, 80};
  bool geometry_metric = true;  ///< each CAD file also with no metric: the geometry's default one
  bool fast = false;
  int surface_refinements = PipelineOptions{}.surface_refinements;  ///< the last repair's rounds
  int order = 1;                                                    ///< PipelineOptions::order
};

/// Validity on the surface (surface_check.hpp) over the closed-surface families at four sizes
/// and two anisotropic constant metrics, and over a CAD corpus: per run patches, quads, faces
/// folded / duplicate / non-manifold / with a collapsed edge / at a doublet, watertight, the
/// smallest and 5th-percentile scaled Jacobian on the surface, the area (against the exact one
/// for the families), seconds, and the run's outcome; then the totals (silent failures: exit 0
/// with a defect or a leak that the independent edge count sees).
[[nodiscard]] BenchResult run_bench_surfaces(const SurfaceBenchOptions& opt,
                                             const std::function<void(std::string_view)>& progress = {});

struct DistributionBenchOptions {
  std::vector<std::string> cases{"plate", "wing", "nozzle", "cylinder"};
  int samples = 20;                ///< perturbed parameter sets per case
  double spread = 0.04;            ///< each perturbed parameter within ±spread (relative)
  double cylinder_c = 0.0884;      ///< the cylinder case's c before perturbation (as in run_bench)
  int gmsh_max_triangles = 25000;  ///< Blossom is super-linear: skipped above this per patch
};

/// Quality as distributions: every case over `samples` perturbed parameter sets (the scale and
/// the case's own parameter — plate s, wing delta, cylinder c — within ±spread), aniquad on its
/// unit background against the all-quad pipelines a Gmsh user runs on the same model and
/// metric: the background at twice the size, Gmsh's simple or Blossom recombination with and
/// without its topological clean-up, then its subdivision; the table prints the mean, worst
/// and best of each measure (fraction of metric edge lengths in [1/√2, √2], fraction of quads
/// with every metric angle in [45°, 135°], min metric scaled Jacobian, irregular interior
/// vertices per quad), all measured in the unit metric, and whether each mesh is all-quad.
[[nodiscard]] BenchResult run_bench_distributions(const DistributionBenchOptions& opt,
                                                  const std::function<void(std::string_view)>& progress = {});

struct MpiBenchOptions {
  int grid = 4;      ///< grid × grid unit squares (≥ 16 patches at 4)
  double h = 0.012;  ///< isotropic size
  int repeats = 3;   ///< rounds of the P = 1 and P = n runs in turn; each row its fastest
};

/// The MPI speedup row: the grid model through run_mesh on a 1-rank sub-communicator of comm
/// and on comm itself. Collective over comm; the result is complete on rank 0.
[[nodiscard]] BenchResult run_bench_mpi(const MpiBenchOptions& opt, MPI_Comm comm,
                                        const std::function<void(std::string_view)>& progress = {});

struct SubpatchBenchOptions {
  double c = 0.0083;              ///< the cylinder case's c (0.0083: about 1M quads on its one patch)
  double subpatch_quads = 50000;  ///< PipelineOptions::subpatch_quads of the cut runs
  std::string dir = ".";          ///< where the cut runs' files are written (and compared)
  /// The cut runs are made this many times in turn (P = 1, 2, …, then again); each row is its
  /// fastest (the machine's speed drifts between rows; the first round warms every rank up).
  int repeats = 2;
};

/// Sub-patch decomposition (PipelineOptions::subpatch_quads) on the cylinder case's one patch,
/// through run_mesh: the patch whole at P = 1, cut at P = 1, then cut at P = 2 and P = 4 where
/// comm has the ranks (sub-communicators of its first ranks), and at P = 2 with the items dealt
/// beforehand (PipelineOptions::dynamic_dealing off), each cut run written to `dir` and
/// read back: whether the files are identical (nodes, quads, patch and curve tags); wall and
/// stage seconds, speed-up; each rank's share of the pieces; the speed-up predicted for
/// P = 2 … 64 from the measured seconds of each piece and the pipeline's dealing (the slowest
/// rank's sum plus the stitch); the quality of the cut patch against the whole one, and of the
/// seam band against the rest. Collective over comm; the result is complete on rank 0.
[[nodiscard]] BenchResult run_bench_subpatch(const SubpatchBenchOptions& opt, MPI_Comm comm,
                                             const std::function<void(std::string_view)>& progress = {});

namespace bench_detail {

/// A barrier over comm that waits without spinning (MPI_Ibarrier tested every millisecond):
/// a rank idle during another's timed run must not take the core time a spinning MPI_Barrier
/// takes from it on a small machine (on 2 cores it made a one-rank row 8 % slower).
void idle_barrier(MPI_Comm comm);

/// The figures of one method on one case.
struct MethodFigures {
  std::string method;  ///< "aniquad", "gmsh-0" … "gmsh-3"
  bool ran = false;
  std::string note;  ///< why it did not run
  QualityReport quality;
  double seconds = 0.0;  ///< conversion (aniquad: SMT + post; Gmsh: recombine (+ subdivide))
};

struct CaseRun {
  std::string label;
  long nt = 0;  ///< background triangles
  double s_curves = 0.0, s_background = 0.0, s_front = 0.0, s_fallback = 0.0, s_post = 0.0;
  MethodFigures aniquad;
  std::vector<MethodFigures> gmsh;  ///< algorithms 0–3
};

/// The quality report of a mesh without its per-element values (every bench row's measures).
[[nodiscard]] QualityReport quality_of(const Mesh& m);
/// The live triangles of a background mesh as Gmsh's input (nodes densely numbered by index).
void gmsh_input(const Mesh& bg, std::vector<Vec2>& pts, std::vector<std::array<int, 3>>& tris);
/// CPU seconds of the calling thread (the stages are serial; robust to a machine loaded by others).
[[nodiscard]] double cpu_now();
/// The time charged to Gmsh's recombination of (pts, tris) with algorithm alg: the smaller of
/// recombine()'s own wall time and the CPU time of the whole call, so that the comparison never
/// favours aniquad.
[[nodiscard]] GmshRecombineResult timed_gmsh_recombine(const std::vector<Vec2>& pts,
                                                       const std::vector<std::array<int, 3>>& tris, int alg,
                                                       double& seconds);

/// Gmsh's recombination of the background mesh bg of patch `patch_tag` as an aniquad::Mesh:
/// input nodes keep their data (where Gmsh left them in place), new nodes get xyz and M from
/// `metric`, new boundary nodes are classified on the curve of their boundary neighbours.
[[nodiscard]] Mesh mesh_from_gmsh(const Mesh& bg, const GmshRecombineResult& r, const PatchMetric& metric,
                                  int patch_tag);

/// The table of the comparison rows (winner of each figure marked) and its JSON.
[[nodiscard]] std::string format_cases(const std::vector<CaseRun>& runs);
[[nodiscard]] nlohmann::json cases_json(const std::vector<CaseRun>& runs);

struct SweepRow {
  int k = 0;
  double c = 0.0;
  long nt = 0, nq = 0, triangles_left = 0, inverted = 0;
  double s_background = 0.0, s_conversion = 0.0;
  long peak_rss_kb = 0;  ///< getrusage ru_maxrss after aniquad's row, before Gmsh's (a high-water mark)
  double s_gmsh0 = -1.0, s_gmsh1 = -1.0;  ///< Gmsh's recombination 0 / 1 on the same triangles (< 0: not run)
};

struct SweepOptions {
  int steps = 0;
  bool with_gmsh = true;
  long gmsh0_max_triangles = 300000;  ///< whole row
  long gmsh1_max_triangles = 25000;   ///< per patch (Blossom is super-linear)
  bool fast = false;                  ///< use_fast_preset
};

/// One pipeline's figures on one parameter set.
struct DistributionSample {
  bool ran = false;
  std::string note;  ///< why not
  long quads = 0, triangles = 0, inverted = 0;
  long bad_on_surface = 0;     ///< faces invalid on the surface (check_on_surface)
  double unit_edges = 0.0;     ///< fraction of metric edge lengths in [1/√2, √2]
  double angles_45_135 = 0.0;  ///< fraction of quads with every metric angle in [45°, 135°]
  double min_sj = 0.0;         ///< smallest metric scaled Jacobian of a quad
  double irregular_per_quad = 0.0;
};

struct DistributionCase {
  std::string name;
  std::vector<std::map<std::string, double>> params;  ///< per sample
  std::vector<std::string> methods;
  std::vector<std::vector<DistributionSample>> samples;  ///< [method][sample]
};

/// The parameter sets of the distribution bench for case `name`: scale on a uniform grid over
/// [1 − spread, 1 + spread] of its default, the case's own parameter on a golden-ratio sequence
/// over the same relative range. Deterministic.
[[nodiscard]] std::vector<std::map<std::string, double>> perturbed_parameters(const std::string& name,
                                                                              int samples, double spread,
                                                                              double cylinder_c);
[[nodiscard]] std::string format_distributions(const std::vector<DistributionCase>& cases,
                                               const DistributionBenchOptions& opt);
[[nodiscard]] nlohmann::json distributions_json(const std::vector<DistributionCase>& cases,
                                                const DistributionBenchOptions& opt);

/// c of sweep row k: 2^(−k/2) for the paper's 8 rows (k ≤ 7), then 2^(−3.5 − 0.6 (k − 7)).
[[nodiscard]] double sweep_c(int k);
/// The sweep rows, one case build + pipeline each; `progress` gets one line per row.
[[nodiscard]] std::vector<SweepRow> run_sweep(const SweepOptions& opt,
                                              const std::function<void(std::string_view)>& progress);
/// Least-squares slope of log t against log NQ over the rows with NQ ≥ min_nq (NaN if < 2).
[[nodiscard]] double fitted_exponent(const std::vector<SweepRow>& rows, bool conversion, long min_nq = 10000);
[[nodiscard]] std::string format_sweep(const std::vector<SweepRow>& rows);
[[nodiscard]] nlohmann::json sweep_json(const std::vector<SweepRow>& rows);

}  // namespace bench_detail
}  // namespace aniquad
