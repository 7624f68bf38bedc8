// run_mesh(): the MPI driver. Every rank loads the model and discretises the curves (cheap,
// identical everywhere); patches are dealt to ranks by expected quad count (largest first,
// to the least loaded rank); each rank meshes its patches; the meshes then move to the rank
// that writes them — contiguous runs of patches in model order — so the file is the same
// whatever the number of ranks; io/ writes it collectively.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <numeric>

#include "fe_bridge/api_mpi.hpp"
#include "fe_bridge/assemble.hpp"
#include "fe_bridge/errors.hpp"
#include "fe_bridge/mpi_pack.hpp"
#include "fe_bridge/mpi_util.hpp"
#include "fe_bridge/outputs.hpp"
#include "fe_bridge/patch_work.hpp"
#include "fe_bridge/progress.hpp"
#include "fe_bridge/report_util.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {

/// Refuses a job larger than job.max_quads (or the machine's memory) before it allocates.
void check_job_size(const ModelAndMetric& mm, const PipelineOptions& opt) {
  const double limit = opt.max_quads > 0.0 ? opt.max_quads : default_max_quads();
  const JobSize js = estimate_job_size(mm.model, *mm.metric);
  if (!(js.quads <= limit) || !(js.curve_segments <= limit))
    throw std::invalid_argument(
        fmt::format("the metric ({}) asks for about {:.3g} quads and {:.3g} curve segments, more than "
                    "--max-quads {:.3g}{}: "
                    "give a coarser metric or a larger --max-quads",
                    mm.metric->describe(), js.quads, js.curve_segments, limit,
                    opt.max_quads > 0.0 ? "" : " (half of this machine's memory at 1500 bytes a quad)"));
}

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

/// Contiguous runs of patches (model order) per writing rank, balanced by quad count.
std::vector<int> writer_of(const std::vector<PatchReport>& reports, int n_ranks) {
  double total = 0.0;
  for (const auto& r : reports) total += 1.0 + r.quality.n_quads + r.quality.n_triangles;
  std::vector<int> w(reports.size());
  double acc = 0.0;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const double mid = acc + 0.5 * (1.0 + reports[i].quality.n_quads + reports[i].quality.n_triangles);
    w[i] = std::min(n_ranks - 1, static_cast<int>(mid / total * n_ranks));
    acc += 1.0 + reports[i].quality.n_quads + reports[i].quality.n_triangles;
  }
  return w;
}

