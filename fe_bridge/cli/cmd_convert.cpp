// aniquad convert / aniquad adapt.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "fe_bridge/cli/cli.hpp"
#include "fe_bridge/cli/commands.hpp"
#include "fe_bridge/convert/convert.hpp"
#include "fe_bridge/driver/mpi_util.hpp"
#include "fe_bridge/driver/progress.hpp"
#include "fe_bridge/driver/report_util.hpp"
#include "fe_bridge/driver/staging.hpp"
#include "fe_bridge/metric/geometry_metric.hpp"
#include "fe_bridge/transfer/prior_domain.hpp"
#include "fe_bridge/transfer/solution_source.hpp"
#include "fe_bridge/transfer/transfer.hpp"
#include "io/pictures.hpp"
#include "io/quality_report.hpp"
#include "io/read_mesh.hpp"
#include "io/write_h5.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/core/input_file.hpp"
#include "mesher/gmsh/load_geometry.hpp"
#include "mesher/gmsh/msh_io.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad::cli {
namespace {

std::string stem(const std::string& out) {
  const std::filesystem::path p(out);
  return (p.parent_path() / p.stem()).string();
}

/// Background triangles from a .msh (Gmsh) or an aniquad .h5 (its /Background triangles); a
/// .msh's names and physical groups into `names`.
FeMesh read_triangles(const std::string& path, std::vector<ModelName>& names) {
  if (const std::string why = unreadable_reason(path); !why.empty())
    throw std::invalid_argument(path + ": " + why);
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".msh") {
    PriorSolution s = read_prior_solution(path);
    names = std::move(s.names);
    return std::move(s.mesh);
  }
  if (ext != ".h5")
    throw std::invalid_argument(path + ": unknown triangle format '" + ext + "' (expected .msh or .h5)");
  const OutputMesh m = io::read_h5_mesh(path, {.provenance = false});
  if (m.triangles.empty()) throw std::invalid_argument(path + ": no triangles in /Background");
  FeMesh fe;
  fe.nodes = m.nodes;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    fe.add_cell({m.triangles[t][0], m.triangles[t][1], m.triangles[t][2]});
    fe.cell_tags.push_back(m.triangle_patch.empty() ? 0 : m.triangle_patch[t]);
  }
  return fe;
}

}  // namespace

