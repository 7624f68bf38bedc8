#include "fe_bridge/report_util.hpp"

#include <fmt/format.h>

namespace aniquad {

std::string patch_line(const PatchReport& r, Stage stage) {
  std::string s = fmt::format("patch {:>4} (rank {}): {:>8} triangles in {:.2f} s", r.patch, r.rank,
                              r.n_background_triangles, r.seconds_background);
  if (stage == Stage::Quads)
    s += fmt::format(" -> {:>8} quads in {:.2f} s, {} triangles left{}", r.smt.n_quads, r.seconds_quads,
                     r.smt.n_triangles_left, r.smt.status == SmtStatus::Partial ? " (PARTIAL)" : "");
  return s;
}

}  // namespace aniquad