/// Every rank's patch reports, in model order (every rank learns all).
std::vector<PatchReport> gather_reports(MPI_Comm comm, const std::vector<PatchWork>& mine,
                                        const CadModel& model) {
  Packer pk;
  pk.put(static_cast<std::uint64_t>(mine.size()));
  for (const PatchWork& w : mine) pack_report(pk, w.report);
  std::vector<PatchReport> out(model.patches.size());
  for (const auto& bytes : allgather_bytes(comm, pk.bytes)) {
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

}  // namespace

MeshReport run_mesh(const MeshJob& job, MPI_Comm comm, const ProgressFn& progress) {
  GmshSession session;
  const auto t0 = std::chrono::steady_clock::now();
  if (progress && mpi_rank(comm) == 0)
    progress(stage_start("model", job.case_name.empty() ? job.geometry : "case " + job.case_name));
  ModelAndMetric mm;
  collective(comm, [&] { mm = load_model(job); });
  const double seconds_model = seconds_since(t0);
  if (progress && mpi_rank(comm) == 0) progress(stage_done("model", seconds_model, ""));
  MeshReport report = run_mesh(job, mm, comm, progress);
  report.seconds_model = seconds_model;
  report.seconds_total += seconds_model;
  return report;
}

MeshReport run_mesh(const MeshJob& job, const ModelAndMetric& mm, MPI_Comm comm, const ProgressFn& progress,
                    const std::function<void(OutputMesh&)>& decorate) {
  const auto t_start = Clock::now();
  const int rank = mpi_rank(comm);
  const int size = mpi_size(comm);
  auto say = [&](const ProgressEvent& e) {
    if (progress && rank == 0) progress(e);
  };
  GmshSession session;
  MeshReport report;
  report.n_ranks = size;
  report.warnings = mm.warnings;
  collective(comm, [&] { check_job_size(mm, job.pipeline); });
  say(stage_info("model",
                 fmt::format("{}: {} patches, {} curves, metric: {}", mm.description, mm.model.patches.size(),
                             mm.model.curves.size(), mm.metric->describe())));
  say(stage_start("curves", fmt::format("{} curves", mm.model.curves.size())));
  auto t0 = Clock::now();
  CurveSet curves;
  collective(comm, [&] { curves = discretise_curves(mm.model, *mm.metric, job.pipeline.background); });
  report.seconds_curves = seconds_since(t0);
  report.parity_added = curves.parity_added;
  say(stage_done("curves", report.seconds_curves,
                 fmt::format("{} discretised, {} got one more segment for parity", curves.curves.size(),
                             curves.parity_added.size())));

  const auto n_patches = mm.model.patches.size();
  std::vector<double> cost(n_patches);
  collective(comm, [&] {
    for (std::size_t i = 0; i < n_patches; ++i)
      cost[i] = expected_quads(mm.model, mm.model.patches[i].tag, curves, *mm.metric);
  });
  const std::vector<int> owner = deal_patches(cost, size);
  const bool quads = job.pipeline.stage == Stage::Quads;

  // Stage by stage over this rank's patches; rank 0 tells its own patches as they are done,
  // the other ranks' when every rank has done the stage.
  say(stage_start("background",
                  fmt::format("{} patches on {} rank{}", n_patches, size, size > 1 ? "s" : "")));
  std::vector<PatchWork> mine;
  collective(comm, [&] {
    for (std::size_t i = 0; i < n_patches; ++i) {
      if (owner[i] != rank) continue;
      PatchWork w =
          background_patch(mm.model, mm.model.patches[i].tag, curves, *mm.metric, job.pipeline.background);
      w.report.rank = rank;
      w.report.expected_quads = cost[i];
      say(background_event(w.report));
      mine.push_back(std::move(w));
    }
  });
  report.patches = gather_reports(comm, mine, mm.model);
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

  if (quads)
    say(stage_start("quads", fmt::format("{} patches on {} rank{}", n_patches, size, size > 1 ? "s" : "")));
  collective(comm, [&] {
    for (PatchWork& w : mine) {
      quads_patch(w, mm.model, *mm.metric, job.pipeline);
      finish_patch_report(w.report, w.mesh, *mm.metric);
      if (quads) {
        say(quads_event(w.report));
        say(post_event(w.report));
      }
    }
  });
  report.patches = gather_reports(comm, mine, mm.model);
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

  if (!job.output.empty()) {
    say(stage_start("write", job.output));
    t0 = Clock::now();
    // Move every patch mesh to its writer.
    const std::vector<int> writer = writer_of(report.patches, size);
    std::vector<Mesh> to_write(n_patches);
    std::vector<std::vector<char>> outgoing(n_patches);
    std::vector<int> dest(n_patches, -1);
    for (PatchWork& w : mine) {
      std::size_t i = 0;
      while (mm.model.patches[i].tag != w.patch) ++i;
      if (writer[i] == rank) {
        to_write[i] = std::move(w.mesh);
      } else {
        Packer mp;
        pack_mesh(mp, w.mesh);
        outgoing[i] = std::move(mp.bytes);
        dest[i] = writer[i];
      }
    }
    std::vector<int> source(n_patches, -1);
    for (std::size_t i = 0; i < n_patches; ++i)
      if (writer[i] == rank && owner[i] != rank) source[i] = owner[i];
    exchange_bytes(comm, outgoing, dest, source, [&](std::size_t i, const std::vector<char>& bytes) {
      Unpacker up(bytes.data(), bytes.size());
      to_write[i] = unpack_mesh(up);
    });
    write_outputs(job, mm, curves, report, to_write, writer, comm, decorate);
    report.seconds_write = seconds_since(t0);
    if (rank == 0) report.files = output_files(job);
    say(stage_done("write", report.seconds_write, fmt::format("{} files", output_files(job).size())));
  }
  report.seconds_total = seconds_since(t_start);
  return report;
}

}  // namespace aniquad