int run_convert_command(const ConvertArgs& args, const CommonArgs& common, MPI_Comm comm) {
  if (mpi_size(comm) > 1)
    throw std::invalid_argument("convert runs on one rank (use `aniquad mesh` under MPI)");
  GmshSession session;
  if (args.metric.kind == MetricSpec::Kind::Case && args.case_name.empty())
    throw std::invalid_argument(
        "convert needs a metric: --case NAME, --metric-iso, --metric-const or --metric-from");
  if (!args.case_name.empty() && !args.geometry.empty())
    throw std::invalid_argument("give --case or --geometry, not both");
  Case built;  // the case, built once: its geometry and, unless another is given, its metric
  if (!args.case_name.empty()) built = make_case(args.case_name, args.case_params);
  std::vector<std::string> warnings;
  const MetricFieldPtr metric =
      args.metric.kind == MetricSpec::Kind::Case ? built.metric : make_metric(args.metric, &warnings);
  CadModel model = std::move(built.model);
  if (!args.geometry.empty()) model = load_geometry(args.geometry, args.trust_geo);
  std::vector<ModelName> input_names;
  const FeMesh tris = read_triangles(args.input, input_names);
  ConvertOptions opt;
  opt.input_name = args.input;
  args.smt.apply(opt.smt);
  if (!model.patches.empty()) opt.model = &model;
  const ProgressFn progress = progress_printer(common, comm);
  auto say = [&](const ProgressEvent& e) {
    if (progress) progress(e);
  };
  const auto t_start = std::chrono::steady_clock::now();
  ConvertResult r = convert_triangles(tris, *metric, opt, progress);
  r.report.warnings = warnings;
  const double seconds_convert = seconds_since(t_start);
  say(stage_start("write", args.output));
  const auto t_write = std::chrono::steady_clock::now();
  r.mesh.attributes = {{"program", version_string()}, {"input", args.input}, {"metric", metric->describe()}};
  // The patches are the input's surfaces (cell tags): their names and physical surface groups
  // travel; its curve names do not (without a model the edges carry patch tags, not curves).
  if (opt.model != nullptr) {
    r.mesh.names = opt.model->names;
  } else {
    for (const ModelName& n : input_names)
      if (n.dim == 2) r.mesh.names.push_back(n);
  }
  if (opt.model != nullptr)
    r.mesh.attributes["geometry"] = args.geometry.empty() ? "case " + args.case_name : args.geometry;
  const bool msh = std::filesystem::path(args.output).extension() == ".msh";
  r.report.files = {args.output};
  if (!msh)
    r.report.files.insert(r.report.files.end(),
                          {io::xdmf_path_for(args.output), io::mesh_xdmf_path_for(args.output)});
  r.report.files.push_back(stem(args.output) + ".quality.json");
  if (args.picture) r.report.files.push_back(stem(args.output) + ".png");
  OutputStage stage(r.report.files, comm);  // all files, or none changed
  stage.write([&] {
    if (msh)
      write_msh(r.mesh, stage.path(args.output));
    else
      io::write_h5(r.mesh, stage.path(args.output));
    std::vector<io::PatchQuality> pq;
    for (const PatchReport& p : r.report.patches) pq.push_back({p.patch, p.quality});
    io::write_quality_json(pq, stage.path(stem(args.output) + ".quality.json"));
    if (args.picture) io::draw_mesh_quality(r.mesh, {}, stage.path(stem(args.output) + ".png"));
  });
  stage.commit();
  r.report.seconds_write = seconds_since(t_write);
  r.report.seconds_total = seconds_convert + r.report.seconds_write;
  say(stage_done("write", r.report.seconds_write, fmt::format("{} files", r.report.files.size())));
  print_summary(r.report, common);
  return r.report.status == MeshStatus::Done ? Done : Partial;
}

int run_adapt_command(const AdaptArgs& args, const CommonArgs& common, MPI_Comm comm) {
  GmshSession session;
  const PriorSolution prior = read_prior_solution(args.prior);
  MetricSpec spec = args.metric;
  spec.kind = MetricSpec::Kind::FromSolution;
  spec.solution = args.prior;
  ModelAndMetric mm;
  collective(comm, [&] {
    mm.metric = metric_from_prior(prior, spec, &mm.warnings);
    mm.model =
        args.geometry.empty() ? prior_domain(prior.mesh) : load_geometry(args.geometry, args.trust_geo);
    mm.description = args.geometry.empty() ? "domain of " + args.prior : "geometry " + args.geometry;
    // --hausd: the geometry's curvature sizes too, as `mesh --metric-from` intersects them.
    if (spec.hausd > 0.0)
      mm.metric = intersect_fields(mm.metric, geometry_metric_of(mm.model, spec, args.max_quads));
  });
  MeshJob job;
  job.geometry = args.geometry.empty() ? args.prior : args.geometry;
  job.metric = spec;
  job.output = args.output;
  job.pipeline.max_quads = args.max_quads;
  job.pipeline.surface_refinements = args.surface_refinements;
  job.pipeline.order = args.order;
  job.pipeline.subpatch_quads = args.subpatch_quads;
  job.pipeline.dynamic_dealing = args.dynamic_dealing;
  job.picture = args.picture;
  args.smt.apply(job.pipeline.smt);
  const FieldTransfer transfer(prior.mesh);
  auto decorate = [&](OutputMesh& out) {
    // Every prior field, interpolated at the new nodes (a warm start for the next solve).
    std::vector<NodalField> user;
    for (const NodalField& f : prior.fields)
      if (f.name != "metric") user.push_back(f);
    out.node_fields = transfer.transfer(user, out.nodes);
  };
  const MeshReport report = run_mesh(job, mm, comm, progress_printer(common, comm), decorate);
  if (mpi_rank(comm) == 0) print_summary(report, common);
  return report.status == MeshStatus::Done ? Done : Partial;
}

}  // namespace aniquad::cli
