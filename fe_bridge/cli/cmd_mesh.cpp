// aniquad mesh / aniquad quality.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "fe_bridge/cli/cli.hpp"
#include "fe_bridge/cli/commands.hpp"
#include "fe_bridge/driver/mpi_util.hpp"
#include "fe_bridge/driver/report_util.hpp"
#include "fe_bridge/quality/output_quality.hpp"
#include "io/pictures.hpp"
#include "io/quality_report.hpp"
#include "io/read_mesh.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/load_geometry.hpp"
#include "mesher/gmsh/session.hpp"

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
    j["peak_rss_bytes"] = report.peak_rss_bytes;
    j["rank_item_seconds"] = report.rank_item_seconds;
    j["parity_added"] = report.parity_added;
    j["warnings"] = report.warnings;
    j["invalid_on_surface"] = nlohmann::json::array();
    for (const PatchReport& p : report.patches)
      for (const FaceDefect& d : p.surface.defects)
        j["invalid_on_surface"].push_back({{"patch", p.patch},
                                           {"face", d.face},
                                           {"at", {d.at.x(), d.at.y(), d.at.z()}},
                                           {"defect", to_string(d.what)},
                                           {"value", d.value}});
    if (report.complexity_asked > 0)
      j["complexity"] = {{"asked", report.complexity_asked},
                         {"quads", report.quads_obtained},
                         {"nodes", report.nodes_obtained},
                         {"scale", report.complexity_scale},
                         {"quads_first", report.quads_first},
                         {"quads_scaled", report.quads_scaled},
                         {"scaled_kept", report.scaled_kept},
                         {"scale_third", report.scale_third},
                         {"quads_third", report.quads_third},
                         {"kept", report.kept},
                         {"with_geometry", report.complexity_with_geometry}};
    j["patches"] = nlohmann::json::array();
    for (const PatchReport& p : report.patches) {
      nlohmann::json e = {{"patch", p.patch},
                          {"rank", p.rank},
                          {"expected_quads", p.expected_quads},
                          {"sub_patches", p.sub_patches}};
      if (p.sub_patches > 1) {
        e["seconds_seam"] = p.seconds_seam;
        for (const PatchReport::Piece& q : p.pieces)
          e["pieces"].push_back({{"rank", q.rank},
                                 {"expected_quads", q.expected_quads},
                                 {"seconds_background", q.seconds_background},
                                 {"seconds_quads", q.seconds_quads},
                                 {"quads", q.quads},
                                 {"repairs", q.repairs}});
        for (const auto& [name, g] : {std::pair{"seam", p.seam}, std::pair{"off_seam", p.off_seam}})
          e[name] = {{"quads", g.quads},   {"unit_edges", g.unit_edges}, {"a45", g.a45},
                     {"min_sj", g.min_sj}, {"mean_sj", g.mean_sj},       {"irregular", g.irregular}};
      }
      j["patches"].push_back(std::move(e));
    }
    j["files"] = report.files;
    std::cout << j.dump(2) << "\n";
    return;
  }
  // Warnings go to stderr even with --quiet: a job that ran but did not do what was asked.
  for (const std::string& w : report.warnings) std::cerr << "warning: " << w << std::endl;
  if (common.quiet) {  // exit 2 says it too, but a log must show why
    if (report.status == MeshStatus::Partial) std::cerr << "PARTIAL: " << report.message << std::endl;
    return;
  }
  std::cout << io::quality_table(pq);
  std::cout << fmt::format(
      "seconds: model {:.2f}, curves+parity {:.2f}, background {:.2f}, quads {:.2f}, write {:.2f}, total "
      "{:.2f} "
      "({} rank{})\n",
      report.seconds_model, report.seconds_curves, report.seconds_background, report.seconds_quads,
      report.seconds_write, report.seconds_total, report.n_ranks, report.n_ranks > 1 ? "s" : "");
  if (!report.peak_rss_bytes.empty()) {
    std::string ranks;
    for (std::size_t r = 0; r < report.peak_rss_bytes.size(); ++r)
      ranks += fmt::format("{}rank {} {:.2f} GB", r > 0 ? ", " : "", r, report.peak_rss_bytes[r] / 1e9);
    const long top = *std::max_element(report.peak_rss_bytes.begin(), report.peak_rss_bytes.end());
    // Per face of the output (quads, or the background's triangles with --stage background).
    const std::int64_t faces =
        report.quality.n_quads > 0 ? report.quality.n_quads : report.quality.n_triangles;
    std::cout << fmt::format("peak memory: {}", ranks);
    if (faces > 0)
      std::cout << fmt::format(" ({:.0f} bytes per {} on the largest, its fixed part included)",
                               static_cast<double>(top) / static_cast<double>(faces),
                               report.quality.n_quads > 0 ? "quad" : "triangle");
    std::cout << "\n";
  }
  if (report.rank_item_seconds.size() > 1) {
    const std::vector<double>& t = report.rank_item_seconds;
    std::string ranks;
    for (std::size_t r = 0; r < t.size(); ++r)
      ranks += fmt::format("{}rank {} {:.2f} s", r > 0 ? ", " : "", r, t[r]);
    std::cout << fmt::format("work items per rank: {} (idle while the slowest works: {:.1f} %)\n", ranks,
                             100 * report.idle_share());
  }
  for (const PatchReport& p : report.patches)
    if (p.sub_patches > 1) {
      std::set<int> ranks;
      for (const PatchReport::Piece& q : p.pieces) ranks.insert(q.rank);
      std::cout << fmt::format(
          "patch {}: cut into {} sub-patches on {} rank{}, stitched on rank {} in {:.2f} s; seam band {} "
          "quads "
          "(L.71-1.41 {:.1f}%, ang45-135 {:.1f}%, minSJ {:.3f}, irreg {:.1f}%), the rest {} quads ({:.1f}%, "
          "{:.1f}%, {:.3f}, {:.1f}%) in the (u,v) metric\n",
          p.patch, p.sub_patches, ranks.size(), ranks.size() == 1 ? "" : "s", p.rank, p.seconds_seam,
          p.seam.quads, 100 * p.seam.unit_edges, 100 * p.seam.a45, p.seam.min_sj, 100 * p.seam.irregular,
          p.off_seam.quads, 100 * p.off_seam.unit_edges, 100 * p.off_seam.a45, p.off_seam.min_sj,
          100 * p.off_seam.irregular);
    }
  if (report.complexity_asked > 0) {  // N = ∫√det M of the graded metric (adapt/adapt.hpp)
    std::cout << fmt::format(
        "complexity: asked N = {:g}, obtained {} quads ({:.2f} N) and {} nodes ({:.2f} N)",
        report.complexity_asked, report.quads_obtained,
        static_cast<double>(report.quads_obtained) / report.complexity_asked, report.nodes_obtained,
        static_cast<double>(report.nodes_obtained) / report.complexity_asked);
    if (report.complexity_with_geometry)
      std::cout << "; N counts the solution's metric alone (intersected with --hausd's, not corrected)";
    else if (report.complexity_scale != 1.0 && report.quads_scaled == 0)
      std::cout << fmt::format(
          "; the job again in the metric scaled by {:.4g} stopped (the warning says why)",
          report.complexity_scale);
    else if (report.complexity_scale != 1.0 && report.quads_third > 0)
      std::cout << fmt::format(
          "; meshed three times: {} quads, then {} in the metric scaled by {:.4g}, then {} scaled by {:.4g} "
          "({} "
          "kept)",
          report.quads_first, report.quads_scaled, report.complexity_scale, report.quads_third,
          report.scale_third,
          report.kept == 3   ? "the third"
          : report.kept == 2 ? "the second"
                             : "the first");
    else if (report.complexity_scale != 1.0)
      std::cout << fmt::format("; meshed twice: {} quads, then {} in the metric scaled by {:.4g} ({} kept)",
                               report.quads_first, report.quads_scaled, report.complexity_scale,
                               report.scaled_kept ? "the second" : "the first");
    std::cout << "\n";
  }
  for (const std::string& f : report.files) std::cout << "wrote " << f << "\n";
  if (report.status == MeshStatus::Partial) std::cout << "PARTIAL: " << report.message << "\n";
  std::cout << defect_lines(report.patches);
}

