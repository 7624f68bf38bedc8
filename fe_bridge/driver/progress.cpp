#include "fe_bridge/driver/progress.hpp"

#include <fmt/format.h>

namespace aniquad {
namespace {

ProgressEvent patch_event(const char* stage, const PatchReport& r, double seconds, const std::string& what,
                          std::map<std::string, double> counts) {
  ProgressEvent e;
  e.stage = stage;
  e.patch = r.patch;
  e.rank = r.rank;
  e.seconds = seconds;
  e.counts = std::move(counts);
  e.text = fmt::format("{:<10} patch {:>4} (rank {}): {} in {:.2f} s", stage, r.patch, r.rank, what, seconds);
  return e;
}

}  // namespace

ProgressEvent stage_start(const std::string& stage, const std::string& what) {
  ProgressEvent e;
  e.stage = stage;
  e.start = true;
  e.text = fmt::format("{:<10} start: {}", stage, what);
  return e;
}

ProgressEvent stage_done(const std::string& stage, double seconds, const std::string& what,
                         std::map<std::string, double> counts) {
  ProgressEvent e;
  e.stage = stage;
  e.seconds = seconds;
  e.counts = std::move(counts);
  e.text = fmt::format("{:<10} done in {:.2f} s{}{}", stage, seconds, what.empty() ? "" : ": ", what);
  return e;
}

ProgressEvent stage_info(const std::string& stage, const std::string& what) {
  ProgressEvent e;
  e.stage = stage;
  e.text = fmt::format("{:<10} {}", stage, what);
  return e;
}

ProgressEvent background_event(const PatchReport& r) {
  return patch_event("background", r, r.seconds_background,
                     fmt::format("{} triangles", r.n_background_triangles),
                     {{"triangles", static_cast<double>(r.n_background_triangles)}});
}

ProgressEvent quads_event(const PatchReport& r) {
  return patch_event("quads", r, r.smt.seconds_front + r.smt.seconds_fallback,
                     fmt::format("{} quads, {} triangles left{}", r.smt.n_quads, r.smt.n_triangles_left,
                                 r.smt.status == SmtStatus::Partial ? " (PARTIAL)" : ""),
                     {{"quads", r.smt.n_quads}, {"triangles_left", r.smt.n_triangles_left}});
}

ProgressEvent post_event(const PatchReport& r) {
  return patch_event("post", r, r.smt.seconds_post, "clean-up and smoothing", {});
}

}  // namespace aniquad
