#include "fe_bridge/cli/cli.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <new>

#include "fe_bridge/api.hpp"
#include "fe_bridge/cli/commands.hpp"
#include "fe_bridge/errors.hpp"
#include "fe_bridge/mpi_util.hpp"
#include "fe_bridge/outputs.hpp"

namespace aniquad::cli {
namespace {

std::map<std::string, double> parse_params(const std::vector<std::string>& kv) {
  std::map<std::string, double> out;
  for (const std::string& s : kv) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--param '" + s + "': expected NAME=VALUE");
    const std::string value = s.substr(eq + 1);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || value.empty())
      throw std::invalid_argument("--param '" + s + "': '" + value + "' is not a number");
    if (!std::isfinite(v)) throw std::invalid_argument("--param '" + s + "': '" + value + "' is not finite");
    out[s.substr(0, eq)] = v;
  }
  return out;
}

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

/// Metric options shared by mesh, convert and adapt.
struct MetricArgs {
  double iso = 0.0;
  std::vector<double> constant;
  std::string from;
  std::vector<std::string> fields;
  double complexity = 1000.0;
  std::string p = "2";
  double h_min = 0.0, h_max = 0.0, max_aniso = 1e3, gradation = 1.3, hausd = 0.0;

  void add_to(CLI::App& app, bool with_from) {
    app.add_option("--metric-iso", iso, "isotropic metric of size H")->check(CLI::PositiveNumber);
    app.add_option("--metric-const", constant, "constant metric M3D: xx,yy,zz,xy,yz,xz")
        ->expected(6)
        ->delimiter(',');
    if (with_from)
      app.add_option("--metric-from", from, "prior solution (.xdmf/.h5/.msh) for the error estimator");
    app.add_option("--field", fields, "solution field(s) the metric is built from (intersected)");
    app.add_option("--complexity", complexity, "target complexity N (about the number of quads)");
    app.add_option("--p", p, "Lp norm of the error: 1, 2 or inf");
    app.add_option("--hmin", h_min, "smallest size (0: automatic)");
    app.add_option("--hmax", h_max, "largest size (0: automatic)");
    app.add_option("--max-anisotropy", max_aniso, "largest size ratio at a node");
    app.add_option("--gradation", gradation, "size gradation (0: none)");
    app.add_option(
        "--hausd", hausd,
        "chord tolerance D: sizes from the geometry's principal curvatures, h = sqrt(8 D / |k|) "
        "in [--hmin, --hmax] (intersected with any other metric; a CAD file with no metric uses it "
        "with D = 1e-3 of the model's diagonal)");
  }
  MetricSpec spec() const {
    // CLI11 takes "nan" and "inf" for numbers (and --metric-iso nan was then silently not given).
    auto finite = [](const char* name, double v) {
      if (!std::isfinite(v))
        throw std::invalid_argument(std::string(name) + ": " + std::to_string(v) + " is not a finite number");
    };
    finite("--metric-iso", iso);
    for (const double v : constant) finite("--metric-const", v);
    finite("--complexity", complexity);
    finite("--hmin", h_min);
    finite("--hmax", h_max);
    finite("--max-anisotropy", max_aniso);
    finite("--gradation", gradation);
    finite("--hausd", hausd);
    MetricSpec m;
    int given = (iso > 0) + !constant.empty() + !from.empty();
    if (given > 1) throw std::invalid_argument("give one of --metric-iso, --metric-const, --metric-from");
    if (iso > 0) {
      m.kind = MetricSpec::Kind::Isotropic;
      m.h = iso;
    } else if (!constant.empty()) {
      m.kind = MetricSpec::Kind::Constant;
      for (int i = 0; i < 6; ++i)
        m.voigt[static_cast<std::size_t>(i)] = constant[static_cast<std::size_t>(i)];
    } else if (!from.empty()) {
      m.kind = MetricSpec::Kind::FromSolution;
      m.solution = from;
    }
    m.fields = fields;
    m.complexity = complexity;
    if (p == "inf" || p == "infinity")
      m.p = std::numeric_limits<double>::infinity();
    else
      m.p = std::stod(p);
    m.h_min = h_min;
    m.h_max = h_max;
    m.max_anisotropy = max_aniso;
    m.gradation = gradation;
    m.hausd = hausd;
    return m;
  }
};

constexpr const char* kTrustGeo =
    "run a .geo file's commands that reach the system (SystemCall, Exit, OnelabRun; refused by default)";

constexpr const char* kMaxQuads =
    "refuse a job estimated above this many quads or curve segments, before it allocates (0: half of the "
    "machine's memory at 1500 bytes a quad)";

}  // namespace

