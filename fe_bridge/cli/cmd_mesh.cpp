// aniquad mesh / aniquad quality.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "fe_bridge/cli/cli.hpp"
#include "fe_bridge/cli/commands.hpp"
#include "fe_bridge/mpi_util.hpp"
#include "fe_bridge/planar.hpp"
#include "io/pictures.hpp"
#include "io/quality_report.hpp"
#include "io/read_mesh.hpp"

namespace aniquad::cli {

void print_summary(const MeshReport& report, const CommonArgs& common) {
  std::vector<io::PatchQuality> pq;
  for (const PatchReport& p : report.patches) pq.push_back({p.patch, p.quality});
  if (common.json) {
    nlohmann::json j;
    j["status"] = report.status == MeshStatus::Done ? "done" : "partial";
    j["message"] = report.message;
    j["ranks"] = report.n_ranks;
    j["quality"] = io::quality_json(pq);
    j["seconds"] = {{"model", report.seconds_model},           {"curves", report.seconds_curves},
                    {"background", report.seconds_background}, {"quads", report.seconds_quads},
                    {"write", report.seconds_write},           {"total", report.seconds_total}};
    j["parity_added"] = report.parity_added;
    j["files"] = report.files;
    std::cout << j.dump(2) << "\n";
    return;
  }
  if (common.quiet) return;
  std::cout << io::quality_table(pq);
  std::cout << fmt::format(
      "seconds: model {:.2f}, curves+parity {:.2f}, background {:.2f}, quads {:.2f}, write {:.2f}, total "
      "{:.2f} "
      "({} rank{})\n",
      report.seconds_model, report.seconds_curves, report.seconds_background, report.seconds_quads,
      report.seconds_write, report.seconds_total, report.n_ranks, report.n_ranks > 1 ? "s" : "");
  for (const std::string& f : report.files) std::cout << "wrote " << f << "\n";
  if (report.status == MeshStatus::Partial) std::cout << "PARTIAL: " << report.message << "\n";
}

int run_mesh_command(const MeshJob& job, const CommonArgs& common, MPI_Comm comm) {
  const bool root = mpi_rank(comm) == 0;
  auto progress = [&](std::string_view line) {
    if (!common.quiet && !common.json) std::cout << line << std::endl;
  };
  const MeshReport report = run_mesh(job, comm, progress);
  if (root) print_summary(report, common);
  return report.status == MeshStatus::Done ? Done : Partial;
}

int run_quality_command(const QualityArgs& args, const CommonArgs& common, MPI_Comm comm) {
  if (mpi_rank(comm) != 0) return Done;
  const OutputMesh m = io::read_h5_mesh(args.mesh);
  const QualityReport q = quality_of_output(m);
  if (common.json) {
    std::cout << io::quality_json(q).dump(2) << "\n";
  } else if (!common.quiet) {
    std::cout << io::quality_table({io::PatchQuality{0, q}});
  }
  if (args.picture) {
    const std::string png = args.mesh.substr(0, args.mesh.rfind('.')) + ".png";
    io::draw_mesh_quality(m, {}, png);
    if (!common.quiet && !common.json) std::cout << "wrote " << png << "\n";
  }
  return Done;
}

}  // namespace aniquad::cli
