#include "fe_bridge/driver/report_util.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>

#include "fe_bridge/api/errors.hpp"
#include "fe_bridge/driver/assemble.hpp"
#include "fe_bridge/driver/patch_work.hpp"
#include "fe_bridge/quality/output_quality.hpp"

namespace aniquad {

std::string version_string() {
  return "aniquad 0.1.0";
}

void finish_patch_report(PatchReport& r, const Mesh& mesh, const MetricField& metric,
                         std::span<const std::int64_t> node_ids, bool with_quality,
                         std::vector<double>* face_sj) {
  if (with_quality) {
    r.quality = on_patch(r.patch, [&] {
      return patch_quality_on_surface(mesh, r.patch, metric, node_ids, face_sj != nullptr);
    });
    std::vector<double> sj = take_face_values(r.quality);  // the report travels between ranks
    if (face_sj != nullptr) *face_sj = std::move(sj);
  }
  const PatchCounts counts = count_patch(mesh);
  r.n_surface_nodes = counts.surface_nodes;
  r.n_order2_nodes = counts.order2_nodes;
  if (r.smt.status == SmtStatus::InvalidInput)
    throw InternalError("patch " + std::to_string(r.patch) + ": " + r.smt.message);
}

double MeshReport::idle_share() const {
  if (rank_item_seconds.empty()) return 0.0;
  const double top = *std::max_element(rank_item_seconds.begin(), rank_item_seconds.end());
  double idle = 0.0;
  for (const double t : rank_item_seconds) idle += top - t;
  return idle / std::max(1e-12, top * static_cast<double>(rank_item_seconds.size()));
}

double default_max_quads() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const double bytes = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
  return 0.5 * bytes / 1500.0;
}

void finish_report(MeshReport& report) {
  report.quality = QualityReport{};
  std::string left;
  for (const PatchReport& p : report.patches) {
    combine(report.quality, p.quality);
    if (p.smt.status == SmtStatus::Partial)
      left +=
          (left.empty() ? "" : "; ") + std::string("patch ") + std::to_string(p.patch) + ": " + p.smt.message;
    if (!p.surface.ok())
      left += fmt::format("{}patch {}: {} faces invalid on the surface ({})", left.empty() ? "" : "; ",
                          p.patch, p.surface.n_bad_faces(), p.surface.summary());
  }
  report.status = left.empty() ? MeshStatus::Done : MeshStatus::Partial;
  report.message = left;
}

void add_curved_defects(MeshReport& report, const std::vector<CurvedDefect>& curved) {
  const auto n_straightened =
      std::count_if(curved.begin(), curved.end(), [](const CurvedDefect& d) { return d.straightened; });
  const auto n_curve_edges =
      std::count_if(curved.begin(), curved.end(), [](const CurvedDefect& d) { return d.patch < 0; });
  if (n_straightened > 0)
    report.warnings.push_back(
        fmt::format("order 2: {} quads were folded with their edge and centre nodes on the surface; their "
                    "inner edges{} were "
                    "straightened (those nodes are on the chords, off the surface)",
                    n_straightened - n_curve_edges,
                    n_curve_edges > 0 ? fmt::format(" and {} curve edges", n_curve_edges) : std::string()));
  if (static_cast<std::size_t>(n_straightened) == curved.size()) return;
  for (const CurvedDefect& d : curved)
    for (PatchReport& p : report.patches)
      if (d.patch >= 0 && p.patch == d.patch && !d.straightened) {
        p.surface.defects.push_back({static_cast<int>(d.quad), Defect::CurvedFolded, d.at, d.jacobian});
        ++p.surface.n_by_kind[static_cast<std::size_t>(Defect::CurvedFolded)];
      }
  finish_report(report);  // folded second-order quads: the run is partial
}

std::string defect_lines(const std::vector<PatchReport>& patches, std::size_t max_lines) {
  std::string s;
  std::size_t n = 0;  // faces
  for (const PatchReport& p : patches) {
    const auto& ds = p.surface.defects;
    for (std::size_t i = 0; i < ds.size(); ++i) {
      const bool first = i == 0 || ds[i].face != ds[i - 1].face;
      if (first && n++ < max_lines)
        s += fmt::format("invalid on the surface: patch {} face {} at ({:.6g}, {:.6g}, {:.6g}):", p.patch,
                         ds[i].face, ds[i].at.x(), ds[i].at.y(), ds[i].at.z());
      if (n > max_lines) continue;
      s += fmt::format("{} {}", first ? "" : ",", to_string(ds[i].what));
      if (ds[i].what == Defect::Folded || ds[i].what == Defect::CollapsedEdge ||
          ds[i].what == Defect::CurvedFolded)
        s += fmt::format(" ({:.3g})", ds[i].value);
      if (i + 1 == ds.size() || ds[i + 1].face != ds[i].face) s += "\n";
    }
  }
  if (n > max_lines) s += fmt::format("... and {} more faces\n", n - max_lines);
  return s;
}

std::string patch_line(const PatchReport& r, Stage stage) {
  std::string s = fmt::format("patch {:>4} (rank {}): {:>8} triangles in {:.2f} s", r.patch, r.rank,
                              r.n_background_triangles, r.seconds_background);
  if (stage == Stage::Quads)
    s += fmt::format(" -> {:>8} quads in {:.2f} s, {} triangles left{}", r.smt.n_quads, r.seconds_quads,
                     r.smt.n_triangles_left, r.smt.status == SmtStatus::Partial ? " (PARTIAL)" : "");
  return s;
}

}  // namespace aniquad