int run(const std::vector<std::string>& args, MPI_Comm comm) {
  std::vector<std::string> full{"aniquad"};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : full) argv.push_back(s.data());
  return run(static_cast<int>(argv.size()), argv.data(), comm);
}

int run(int argc, char** argv, MPI_Comm comm) {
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
  metric.add_to(*mesh, true);
  mesh->add_option("--stage", stage, "stop after: background | quads")
      ->check(CLI::IsMember({"background", "quads"}));
  SmtFlags smt;
  add_smt_flags(mesh, smt);
  mesh->add_option("-o,--output", job.output, "output file: OUT.h5 (+ OUT.xdmf) or OUT.msh")->required();
  mesh->add_flag("--picture", job.picture, "also OUT.png and the histograms of Fig. 23");
  mesh->add_flag("--trust-geo", job.trust_geo, kTrustGeo);
  mesh->add_option("--max-quads", job.pipeline.max_quads, kMaxQuads);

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
  conv_metric.add_to(*convert, true);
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
  ad_metric.add_to(*adapt, false);
  adapt->add_option("--geometry", ad.geometry,
                    "geometry file (default: the prior mesh's own boundary, planar)");
  add_smt_flags(adapt, ad.smt);
  adapt->add_option("-o,--output", ad.output, "output OUT.h5")->required();
  adapt->add_flag("--picture", ad.picture, "also OUT.png");
  adapt->add_flag("--trust-geo", ad.trust_geo, kTrustGeo);
  adapt->add_option("--max-quads", ad.max_quads, kMaxQuads);

  // ---- quality ----
  QualityArgs qa;
  auto* quality = app.add_subcommand("quality", "quality report of a mesh file written by aniquad");
  quality->footer(
      "Examples:\n  aniquad quality plate.h5 --picture\n  aniquad quality cyl.h5 --case cylinder --json\n"
      "  aniquad quality part.h5 --geometry part.step");
  quality->add_option("mesh", qa.mesh, "mesh (.h5 written by aniquad)")->required();
  quality->add_option("--case", qa.case_name,
                      "the built-in case the mesh was made on (curved patches measured in their CAD (u,v); "
                      "without it, in their tangent planes)");
  quality->add_option("--param", qa.params, "case parameter NAME=VALUE");
  quality->add_option("--geometry", qa.geometry,
                      "the geometry file the mesh was made on (curved patches measured in their CAD (u,v))");
  quality->add_flag("--trust-geo", qa.trust_geo, kTrustGeo);
  quality->add_flag("--picture", qa.picture, "also MESH.png");

  // ---- bench ----
  BenchArgs ba;
  auto* bench = app.add_subcommand(
      "bench", "benchmark table: cases, stages, quality, Gmsh's recombination on the same triangles");
  bench->footer(
      "Examples:\n  aniquad bench\n  aniquad bench --sweep 12 --case cylinder\n  aniquad bench --surfaces\n"
      "  aniquad bench --surfaces --corpus none");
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

  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == 0) {  // --help, --version
        if (root) app.exit(e);
        return Done;
      }
      if (root) std::cerr << "error: " << e.what() << "\n";
      return BadInput;
    }
    for (const auto& [cmd, out] :
         {std::pair{mesh, &job.output}, {convert, &conv.output}, {adapt, &ad.output}})
      if (cmd->parsed() && out->empty())
        throw std::invalid_argument("-o/--output: the file name is empty (nothing would be written)");
    if (mesh->parsed()) check_output_target(job.output, {geometry, metric.from});
    if (convert->parsed()) check_output_target(conv.output, {conv.input, conv.geometry, conv_metric.from});
    if (adapt->parsed()) check_output_target(ad.output, {ad.prior, ad.geometry});
    if (mesh->parsed()) {
      job.geometry = geometry;
      job.params = parse_params(params);
      job.metric = metric.spec();
      job.pipeline.stage = stage == "background" ? Stage::Background : Stage::Quads;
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
      ad.metric = ad_metric.spec();
      return run_adapt_command(ad, common, comm);
    }
    if (quality->parsed()) {
      qa.case_params = parse_params(qa.params);
      return run_quality_command(qa, common, comm);
    }
    if (bench->parsed()) return run_bench_command(ba, common, comm);
    return BadInput;
  } catch (const InternalError& e) {
    if (root) std::cerr << "error: internal error: " << e.what() << "\n";
    return Bug;
  } catch (const std::bad_alloc&) {
    if (root)
      std::cerr
          << "error: out of memory: the job needs more than this machine has (give a coarser metric, or a "
             "smaller --max-quads to be told before it starts)\n";
    return BadInput;
  } catch (const std::exception& e) {
    if (root) std::cerr << "error: " << e.what() << "\n";
    return BadInput;
  }
}

}  // namespace aniquad::cli
