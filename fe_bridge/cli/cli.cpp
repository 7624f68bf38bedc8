#include "fe_bridge/cli/cli.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <new>
#include <nlohmann/json.hpp>
#include <string_view>

#include "fe_bridge/api/api.hpp"
#include "fe_bridge/api/errors.hpp"
#include "fe_bridge/cli/commands.hpp"
#include "fe_bridge/cli/metric_args.hpp"
#include "fe_bridge/driver/mpi_util.hpp"
#include "fe_bridge/driver/outputs.hpp"
#include "io/read_mesh.hpp"

namespace aniquad::cli {
namespace {

void add_smt_flags(CLI::App* app, SmtFlags& f) {
  app->add_flag("--level", f.level, "base segments by the level criterion (a boundary layer of quads first)");
  app->add_flag("--no-transition-seams", f.no_transition_seams,
                "seam only segments of similar length (no transition seams)");
  app->add_flag("--front-splitting", f.front_splitting,
                "divide the merging front at narrow regions (Fig. 11; off by default, see SmtOptions)");
  app->add_flag("--post-every-run", f.post_every_run,
                "post-process both side-edge weight runs and keep the better (default: pick the better "
                "run first, post-process it alone)");
  app->add_flag("--fast", f.fast,
                "about twice as fast: one front run (side-edge weight 1.5) and area-weighted global "
                "smoothing instead of the energy optimiser (figures in README.md)");
}

constexpr const char* kTrustGeo =
    "run a .geo file's commands that reach the system (SystemCall, Exit, OnelabRun; refused by default)";

constexpr const char* kOrder =
    "geometry order of the quads: 1 (4 nodes) or 2 (9 nodes: edge and centre nodes on the CAD surface; "
    "XDMF Quadrilateral_9, Gmsh type 10)";
constexpr const char* kRefinements =
    "rounds of the last surface repair: the job meshed again with the sizes halved round the faces "
    "still invalid on the surface (0: none)";
constexpr const char* kSubpatch =
    "cut a patch expected above this many quads into sub-patches of about this many, meshed separately "
    "(on several ranks under mpirun) and stitched; the cut depends on the metric, never on the ranks "
    "(0: never; default 50000)";
constexpr const char* kDealing =
    "under mpirun: dynamic (default: each patch or piece taken by the rank free first, largest first) or "
    "static (dealt beforehand by expected quads); the mesh is the same either way";
constexpr const char* kMaxQuads =
    "refuse a job estimated above this many quads or curve segments, before it allocates (0: half of the "
    "machine's memory at 1500 bytes a quad)";

}  // namespace

int run(const std::vector<std::string>& args, MPI_Comm comm, std::string* error) {
  std::vector<std::string> full{"aniquad"};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : full) argv.push_back(s.data());
  return run(static_cast<int>(argv.size()), argv.data(), comm, error);
}

