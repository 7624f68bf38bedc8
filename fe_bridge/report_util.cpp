#include "fe_bridge/report_util.hpp"

#include <fmt/format.h>

namespace aniquad {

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
      if (ds[i].what == Defect::Folded || ds[i].what == Defect::CollapsedEdge)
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
