#pragma once
// aniquad's public C++ API: what the `aniquad` command line does, as library calls on
// in-memory data, for an FE code that links aniquad instead of writing files.
//
//   CadModel + MetricField ──mesh_quads──► OutputMesh (global arrays) + MeshReport
//   MeshJob (case or file, metric spec, options, output) ──run_mesh──► files + MeshReport
//                                                         (api_mpi.hpp: it takes an MPI_Comm)
//
// This header needs no MPI headers: a serial user of mesh_quads includes it alone.
// Errors: std::invalid_argument / io::IoError / GmshError / adapt::AdaptError for bad
// input (one line naming the thing and the value); a patch that cannot be finished gives
// MeshStatus::Partial with the mesh still valid.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mesher/background/background.hpp"
#include "mesher/core/cad_model.hpp"
#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/metric_field.hpp"
#include "mesher/core/output_mesh.hpp"
#include "mesher/core/quality.hpp"
#include "mesher/core/surface_check.hpp"
#include "mesher/smt/smt.hpp"

namespace aniquad {

/// Where the metric comes from.
struct MetricSpec {
  enum class Kind { Case, Isotropic, Constant, FromSolution, Geometry };
  Kind kind = Kind::Case;
  double h = 0.1;                   ///< Isotropic: the size
  std::array<double, 6> voigt{};    ///< Constant: M3D as xx yy zz xy yz xz
  std::string solution;             ///< FromSolution: prior solution file (.xdmf/.h5/.msh)
  std::vector<std::string> fields;  ///< FromSolution: field names (metrics intersected)
  double complexity = 1000.0;       ///< FromSolution: target complexity N (the quads asked)
  /// FromSolution: when the quads obtained differ from N by more than this fraction, the job
  /// runs once more in the metric scaled by N / quads (0: never; nor with hausd, whose chord
  /// tolerance a scaling would break). The metric holds N after
  /// gradation; the SMT's quads average 0.9–1.1 metric units of area, which this corrects.
  double complexity_tol = 0.05;
  double p = 2.0;                   ///< FromSolution: Lp norm (1, 2 or inf)
  double h_min = 0.0, h_max = 0.0;  ///< FromSolution: size bounds (0 = automatic)
  double max_anisotropy = 300.0;    ///< FromSolution: largest size ratio (adapt::MetricOptions' why)
  double gradation = 1.3;           ///< FromSolution, Geometry: size gradation (≤ 0: none)
  /// Chord tolerance of the geometry's own curvature metric (fe_bridge/metric/geometry_metric.hpp),
  /// bounded by h_min / h_max: with Kind::Geometry the metric (0: 1e-3 of the model's
  /// diagonal), with another kind intersected with it (0: not used). A geometry file with no
  /// metric given is meshed with Kind::Geometry.
  double hausd = 0.0;
};

enum class Stage { Background, Quads };

/// Options of the meshing pipeline itself (the same for the API and the command line).
struct PipelineOptions {
  BackgroundOptions background;
  SmtOptions smt;
  Stage stage = Stage::Quads;
  /// A job whose metric asks for more quads or curve segments than this (estimate_job_size,
  /// before anything is allocated) is refused; 0: from the machine's memory (default_max_quads).
  double max_quads = 0.0;
  /// Rounds of the last surface repair (pipeline.hpp): the job meshed again with the sizes
  /// halved round the faces still invalid on the surface; 0: none.
  int surface_refinements = 4;
  /// Geometry order of the output quads: 1 (bilinear, 4 nodes) or 2 (9 nodes, the edge and
  /// centre nodes on the CAD surface; order2.hpp). Stage::Quads with a CAD model only.
  int order = 1;
  /// A patch whose expected quads (∫ √det M) exceed this is cut into sub-patches of at most
  /// about this many (subpatch.hpp), meshed and converted separately (on several ranks under
  /// MPI) and stitched; the pieces depend on the metric alone, never on the rank count. 0: never.
  double subpatch_quads = 50000.0;
  /// On more than one rank, the work items (patches and pieces) are taken by whichever rank is
  /// free first, largest expected quads first (the ranks' loads follow the real cost); false:
  /// dealt beforehand by expected quads alone (each rank's share known in advance). The result
  /// is the same either way.
  bool dynamic_dealing = true;
};

/// The largest job this machine's memory holds: half of its physical memory at 1500 bytes a
/// quad (the pipeline's peak, background and SMT together, measured at about 1 kB a quad).
[[nodiscard]] double default_max_quads();

/// One meshing job of the command line / batch runs.
struct MeshJob {
  std::string case_name;                 ///< built-in case, or
  std::string geometry;                  ///< a geometry file (.step/.brep/.iges/.geo)
  std::map<std::string, double> params;  ///< case parameter overrides
  MetricSpec metric;
  PipelineOptions pipeline;
  std::string output;        ///< OUT.h5 (also .msh); empty: nothing written
  bool picture = false;      ///< OUT.png (+ histograms) beside the output
  bool trust_geo = false;    ///< run a .geo's commands that reach the system (load_geometry)
  std::string command_line;  ///< provenance
};

enum class MeshStatus { Done, Partial };

struct PatchReport {
  int patch = -1;
  int rank = 0;  ///< rank that meshed it
  double expected_quads = 0.0;
  long n_background_triangles = 0;
  long n_surface_nodes = 0;  ///< final nodes not on a curve or CAD point
  long n_order2_nodes = 0;   ///< with order 2: the patch's own extra nodes (inner edges of quads, centres)
  SmtResult smt;             ///< default when stage == Background
  double seconds_background = 0.0;
  double seconds_quads = 0.0;
  QualityReport quality;  ///< of the patch's final mesh
  /// The final mesh checked on the surface (surface_check.hpp); face indices are the compacted
  /// patch mesh's. A defect left after the repairs makes the run Partial.
  SurfaceCheck surface;
  int repairs = 0;  ///< conversions re-run because the one before failed the surface check
  /// Pieces the patch was cut into (sub-patches, PipelineOptions::subpatch_quads), each meshed
  /// and converted on its own rank; 1: whole. Then rank is the rank that stitched them, the
  /// seconds are the pieces' sums and seconds_seam the stitch, the seam band's post-processing
  /// and the whole patch's surface check.
  int sub_patches = 1;
  double seconds_seam = 0.0;
  /// A stitched patch: each piece's rank, expected quads, seconds (stage 1, stage 2), quads and
  /// conversions re-run by the surface check (repairs).
  struct Piece {
    int rank = 0;
    double expected_quads = 0.0, seconds_background = 0.0, seconds_quads = 0.0;
    long quads = 0;
    int repairs = 0;
  };
  std::vector<Piece> pieces;
  /// A stitched patch: the figures of the quads in the band round the former cuts and of the
  /// others (in the patch's (u,v) metric): quads, fraction of their edges of metric length in
  /// [1/√2, √2], of quads with every metric angle in [45°, 135°], min and mean scaled
  /// Jacobian, fraction of their interior nodes not of valence 4.
  struct Region {
    long quads = 0;
    double unit_edges = 0.0, a45 = 0.0, min_sj = 0.0, mean_sj = 0.0, irregular = 0.0;
  };
  Region seam, off_seam;
};

struct MeshReport {
  MeshStatus status = MeshStatus::Done;
  std::string message;               ///< what is left when Partial
  std::vector<PatchReport> patches;  ///< model order
  QualityReport quality;             ///< all patches
  std::vector<int> parity_added;     ///< curves that got one more segment
  double seconds_model = 0.0, seconds_curves = 0.0, seconds_background = 0.0, seconds_quads = 0.0,
         seconds_write = 0.0, seconds_total = 0.0;
  int n_ranks = 1;
  /// Per rank: the process's peak resident memory in bytes when the job ended (getrusage; a
  /// high-water mark of the whole process, earlier jobs in it included). Filled by run_mesh.
  std::vector<long> peak_rss_bytes;
  /// Per rank: the seconds it spent on its work items (backgrounds and conversions of patches
  /// and pieces; under the dynamic dealing from its first ticket to the end of its last item,
  /// else its two stage loops), without the stitch; the spread is the dealing's imbalance.
  std::vector<double> rank_item_seconds;
  /// The ranks' idle share while the slowest of rank_item_seconds works: Σ (max − tᵣ) / (P max).
  [[nodiscard]] double idle_share() const;
  std::vector<std::string> files;     ///< written
  std::vector<std::string> warnings;  ///< e.g. the metric's (a constant field, N unreachable)
  /// A metric from a prior solution: the complexity N asked (0: none), and the quads and nodes
  /// the mesh got (the nodes of the corner mesh, each once).
  double complexity_asked = 0.0;
  long quads_obtained = 0, nodes_obtained = 0;
  /// When the first mesh was off by more than MetricSpec::complexity_tol: the factor the metric
  /// was scaled by for the second (1: meshed once), both meshes' quads, and whether the second
  /// was kept (nearer N and no worse on the surface).
  double complexity_scale = 1.0;
  long quads_first = 0, quads_scaled = 0;
  bool scaled_kept = false;
  /// When the second was still off by more than the tolerance: a third mesh in the metric scaled
  /// by scale_third (next_complexity_scale, from the two counts; 0: none) and its quads; kept
  /// says which of the meshes is written (1, 2 or 3: the nearest N, complete where one is).
  double scale_third = 0.0;
  long quads_third = 0;
  int kept = 1;
  /// The solution's metric was intersected with the geometry's (--hausd): not corrected.
  bool complexity_with_geometry = false;
};

/// One step of a long run, for progress output: a stage starting or done as a whole
/// (patch == -1), or done on one patch. Stages in order: "model", "curves", "background",
/// "quads" (the merging front and its fallback), "post" (clean-up and smoothing, run inside
/// each patch's conversion), "write"; convert has "chart" (nodes into (u,v)) in place of
/// "curves" and "background".
struct ProgressEvent {
  std::string stage;
  int patch = -1;      ///< the patch, or -1 for the whole stage
  int rank = 0;        ///< the rank that did it (patch events)
  bool start = false;  ///< the stage begins (then seconds and counts are 0)
  double seconds = 0.0;
  std::map<std::string, double> counts;  ///< e.g. "triangles", "quads", "triangles_left"
  std::string text;                      ///< the same as one human-readable line
  /// A callback written for lines (taking std::string_view) takes events too.
  operator std::string_view() const noexcept { return text; }  // NOLINT(google-explicit-constructor)
};
using ProgressFn = std::function<void(const ProgressEvent&)>;

/// A model with its metric field, ready to mesh.
struct ModelAndMetric {
  CadModel model;
  MetricFieldPtr metric;
  std::map<std::string, double> params;  ///< effective case parameters
  std::string description;
  std::vector<std::string> warnings;  ///< from building the metric; copied into the MeshReport
};

/// The metric of MetricSpec::Kind::FromSolution on a prior mesh: recovered Hessian of every
/// component of every field (quadratic fit), Lp-optimal metric with the target complexity,
/// intersection, complexity restored, gradation; stored on the prior mesh
/// (adapt::MeshMetricField). Throws adapt::AdaptError on bad fields or options. The
/// estimator's warnings (a field whose Hessian vanishes, N unreachable within the bounds) are
/// appended to `warnings` when given.
[[nodiscard]] MetricFieldPtr metric_from_solution(const FeMesh& mesh, const std::vector<NodalField>& fields,
                                                  const MetricSpec& spec,
                                                  std::vector<std::string>* warnings = nullptr);

/// The metric of a spec that is not Kind::Case (isotropic, constant, from a solution file).
[[nodiscard]] MetricFieldPtr make_metric(const MetricSpec& spec,
                                         std::vector<std::string>* warnings = nullptr);

/// Builds the model (built-in case or geometry file) and the metric of a job.
/// Needs Gmsh (holds its own session). Throws on bad input, naming it.
[[nodiscard]] ModelAndMetric load_model(const MeshJob& job);

/// The whole pipeline, serial and in memory: curves + parity, background triangles, SMT +
/// post-processing of every patch; returns the global arrays (model-order numbering, shared
/// curve nodes once) and the report. `progress` (optional) gets an event per stage (start and
/// done) and per patch and stage, as each is done.
struct QuadMesh {
  OutputMesh mesh;
  MeshReport report;
};
[[nodiscard]] QuadMesh mesh_quads(const CadModel& model, const MetricField& metric,
                                  const PipelineOptions& opt = {}, const ProgressFn& progress = {});

/// Program version string ("aniquad 0.1.0").
[[nodiscard]] std::string version_string();

}  // namespace aniquad
