// run_mesh(): the MPI driver. Every rank loads the model; the pipeline (pipeline.hpp) runs on
// the communicator's ranks; the meshes then move to the rank that writes them — contiguous
// runs of patches in model order — so the file is the same whatever the number of ranks; io/
// writes it collectively.
#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>
#include <string>

#include "fe_bridge/api/api_mpi.hpp"
#include "fe_bridge/api/complexity_count.hpp"
#include "fe_bridge/api/errors.hpp"
#include "fe_bridge/driver/assemble.hpp"
#include "fe_bridge/driver/mpi_pack.hpp"
#include "fe_bridge/driver/mpi_util.hpp"
#include "fe_bridge/driver/outputs.hpp"
#include "fe_bridge/driver/patch_work.hpp"
#include "fe_bridge/driver/pipeline.hpp"
#include "fe_bridge/driver/progress.hpp"
#include "fe_bridge/driver/report_util.hpp"
#include "mesher/cases/basic_metrics.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {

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
  const MpiTeam team(comm);
  say(stage_info("model",
                 fmt::format("{}: {} patches, {} curves, metric: {}", mm.description, mm.model.patches.size(),
                             mm.model.curves.size(), mm.metric->describe())));
  StagesResult stages = run_stages(mm.model, *mm.metric, job.pipeline, team, progress);
  // --complexity N asks for N quads: the metric holds N, the SMT's quads are a little larger or
  // smaller than a metric unit; off by more than the tolerance, the job runs once more in the
  // metric scaled by N / quads, and a third time when still off (the same on every rank: the
  // count is global).
  const bool counted =
      job.metric.kind == MetricSpec::Kind::FromSolution && job.pipeline.stage == Stage::Quads;
  // With --hausd the metric is the solution's intersected with the geometry's: scaling it would
  // break the chord tolerance, so N then counts the solution's metric alone, uncorrected.
  const bool correctable = counted && !(job.metric.hausd > 0.0);
  const double first_quads = static_cast<double>(stages.report.quality.n_quads);
  const double scale =
      correctable ? complexity_correction(job.metric.complexity, first_quads, job.metric.complexity_tol)
                  : 1.0;
  if (scale != 1.0)
    say(stage_info("quads", fmt::format("{:.0f} quads for N = {:g} ({:.2f} N): the job again in the metric "
                                        "scaled by {:.4g}",
                                        first_quads, job.metric.complexity,
                                        first_quads / job.metric.complexity, scale)));
  std::size_t kept = 0;
  const std::vector<CountTry> tries = correct_count(
      job.metric.complexity, correctable ? job.metric.complexity_tol : 0.0, kCountMeshes, stages, kept,
      [&](double s) {
        auto field = std::make_shared<ScaledMetric>(mm.metric, s);
        std::string stopped;
        std::optional<StagesResult> again =
            second_mesh([&] { return run_stages(mm.model, *field, job.pipeline, team, progress); }, stopped);
        if (!again)
          stages.report.warnings.push_back(fmt::format(
              "complexity: the job again in the metric scaled by {:.4g} stopped ({}): the mesh of "
              "{:.0f} quads for N = {:g} is kept",
              s, stopped, static_cast<double>(stages.report.quality.n_quads), job.metric.complexity));
        else if (!again->metric)
          again->metric = field;  // kept alive with the mesh it made
        return again;
      },
      [](const StagesResult& r) { return static_cast<double>(r.report.quality.n_quads); },
      [](const StagesResult& r) { return r.report.status == MeshStatus::Done; });
  if (tries.size() > 1)
    say(stage_info("quads", fmt::format("{} meshes for N = {:g}, the one of {:.0f} quads kept", tries.size(),
                                        job.metric.complexity, tries[kept].quads)));
  MeshReport& report = stages.report;
  report.warnings.insert(report.warnings.begin(), mm.warnings.begin(), mm.warnings.end());
  const CurveSet& curves = stages.curves;
  if (counted) {
    report.complexity_asked = job.metric.complexity;
    report.complexity_scale = scale;
    report.quads_first = static_cast<long>(first_quads);
    report.quads_scaled = tries.size() > 1 ? static_cast<long>(tries[1].quads) : 0;
    report.scaled_kept = kept > 0;
    report.scale_third = tries.size() > 2 ? tries[2].scale : 0.0;
    report.quads_third = tries.size() > 2 ? static_cast<long>(tries[2].quads) : 0;
    report.kept = static_cast<int>(kept) + 1;
    report.complexity_with_geometry = !correctable;
    report.quads_obtained = static_cast<long>(report.quality.n_quads);
    report.nodes_obtained = static_cast<long>(BoundaryNumbering(mm.model, curves.curves).size());
    for (const PatchReport& p : report.patches) report.nodes_obtained += p.n_surface_nodes;
  }
  const std::vector<int>& owner = stages.owner;
  std::vector<PatchWork>& mine = stages.mine;
  const auto n_patches = mm.model.patches.size();

  if (!job.output.empty()) {
    say(stage_start("write", job.output));
    const auto t0 = Clock::now();
    // Move every patch mesh to its writer.
    const std::vector<int>& writer = stages.writer;
    std::vector<Mesh> to_write(n_patches);
    std::vector<std::vector<double>> face_sj(n_patches);  // the report's, so the writer need not measure
    std::vector<std::vector<char>> outgoing(n_patches);
    std::vector<int> dest(n_patches, -1);
    for (PatchWork& w : mine) {
      std::size_t i = 0;
      while (mm.model.patches[i].tag != w.patch) ++i;
      if (writer[i] == rank) {
        to_write[i] = std::move(w.mesh);
        face_sj[i] = std::move(w.face_sj);
      } else {
        Packer mp;
        pack_mesh(mp, w.mesh);
        mp.put_vec(w.face_sj);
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
      face_sj[i] = up.get_vec<double>();
    });
    const std::vector<CurvedDefect> curved =
        write_outputs(job, mm, stages.metric ? *stages.metric : *mm.metric, curves, report, to_write, writer,
                      comm, decorate, face_sj);
    add_curved_defects(report, curved);
    report.seconds_write = seconds_since(t0);
    if (rank == 0) report.files = output_files(job);
    say(stage_done("write", report.seconds_write, fmt::format("{} files", output_files(job).size())));
  }
  report.seconds_total = seconds_since(t_start);
  rusage use{};
  ::getrusage(RUSAGE_SELF, &use);
  long peak = use.ru_maxrss * 1024L;  // kB on Linux
  report.peak_rss_bytes.assign(static_cast<std::size_t>(size), 0);
  MPI_Allgather(&peak, 1, MPI_LONG, report.peak_rss_bytes.data(), 1, MPI_LONG, comm);
  return std::move(report);
}

}  // namespace aniquad
