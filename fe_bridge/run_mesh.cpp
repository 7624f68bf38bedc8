// run_mesh(): the MPI driver. Every rank loads the model and discretises the curves (cheap,
// identical everywhere); patches are dealt to ranks by expected quad count (largest first,
// to the least loaded rank); each rank meshes its patches; the meshes then move to the rank
// that writes them — contiguous runs of patches in model order — so the file is the same
// whatever the number of ranks; io/ writes it collectively.
#include <algorithm>
#include <chrono>
#include <numeric>

#include "fe_bridge/api.hpp"
#include "fe_bridge/assemble.hpp"
#include "fe_bridge/errors.hpp"
#include "fe_bridge/mpi_pack.hpp"
#include "fe_bridge/mpi_util.hpp"
#include "fe_bridge/outputs.hpp"
#include "fe_bridge/patch_work.hpp"
#include "fe_bridge/report_util.hpp"
#include "mesher/gmsh/session.hpp"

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

}  // namespace

MeshReport run_mesh(const MeshJob& job, MPI_Comm comm,
                    const std::function<void(std::string_view)>& progress) {
  GmshSession session;
  const auto t0 = std::chrono::steady_clock::now();
  ModelAndMetric mm;
  collective(comm, [&] { mm = load_model(job); });
  const double seconds_model = seconds_since(t0);
  MeshReport report = run_mesh(job, mm, comm, progress);
  report.seconds_model = seconds_model;
  report.seconds_total += seconds_model;
  return report;
}

MeshReport run_mesh(const MeshJob& job, const ModelAndMetric& mm, MPI_Comm comm,
                    const std::function<void(std::string_view)>& progress,
                    const std::function<void(OutputMesh&)>& decorate) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  const int rank = mpi_rank(comm);
  const int size = mpi_size(comm);
  auto say = [&](const std::string& s) {
    if (progress && rank == 0) progress(s);
  };
  GmshSession session;
  MeshReport report;
  report.n_ranks = size;
  auto t0 = Clock::now();
  say(mm.description + ": " + std::to_string(mm.model.patches.size()) + " patches, " +
      std::to_string(mm.model.curves.size()) + " curves, metric: " + mm.metric->describe());
  t0 = Clock::now();
  CurveSet curves;
  collective(comm, [&] { curves = discretise_curves(mm.model, *mm.metric, job.pipeline.background); });
  report.seconds_curves = seconds_since(t0);
  report.parity_added = curves.parity_added;
  say("curves: " + std::to_string(curves.curves.size()) + " discretised, " +
      std::to_string(curves.parity_added.size()) + " got one more segment for parity");

  const auto n_patches = mm.model.patches.size();
  std::vector<double> cost(n_patches);
  collective(comm, [&] {
    for (std::size_t i = 0; i < n_patches; ++i)
      cost[i] = expected_quads(mm.model, mm.model.patches[i].tag, curves, *mm.metric);
  });
  const std::vector<int> owner = deal_patches(cost, size);

  // Mesh this rank's patches.
  std::vector<PatchWork> mine;
  collective(comm, [&] {
    for (std::size_t i = 0; i < n_patches; ++i) {
      if (owner[i] != rank) continue;
      PatchWork w = process_patch(mm.model, mm.model.patches[i].tag, curves, *mm.metric, job.pipeline);
      w.report.rank = rank;
      w.report.expected_quads = cost[i];
      finish_patch_report(w.report, w.mesh);
      mine.push_back(std::move(w));
    }
  });
  // Every rank learns every patch's report.
  Packer pk;
  pk.put(static_cast<std::uint64_t>(mine.size()));
  for (const PatchWork& w : mine) pack_report(pk, w.report);
  report.patches.resize(n_patches);
  for (const auto& bytes : allgather_bytes(comm, pk.bytes)) {
    Unpacker up(bytes.data(), bytes.size());
    const auto n = up.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < n; ++k) {
      PatchReport r = unpack_report(up);
      for (std::size_t i = 0; i < n_patches; ++i)
        if (mm.model.patches[i].tag == r.patch) report.patches[i] = std::move(r);
    }
  }
  // A stage takes as long as its slowest rank: the sum of that rank's patches.
  std::vector<double> bg(static_cast<std::size_t>(size), 0.0), quads(static_cast<std::size_t>(size), 0.0);
  for (const auto& p : report.patches) {
    bg[static_cast<std::size_t>(p.rank)] += p.seconds_background;
    quads[static_cast<std::size_t>(p.rank)] += p.seconds_quads;
    say(patch_line(p, job.pipeline.stage));
  }
  report.seconds_background = *std::max_element(bg.begin(), bg.end());
  report.seconds_quads = *std::max_element(quads.begin(), quads.end());
  finish_report(report);

  if (!job.output.empty()) {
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
  }
  report.seconds_total = seconds_since(t_start);
  return report;
}

}  // namespace aniquad
