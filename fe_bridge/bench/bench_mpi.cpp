// The MPI speedup row of `aniquad bench --mpi`: a grid of unit squares (≥ 16 patches) through
// run_mesh() on a 1-rank sub-communicator and on the whole communicator, time per stage and
// the speedup of the conversion stage. Stage times are per rank: the sum of the seconds of the
// patches a rank meshed, the stage's time being the slowest rank's (they run concurrently).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "fe_bridge/api/api_mpi.hpp"
#include "fe_bridge/bench/bench.hpp"
#include "mesher/gmsh/occ_builder.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {

struct MpiRun {
  int ranks = 0;
  long nq = 0, triangles_left = 0;
  double wall = 0.0, curves = 0.0, background = 0.0, quads = 0.0;
  std::vector<double> busy;  ///< per rank: seconds on its patches (MeshReport::rank_item_seconds)
  double idle = 0.0;         ///< MeshReport::idle_share
};

CadModel grid_model(int n) {
  OccBuilder b("bench grid");
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) (void)b.rectangle(Vec3(i, j, 0.0), 1.0, 1.0);
  b.remove_all_duplicates();
  return b.finish();
}

MpiRun timed_run(const MeshJob& job, const ModelAndMetric& mm, MPI_Comm comm) {
  MpiRun r;
  MPI_Comm_size(comm, &r.ranks);
  MPI_Barrier(comm);
  const double t0 = MPI_Wtime();
  const MeshReport rep = run_mesh(job, mm, comm);
  MPI_Barrier(comm);
  r.wall = MPI_Wtime() - t0;
  std::map<int, double> bg, q;  // per rank
  for (const PatchReport& p : rep.patches) {
    bg[p.rank] += p.seconds_background;
    q[p.rank] += p.seconds_quads;
  }
  for (const auto& [rank, s] : bg) r.background = std::max(r.background, s);
  for (const auto& [rank, s] : q) r.quads = std::max(r.quads, s);
  r.curves = rep.seconds_curves;
  r.nq = rep.quality.n_quads;
  r.triangles_left = rep.quality.n_triangles;
  r.busy = rep.rank_item_seconds;
  r.idle = rep.idle_share();
  return r;
}

}  // namespace

void bench_detail::idle_barrier(MPI_Comm comm) {
  MPI_Request req = MPI_REQUEST_NULL;
  MPI_Ibarrier(comm, &req);
  for (int done = 0;;) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (done != 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

BenchResult run_bench_mpi(const MpiBenchOptions& opt, MPI_Comm comm,
                          const std::function<void(std::string_view)>& progress) {
  GmshSession session;
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  ModelAndMetric mm;
  mm.model = grid_model(opt.grid);
  MetricSpec spec;
  spec.kind = MetricSpec::Kind::Isotropic;
  spec.h = opt.h;
  mm.metric = make_metric(spec);
  mm.description = fmt::format("{}x{} unit squares, isotropic h = {}", opt.grid, opt.grid, opt.h);
  MeshJob job;  // no output: the stages only
  job.metric = spec;

  // P = 1: rank 0 alone on its own communicator, the others wait.
  MPI_Comm one = MPI_COMM_NULL;
  MPI_Comm_split(comm, rank == 0 ? 0 : MPI_UNDEFINED, rank, &one);
  // The two runs in turn, `repeats` rounds, each the fastest of its rounds (the machine's speed
  // drifts between runs; the first round warms up).
  MpiRun serial, par;
  for (int round = 0; round < std::max(1, opt.repeats); ++round) {
    if (one != MPI_COMM_NULL) {
      MpiRun s = timed_run(job, mm, one);
      if (round == 0 || s.wall < serial.wall) serial = std::move(s);
    }
    bench_detail::idle_barrier(comm);
    if (progress && rank == 0) progress(fmt::format("bench --mpi: P=1 done in {:.3f} s", serial.wall));
    MpiRun p = timed_run(job, mm, comm);
    if (progress && rank == 0) progress(fmt::format("bench --mpi: P={} done in {:.3f} s", size, p.wall));
    if (round == 0 || p.wall < par.wall) par = std::move(p);
  }
  if (one != MPI_COMM_NULL) MPI_Comm_free(&one);

  BenchResult out;
  out.table = fmt::format("MPI speedup: {} ({} patches), run_mesh without output\n", mm.description,
                          mm.model.patches.size());
  out.table += fmt::format("{:>3} {:>9} {:>5} {:>9} {:>9} {:>9} {:>9}\n", "P", "NQ", "tri", "curves s",
                           "bg s", "conv s", "wall s");
  for (const MpiRun& r : {serial, par})
    out.table += fmt::format("{:>3} {:>9} {:>5} {:>9.4f} {:>9.4f} {:>9.4f} {:>9.4f}\n", r.ranks, r.nq,
                             r.triangles_left, r.curves, r.background, r.quads, r.wall);
  const double speedup = serial.quads / std::max(par.quads, 1e-12);
  out.table += fmt::format(
      "speedup P={}: conversion {:.2f}, background {:.2f}, wall {:.2f} (stage s = the slowest rank's sum "
      "over "
      "its patches)\n",
      size, speedup, serial.background / std::max(par.background, 1e-12),
      serial.wall / std::max(par.wall, 1e-12));
  if (!par.busy.empty()) {
    const double idle = par.idle;
    std::string busy;
    for (std::size_t r = 0; r < par.busy.size(); ++r)
      busy += fmt::format("{}{:.2f}", r > 0 ? " / " : "", par.busy[r]);
    out.table += fmt::format("P={}: ranks busy {} s (idle {:.1f} %); each row the fastest of {} rounds\n",
                             size, busy, 100 * idle, std::max(1, opt.repeats));
    out.json["idle"] = idle;
  }
  for (const MpiRun& r : {serial, par})
    out.json["runs"].push_back({{"ranks", r.ranks},
                                {"NQ", r.nq},
                                {"triangles_left", r.triangles_left},
                                {"seconds_curves", r.curves},
                                {"seconds_background", r.background},
                                {"seconds_conversion", r.quads},
                                {"seconds_wall", r.wall}});
  out.json["model"] = mm.description;
  out.json["patches"] = mm.model.patches.size();
  out.json["speedup_conversion"] = speedup;
  return out;
}

}  // namespace aniquad