int run(int argc, char** argv, MPI_Comm comm, std::string* error) {
  const bool root = mpi_rank(comm) == 0;
  CLI::App app{
      "aniquad: full-quad anisotropic surface meshes for finite element solvers.\n"
      "Examples:\n"
      "  aniquad mesh --case plate --picture -o plate.h5\n"
      "  aniquad mesh --case cylinder --param c=0.35 --level -o cyl.h5\n"
      "  aniquad mesh part.step --metric-iso 0.5 -o part.h5\n"
      "  aniquad adapt prior.xdmf --field u --complexity 2000 -o adapted.h5\n"
      "  mpirun -np 2 aniquad mesh --case nozzle -o nozzle.h5",
      "aniquad"};
  app.set_version_flag("--version", version_string());
  app.require_subcommand(1);
  CommonArgs common;
  app.add_flag("--quiet,-q", common.quiet, "no progress output");
  app.add_flag("--json", common.json,
               "print a JSON summary on stdout and the progress as one JSON object per line on stderr");

  // ---- mesh ----
  MeshJob job;
  std::string geometry, stage = "quads";
  std::vector<std::string> params;
  MetricArgs metric;
  auto* mesh =
      app.add_subcommand("mesh", "geometry -> background triangles -> quads -> OUT.h5 + OUT.xdmf + report");
  mesh->footer(
      "Examples:\n  aniquad mesh --case plate --picture -o plate.h5\n"
      "  aniquad mesh --case wing --stage background -o wing_tri.msh\n"
      "  aniquad mesh model.brep --metric-const 100,400,1,0,0,0 -o model.h5");
  mesh->add_option("geometry", geometry, "geometry file (.step/.stp/.brep/.iges/.igs/.geo)");
  mesh->add_option("--case", job.case_name, "built-in case: cylinder, nozzle, plate, wing");
  mesh->add_option("--param", params, "case parameter NAME=VALUE (repeatable)");
  metric.add_to(*mesh, MetricArgs::Options::All);
  mesh->add_option("--stage", stage, "stop after: background | quads")
      ->check(CLI::IsMember({"background", "quads"}));
  SmtFlags smt;
  add_smt_flags(mesh, smt);
  mesh->add_option(
          "-o,--output", job.output,
          "output file: OUT.h5 (+ OUT.xdmf with its tag grids, OUT.mesh.xdmf) or OUT.msh (physical groups)")
      ->required();
  mesh->add_flag("--picture", job.picture, "also OUT.png and the histograms of Fig. 23");
  mesh->add_flag("--trust-geo", job.trust_geo, kTrustGeo);
  mesh->add_option("--max-quads", job.pipeline.max_quads, kMaxQuads)
      ->check(number_in(0.0, std::numeric_limits<double>::max()));
  mesh->add_option("--order", job.pipeline.order, kOrder)->check(CLI::IsMember({1, 2}));
  mesh->add_option("--subpatch-quads", job.pipeline.subpatch_quads, kSubpatch)
      ->check(number_in(0.0, std::numeric_limits<double>::max()));
  mesh->add_option("--surface-refinements", job.pipeline.surface_refinements, kRefinements)
      ->check(CLI::Range(0, 8));
  mesh->add_option_function<std::string>(
          "--dealing", [&job](const std::string& d) { job.pipeline.dynamic_dealing = d == "dynamic"; },
          kDealing)
      ->check(CLI::IsMember({"dynamic", "static"}));

  // ---- convert ----
  ConvertArgs conv;
  MetricArgs conv_metric;
  auto* convert =
      app.add_subcommand("convert", "convert a given background triangulation into quads, patch by patch");
  convert->footer(
      "Examples:\n  aniquad convert tri.msh --case plate -o quads.h5\n"
      "  aniquad mesh --case cylinder --stage background -o t.msh && aniquad convert t.msh --case cylinder "
      "-o q.h5\n"
      "  aniquad convert tri.msh --geometry part.step --metric-iso 0.5 -o quads.h5\n"
      "  aniquad convert tri.h5 --metric-iso 0.05 -o quads.h5");
  convert->add_option("triangles", conv.input, "triangles (.msh, or .h5 written by aniquad)")->required();
  convert->add_option("--case", conv.case_name,
                      "the built-in case the triangles were made on: its geometry (curved patches work in "
                      "their CAD (u,v)) and, without another metric option, its metric");
  convert->add_option("--param", conv.params, "case parameter NAME=VALUE");
  convert->add_option("--geometry", conv.geometry,
                      "the geometry file the triangles were made on (patch tags = its surface tags); "
                      "without --case or --geometry every patch must be planar");
  conv_metric.add_to(*convert, MetricArgs::Options::All);
  add_smt_flags(convert, conv.smt);
  convert->add_option("-o,--output", conv.output, "output OUT.h5")->required();
  convert->add_flag("--picture", conv.picture, "also OUT.png");
  convert->add_flag("--trust-geo", conv.trust_geo, kTrustGeo);

  // ---- adapt ----
  AdaptArgs ad;
  MetricArgs ad_metric;
  auto* adapt = app.add_subcommand(
      "adapt", "one step of the adaptive loop: prior solution -> metric -> quads, fields transferred");
  adapt->footer("Example:\n  aniquad adapt prior.xdmf --field u --complexity 2000 -o next.h5");
  adapt->add_option("prior", ad.prior, "prior solution (.xdmf/.h5/.msh)")->required();
  ad_metric.add_to(*adapt, MetricArgs::Options::EstimatorOnly);
  adapt->add_option("--geometry", ad.geometry,
                    "geometry file (default: the prior mesh's own boundary, planar)");
  add_smt_flags(adapt, ad.smt);
  adapt->add_option("-o,--output", ad.output, "output OUT.h5")->required();
  adapt->add_flag("--picture", ad.picture, "also OUT.png");
  adapt->add_flag("--trust-geo", ad.trust_geo, kTrustGeo);
  adapt->add_option("--max-quads", ad.max_quads, kMaxQuads)
      ->check(number_in(0.0, std::numeric_limits<double>::max()));
  adapt->add_option("--surface-refinements", ad.surface_refinements, kRefinements)->check(CLI::Range(0, 8));
  adapt->add_option("--order", ad.order, kOrder)->check(CLI::IsMember({1, 2}));
  adapt->add_option("--subpatch-quads", ad.subpatch_quads, kSubpatch)
      ->check(number_in(0.0, std::numeric_limits<double>::max()));
  adapt
      ->add_option_function<std::string>(
          "--dealing", [&ad](const std::string& d) { ad.dynamic_dealing = d == "dynamic"; }, kDealing)
      ->check(CLI::IsMember({"dynamic", "static"}));

  // ---- quality ----
  QualityArgs qa;
  auto* quality = app.add_subcommand("quality", "quality report of a mesh file written by aniquad");
  quality->footer(
      "Examples:\n  aniquad quality plate.h5 --picture\n  aniquad quality cyl.h5 --case cylinder --json\n"
      "  aniquad quality part.h5 --geometry part.step");
  quality->add_option("mesh", qa.mesh, "mesh (.h5 written by aniquad)")->required();
  quality->add_option(
      "--case", qa.case_name,
      "the built-in case the mesh was made on (curved patches measured in their CAD (u,v), "
      "those with a pole or apex in their tangent planes; without it, all in their tangent planes)");
  quality->add_option("--param", qa.params, "case parameter NAME=VALUE");
  quality->add_option("--geometry", qa.geometry, "the geometry file the mesh was made on (as --case)");
  quality->add_flag("--trust-geo", qa.trust_geo, kTrustGeo);
  quality->add_flag("--picture", qa.picture, "also MESH.png");

  // ---- info ----
  InfoArgs ia;
  auto* info = app.add_subcommand(
      "info", "a model's surfaces and curves with their tags and names, and its physical groups");
  info->footer("Examples:\n  aniquad info part.step\n  aniquad info --case plate --json");
  info->add_option("geometry", ia.geometry, "geometry file (.step/.stp/.brep/.iges/.igs/.geo)");
  info->add_option("--case", ia.case_name, "a built-in case instead of a file");
  info->add_option("--param", ia.params, "case parameter NAME=VALUE");
  info->add_flag("--trust-geo", ia.trust_geo, kTrustGeo);

  // ---- bench ----
  BenchArgs ba;
  auto* bench = app.add_subcommand(
      "bench", "benchmark table: cases, stages, quality, Gmsh's recombination on the same triangles");
  bench->footer(
      "Examples:\n  aniquad bench\n  aniquad bench --sweep 12 --case cylinder\n  aniquad bench --surfaces\n"
      "  aniquad bench --surfaces --corpus none\n  aniquad bench --distributions --samples 20\n"
      "  mpirun -np 2 aniquad bench --subpatch");
  bench->add_option("--case", ba.cases, "cases to run (default: plate wing nozzle cylinder)");
  bench->add_option("--sweep", ba.sweep, "cylinder sweep steps k (c = 2^(-k/2)), 0: none");
  bench->add_flag("--no-gmsh", ba.no_gmsh, "skip Gmsh's recombination");
  bench->add_flag("--fast", ba.fast, "aniquad's rows with the --fast preset of mesh/convert/adapt");
  bench->add_flag(
      "--mpi", ba.mpi,
      "only the MPI speedup model (4x4 squares) at P = 1 and P = size (mpirun -np 2 aniquad bench --mpi)");
  bench->add_flag(
      "--surfaces", ba.surfaces,
      "validity on the surface: closed-surface families and a CAD corpus at 1/40 and 1/80 of each "
      "diagonal");
  bench->add_option(
      "--corpus", ba.corpus,
      "with --surfaces: folders of CAD files (default: OpenCASCADE's samples; none: families only)");
  bench
      ->add_option("--surface-refinements", ba.surface_refinements,
                   "with --surfaces: every run with mesh's --surface-refinements N (default: its default, 4)")
      ->check(CLI::Range(0, 8));
  bench->add_option("--order", ba.order, "with --surfaces: every run with mesh's --order (1 or 2)")
      ->check(CLI::IsMember({1, 2}));
  bench->add_flag("--distributions", ba.distributions,
                  "quality as distributions over perturbed parameter sets (scale and the case's parameter "
                  "within 4 %), against Gmsh's all-quad pipelines (background at twice the size, simple or "
                  "Blossom recombination with and without its clean-up, subdivision)");
  bench->add_flag("--subpatch", ba.subpatch,
                  "sub-patch decomposition: the cylinder's one patch whole and cut, at P = 1, 2 (and 4) "
                  "(mpirun -np 2 aniquad bench --subpatch)");
  bench
      ->add_option("--c", ba.subpatch_options.c,
                   "with --subpatch: the cylinder's c (default 0.0083: ~1M quads)")
      ->check(number_in(1e-4, 10.0));
  bench
      ->add_option("--subpatch-quads", ba.subpatch_options.subpatch_quads,
                   "with --subpatch: the cut runs' --subpatch-quads (default 50000)")
      ->check(number_in(1.0, std::numeric_limits<double>::max()));
  bench->add_option("--dir", ba.subpatch_options.dir,
                    "with --subpatch: where the cut runs' files go (default .)");
  bench
      ->add_option("--repeat", ba.subpatch_options.repeats,
                   "with --subpatch: rounds of the cut runs, each row its fastest (default 2)")
      ->check(CLI::Range(1, 20));
  bench->add_option("--samples", ba.samples, "with --distributions: parameter sets per case (default 20)")
      ->check(CLI::Range(1, 1000));

  // Every failure is one line "error: …" on stderr (rank 0); with --json also an object
  // {"status": "error", "exit_code": N, "error": "…"} on stdout, so a script parsing stdout
  // always gets one.
  const bool json = common.json || std::any_of(argv, argv + argc,
                                               [](const char* a) { return std::string_view(a) == "--json"; });
  auto fail = [&](int code, std::string msg) {
    std::replace(msg.begin(), msg.end(), '\n', ' ');  // one line, whatever the library said
    if (error != nullptr) *error = msg;
    if (!root) return code;
    std::cerr << "error: " << msg << std::endl;
    if (json) {
      nlohmann::json j;
      j["status"] = "error";
      j["exit_code"] = code;
      j["error"] = msg;
      std::cout << j.dump() << std::endl;
    }
    return code;
  };
  // HDF5 can loop forever on a damaged file: a read of an input that outlives 5 s (+ 1 s per
  // 20 MB) ends the run with the usual line. Inputs are read before the outputs are staged
  // (the one read inside the stage, of the file just written, is not watched).
  io::set_read_time_limit(5.0, [fail](const std::string& msg) {
    std::cout.flush();
    fail(BadInput, msg);
    std::_Exit(BadInput);
  });
  struct Unset {
    Unset() = default;
    Unset(const Unset&) = delete;
    Unset& operator=(const Unset&) = delete;
    ~Unset() { io::set_read_time_limit(0.0, {}); }  // the handler refers to this call's locals
  } unset;
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == 0) {  // --help, --version
        if (root) app.exit(e);
        return Done;
      }
      return fail(BadInput, e.what());
    }
    for (const auto& [cmd, out] :
         {std::pair{mesh, &job.output}, {convert, &conv.output}, {adapt, &ad.output}})
      if (cmd->parsed() && out->empty())
        throw std::invalid_argument("-o/--output: the file name is empty (nothing would be written)");
    if (mesh->parsed()) check_output_target(job.output, {geometry, metric.bound.solution});
    if (convert->parsed())
      check_output_target(conv.output, {conv.input, conv.geometry, conv_metric.bound.solution});
    if (adapt->parsed()) check_output_target(ad.output, {ad.prior, ad.geometry});
    if (mesh->parsed()) {
      job.geometry = geometry;
      job.params = parse_params(params);
      job.metric = metric.spec();
      job.pipeline.stage = stage == "background" ? Stage::Background : Stage::Quads;
      if (job.pipeline.order == 2 && job.pipeline.stage == Stage::Background)
        throw std::invalid_argument("--order 2: the quads' option; --stage background writes triangles");
      smt.apply(job.pipeline.smt);
      for (int i = 0; i < argc; ++i) job.command_line += (i ? " " : "") + std::string(argv[i]);
      return run_mesh_command(job, common, comm);
    }
    if (convert->parsed()) {
      conv.metric = conv_metric.spec();
      conv.case_params = parse_params(conv.params);
      return run_convert_command(conv, common, comm);
    }
    if (adapt->parsed()) {
      ad.metric = ad_metric.spec(true);
      return run_adapt_command(ad, common, comm);
    }
    if (quality->parsed()) {
      qa.case_params = parse_params(qa.params);
      return run_quality_command(qa, common, comm);
    }
    if (info->parsed()) {
      ia.case_params = parse_params(ia.params);
      return run_info_command(ia, common, comm);
    }
    if (bench->parsed()) return run_bench_command(ba, common, comm);
    return BadInput;
  } catch (const InternalError& e) {
    return fail(Bug, std::string("internal error: ") + e.what());
  } catch (const std::bad_alloc&) {
    return fail(BadInput,
                "out of memory: the job needs more than this machine has (give a coarser metric, or a "
                "smaller --max-quads to be told before it starts)");
  } catch (const std::exception& e) {
    return fail(BadInput, e.what());
  }
}

}  // namespace aniquad::cli
