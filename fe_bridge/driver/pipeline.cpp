#include "fe_bridge/driver/pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "fe_bridge/driver/mpi_pack.hpp"
#include "fe_bridge/driver/progress.hpp"
#include "fe_bridge/driver/report_util.hpp"
#include "mesher/core/stopwatch.hpp"

namespace aniquad {
namespace {

/// Largest expected work first, each to the least loaded rank; ties on patch order / rank.
std::vector<int> deal_patches(const std::vector<double>& cost, int n_ranks) {
  std::vector<int> order(cost.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cost[a] > cost[b]; });
  std::vector<double> load(static_cast<std::size_t>(n_ranks), 0.0);
  std::vector<int> owner(cost.size());
  for (int i : order) {
    const auto r = std::min_element(load.begin(), load.end()) - load.begin();
    owner[i] = static_cast<int>(r);
    load[r] += cost[i];
  }
  return owner;
}

/// Every rank's patch reports, in model order (every rank learns all).
std::vector<PatchReport> gather_reports(const Team& team, const std::vector<PatchWork>& mine,
                                        const CadModel& model) {
  Packer pk;
  pk.put(static_cast<std::uint64_t>(mine.size()));
  for (const PatchWork& w : mine) pack_report(pk, w.report);
  std::vector<PatchReport> out(model.patches.size());
  for (const auto& bytes : team.allgather(pk.bytes)) {
    Unpacker up(bytes.data(), bytes.size());
    const auto n = up.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < n; ++k) {
      PatchReport r = unpack_report(up);
      for (std::size_t i = 0; i < model.patches.size(); ++i)
        if (model.patches[i].tag == r.patch) out[i] = r;
    }
  }
  return out;
}

/// A stage takes as long as its slowest rank: the sum of that rank's patches.
template <class Seconds>
double slowest_rank(const std::vector<PatchReport>& patches, int n_ranks, Seconds seconds) {
  std::vector<double> per_rank(static_cast<std::size_t>(n_ranks), 0.0);
  for (const PatchReport& p : patches) per_rank[static_cast<std::size_t>(p.rank)] += seconds(p);
  return *std::max_element(per_rank.begin(), per_rank.end());
}

std::string on_ranks(std::size_t n_patches, int size) {
  return fmt::format("{} patches on {} rank{}", n_patches, size, size > 1 ? "s" : "");
}

}  // namespace

void check_job_size(const CadModel& model, const MetricField& metric, const PipelineOptions& opt) {
  const double limit = opt.max_quads > 0.0 ? opt.max_quads : default_max_quads();
  const JobSize js = estimate_job_size(model, metric);
  if (!(js.quads <= limit) || !(js.curve_segments <= limit))
    throw std::invalid_argument(
        fmt::format("the metric ({}) asks for about {:.3g} quads and {:.3g} curve segments, more than "
                    "--max-quads {:.3g}{}: "
                    "give a coarser metric or a larger --max-quads",
                    metric.describe(), js.quads, js.curve_segments, limit,
                    opt.max_quads > 0.0 ? "" : " (half of this machine's memory at 1500 bytes a quad)"));
}

StagesResult run_stages(const CadModel& model, const MetricField& metric, const PipelineOptions& opt,
                        const Team& team, const ProgressFn& progress) {
  const int rank = team.rank();
  const int size = team.size();
  auto say = [&](const ProgressEvent& e) {
    if (progress && rank == 0) progress(e);
  };
  StagesResult out;
  MeshReport& report = out.report;
  report.n_ranks = size;
  team.collective([&] { check_job_size(model, metric, opt); });

  say(stage_start("curves", fmt::format("{} curves", model.curves.size())));
  auto t0 = Clock::now();
  team.collective([&] { out.curves = discretise_curves(model, metric, opt.background); });
  report.seconds_curves = seconds_since(t0);
  report.parity_added = out.curves.parity_added;
  say(stage_done("curves", report.seconds_curves,
                 fmt::format("{} discretised, {} got one more segment for parity", out.curves.curves.size(),
                             out.curves.parity_added.size())));

  const auto n_patches = model.patches.size();
  std::vector<double> cost(n_patches);
  team.collective([&] {
    for (std::size_t i = 0; i < n_patches; ++i)
      cost[i] = expected_quads(model, model.patches[i].tag, out.curves, metric);
  });
  out.owner = deal_patches(cost, size);
  const bool quads = opt.stage == Stage::Quads;

  // Stage by stage over this rank's patches; rank 0 tells its own patches as they are done,
  // the other ranks' when every rank has done the stage.
  say(stage_start("background", on_ranks(n_patches, size)));
  std::vector<PatchWork>& mine = out.mine;
  team.collective([&] {
    for (std::size_t i = 0; i < n_patches; ++i) {
      if (out.owner[i] != rank) continue;
      PatchWork w = background_patch(model, model.patches[i].tag, out.curves, metric, opt.background);
      w.report.rank = rank;
      w.report.expected_quads = cost[i];
      say(background_event(w.report));
      mine.push_back(std::move(w));
    }
  });
  report.patches = gather_reports(team, mine, model);
  long n_triangles = 0;
  for (const PatchReport& p : report.patches) {
    if (p.rank != 0) say(background_event(p));
    n_triangles += p.n_background_triangles;
  }
  report.seconds_background =
      slowest_rank(report.patches, size, [](const PatchReport& p) { return p.seconds_background; });
  say(stage_done("background", report.seconds_background,
                 fmt::format("{} triangles (seconds: the slowest rank)", n_triangles),
                 {{"triangles", static_cast<double>(n_triangles)}}));

  if (quads) say(stage_start("quads", on_ranks(n_patches, size)));
  team.collective([&] {
    for (PatchWork& w : mine) {
      quads_patch(w, model, metric, opt);
      finish_patch_report(w.report, w.mesh, metric);
      if (quads) {
        say(quads_event(w.report));
        say(post_event(w.report));
      }
    }
  });
  report.patches = gather_reports(team, mine, model);
  if (quads)
    for (const PatchReport& p : report.patches)
      if (p.rank != 0) {
        say(quads_event(p));
        say(post_event(p));
      }
  report.seconds_quads =
      slowest_rank(report.patches, size, [](const PatchReport& p) { return p.seconds_quads; });
  finish_report(report);
  if (quads) {
    say(stage_done(
        "quads",
        slowest_rank(report.patches, size,
                     [](const PatchReport& p) { return p.smt.seconds_front + p.smt.seconds_fallback; }),
        fmt::format("{} quads, {} triangles left", report.quality.n_quads, report.quality.n_triangles),
        {{"quads", static_cast<double>(report.quality.n_quads)},
         {"triangles_left", static_cast<double>(report.quality.n_triangles)}}));
    say(stage_done(
        "post", slowest_rank(report.patches, size, [](const PatchReport& p) { return p.smt.seconds_post; }),
        "clean-up and smoothing"));
  }
  return out;
}

}  // namespace aniquad