ProgressFn progress_printer(const CommonArgs& common, MPI_Comm comm) {
  if (common.quiet || mpi_rank(comm) != 0) return {};
  if (!common.json) return [](const ProgressEvent& e) { std::cerr << e.text << std::endl; };
  return [](const ProgressEvent& e) {
    nlohmann::json j;
    j["progress"] = e.stage;
    j["event"] = e.start ? "start" : e.patch >= 0 ? "patch" : "stage";
    if (e.patch >= 0) j["patch"] = e.patch, j["rank"] = e.rank;
    j["seconds"] = e.seconds;
    for (const auto& [k, v] : e.counts) j["counts"][k] = v;
    j["text"] = e.text;
    std::cerr << j.dump() << std::endl;
  };
}

int run_mesh_command(const MeshJob& job, const CommonArgs& common, MPI_Comm comm) {
  const bool root = mpi_rank(comm) == 0;
  const MeshReport report = run_mesh(job, comm, progress_printer(common, comm));
  if (root) print_summary(report, common);
  return report.status == MeshStatus::Done ? Done : Partial;
}

int run_quality_command(const QualityArgs& args, const CommonArgs& common, MPI_Comm comm) {
  if (mpi_rank(comm) != 0) return Done;
  GmshSession session;
  CadModel model;
  if (!args.case_name.empty() && !args.geometry.empty())
    throw std::invalid_argument("give --case or --geometry, not both");
  if (!args.case_name.empty()) model = make_case(args.case_name, args.case_params).model;
  if (!args.geometry.empty()) model = load_geometry(args.geometry, args.trust_geo);
  const bool with_model = !model.patches.empty();
  const OutputMesh m = io::read_h5_mesh(args.mesh, {.provenance = false});
  std::vector<io::PatchQuality> pq;
  for (const auto& [patch, q] : quality_of_output(m, with_model ? &model : nullptr)) pq.push_back({patch, q});
  if (common.json) {
    std::cout << io::quality_json(pq).dump(2) << "\n";
  } else if (!common.quiet) {
    std::cout << io::quality_table(pq);
  }
  if (args.picture) {
    const std::string png = args.mesh.substr(0, args.mesh.rfind('.')) + ".png";
    io::draw_mesh_quality(m, {}, png);
    if (!common.quiet && !common.json) std::cout << "wrote " << png << "\n";
  }
  return Done;
}

}  // namespace aniquad::cli
