#pragma once
// The subcommands of the command line, each parsed into its arguments struct.
#include <mpi.h>

#include <map>
#include <string>
#include <vector>

#include "fe_bridge/api/api_mpi.hpp"
#include "fe_bridge/bench/bench.hpp"

namespace aniquad::cli {

struct CommonArgs {
  bool quiet = false;
  bool json = false;
};

/// The SMT's user-selectable options, common to mesh, convert and adapt.
struct SmtFlags {
  bool level = false;                ///< base segments by the level criterion (Fig. 17)
  bool no_transition_seams = false;  ///< seams only between segments of similar length
  bool front_splitting = false;      ///< merging-front splitting at narrow regions (Fig. 11)
  bool post_every_run = false;       ///< post-process every side-weight run before picking
  bool fast = false;                 ///< use_fast_preset: one front run, area-weighted global smoothing
  void apply(SmtOptions& o) const {
    if (fast) use_fast_preset(o);
    if (level) o.selection = BaseSelection::Level;
    if (no_transition_seams) o.transition_seams = false;
    if (front_splitting) o.front_splitting = true;
    if (post_every_run) o.pick_before_post = false;
  }
};

struct ConvertArgs {
  std::string input, output, case_name, geometry;
  bool trust_geo = false;
  std::vector<std::string> params;
  std::map<std::string, double> case_params;
  MetricSpec metric;
  SmtFlags smt;
  bool picture = false;
};

struct AdaptArgs {
  std::string prior, geometry, output;
  MetricSpec metric;  ///< kind is set to FromSolution with prior as the solution
  SmtFlags smt;
  bool picture = false;
  bool trust_geo = false;
  double max_quads = 0.0;                                    ///< PipelineOptions::max_quads
  int surface_refinements = 4;                               ///< PipelineOptions::surface_refinements
  int order = 1;                                             ///< PipelineOptions::order
  double subpatch_quads = PipelineOptions{}.subpatch_quads;  ///< PipelineOptions::subpatch_quads
  bool dynamic_dealing = true;                               ///< PipelineOptions::dynamic_dealing
};

struct QualityArgs {
  std::string mesh, case_name, geometry;
  bool trust_geo = false;
  std::vector<std::string> params;
  std::map<std::string, double> case_params;
  bool picture = false;
};

struct InfoArgs {
  std::string geometry, case_name;
  bool trust_geo = false;
  std::vector<std::string> params;
  std::map<std::string, double> case_params;
};

struct BenchArgs {
  std::vector<std::string> cases;
  int sweep = 0;
  bool no_gmsh = false;
  bool fast = false;                ///< aniquad's rows with use_fast_preset
  bool mpi = false;                 ///< only the MPI speedup model (run under mpirun)
  bool surfaces = false;            ///< validity on the surface: families and CAD corpus
  std::vector<std::string> corpus;  ///< with surfaces: CAD folders (default: OpenCASCADE's samples; none)
  int surface_refinements = -1;     ///< with surfaces: the mesh option's value (−1: its default)
  int order = 1;                    ///< with surfaces: the mesh option's --order
  bool distributions = false;       ///< quality over perturbed parameter sets, Gmsh's all-quad pipelines
  int samples = 20;                 ///< with distributions: parameter sets per case
  bool subpatch = false;            ///< sub-patch decomposition on the cylinder (run under mpirun)
  SubpatchBenchOptions subpatch_options;
};

int run_mesh_command(const MeshJob& job, const CommonArgs& common, MPI_Comm comm);
int run_convert_command(const ConvertArgs& args, const CommonArgs& common, MPI_Comm comm);
int run_adapt_command(const AdaptArgs& args, const CommonArgs& common, MPI_Comm comm);
int run_quality_command(const QualityArgs& args, const CommonArgs& common, MPI_Comm comm);
int run_info_command(const InfoArgs& args, const CommonArgs& common, MPI_Comm comm);
int run_bench_command(const BenchArgs& args, const CommonArgs& common, MPI_Comm comm);

/// The progress printer of the meshing commands: one line per event on stderr (rank 0), a
/// JSON object per line with --json, nothing with --quiet.
[[nodiscard]] ProgressFn progress_printer(const CommonArgs& common, MPI_Comm comm);

/// The summary every meshing command prints: the quality table, timings, files.
void print_summary(const MeshReport& report, const CommonArgs& common);

}  // namespace aniquad::cli
