// `aniquad bench --subpatch` (run under mpirun -np 2, or 4 with --oversubscribe): one large
// patch cut into sub-patches and converted on several ranks, against the same patch whole.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <numeric>

#include "fe_bridge/api/api_mpi.hpp"
#include "fe_bridge/bench/bench.hpp"
#include "fe_bridge/driver/pipeline.hpp"
#include "io/read_mesh.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {

struct Run {
  std::string name;
  int ranks = 0;
  MeshReport report;
  double wall = 0.0;
  std::string file;
};

/// run_mesh on the first `ranks` ranks of comm (the others wait); the report on those ranks.
Run timed_run(const std::string& name, const MeshJob& job, const ModelAndMetric& mm, MPI_Comm comm,
              int ranks) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm sub = MPI_COMM_NULL;
  MPI_Comm_split(comm, rank < ranks ? 0 : MPI_UNDEFINED, rank, &sub);
  Run r;
  r.name = name;
  r.ranks = ranks;
  r.file = job.output;
  if (sub != MPI_COMM_NULL) {
    MPI_Barrier(sub);
    const double t0 = MPI_Wtime();
    r.report = run_mesh(job, mm, sub);
    MPI_Barrier(sub);
    r.wall = MPI_Wtime() - t0;
    MPI_Comm_free(&sub);
  }
  bench_detail::idle_barrier(comm);  // the ranks not in the run wait without spinning
  return r;
}

/// Whether two of our files hold the same mesh: nodes, quads, their patches, boundary edges
/// and their curves (exactly).
bool same_mesh(const std::string& a, const std::string& b) {
  const OutputMesh x = io::read_h5_mesh(a, {.provenance = false});
  const OutputMesh y = io::read_h5_mesh(b, {.provenance = false});
  return x.nodes == y.nodes && x.quads == y.quads && x.quad_patch == y.quad_patch &&
         x.boundary_edges == y.boundary_edges && x.edge_curve == y.edge_curve && x.triangles == y.triangles;
}

std::string region_row(const std::string& name, const PatchReport::Region& g) {
  return fmt::format("{:<22} {:>9} {:>8.1f}% {:>8.1f}% {:>7.3f} {:>7.3f} {:>8.1f}%\n", name, g.quads,
                     100 * g.unit_edges, 100 * g.a45, g.min_sj, g.mean_sj, 100 * g.irregular);
}

nlohmann::json region_json(const PatchReport::Region& g) {
  return {{"quads", g.quads},   {"unit_edges", g.unit_edges}, {"a45", g.a45},
          {"min_sj", g.min_sj}, {"mean_sj", g.mean_sj},       {"irregular", g.irregular}};
}

}  // namespace

BenchResult run_bench_subpatch(const SubpatchBenchOptions& opt, MPI_Comm comm,
                               const std::function<void(std::string_view)>& progress) {
  GmshSession session;
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  MeshJob job;
  job.case_name = "cylinder";
  job.params["c"] = opt.c;
  const ModelAndMetric mm = load_model(job);
  std::filesystem::create_directories(opt.dir);
  auto say = [&](const Run& r) {
    if (progress && rank == 0)
      progress(fmt::format("bench --subpatch: {} at P={} done in {:.2f} s", r.name, r.ranks, r.wall));
  };

  MeshJob whole = job;
  whole.pipeline.subpatch_quads = 0.0;
  // With one round only, a warm-up first, not timed: the cut run on every rank, so that every
  // timed row finds each rank's allocator in the same state (its heap grown once: no row pays
  // first-touch page faults that another does not). With more, the first round does that.
  const int repeats = std::max(1, opt.repeats);
  if (repeats == 1) {
    MeshJob warm = job;
    warm.pipeline.subpatch_quads = opt.subpatch_quads;
    Run r = timed_run("warm-up", warm, mm, comm, size);
    say(r);
  }
  std::vector<Run> runs;
  runs.push_back(timed_run("whole", whole, mm, comm, 1));
  say(runs.back());
  // The cut rows: P = 1, 2 (4) dealt by tickets, then P = 2 dealt beforehand by expected quads
  // (the dealing before the tickets, for the gain of the dynamic one on the same machine).
  struct Row {
    std::string name;
    int ranks;
    bool dynamic;
  };
  std::vector<Row> rows{{"cut", 1, true}};
  for (const int p : {2, 4})
    if (p <= size) rows.push_back({"cut", p, true});
  if (size >= 2) rows.push_back({"static", 2, false});
  std::vector<Run> best(rows.size());
  for (int round = 0; round < repeats; ++round)
    for (std::size_t k = 0; k < rows.size(); ++k) {
      MeshJob cut = job;
      cut.pipeline.subpatch_quads = opt.subpatch_quads;
      cut.pipeline.dynamic_dealing = rows[k].dynamic;
      cut.output = (std::filesystem::path(opt.dir) /
                    fmt::format("subpatch_np{}{}.h5", rows[k].ranks, rows[k].dynamic ? "" : "_static"))
                       .string();
      Run r = timed_run(rows[k].name, cut, mm, comm, rows[k].ranks);
      say(r);
      if (round == 0 || r.wall < best[k].wall) best[k] = std::move(r);
    }
  for (Run& r : best) runs.push_back(std::move(r));
  BenchResult out;
  if (rank != 0) return out;

  const Run& w = runs[0];
  const Run& c1 = runs[1];
  const PatchReport& pw = w.report.patches.at(0);
  const PatchReport& pc = c1.report.patches.at(0);
  bool identical = true;
  for (std::size_t k = 2; k < runs.size(); ++k) identical = identical && same_mesh(c1.file, runs[k].file);

  out.table = fmt::format(
      "sub-patch decomposition: cylinder c = {} (one patch, {:.0f} expected quads), --subpatch-quads {:g}: "
      "{} pieces\n",
      opt.c, pw.expected_quads, opt.subpatch_quads, pc.sub_patches);
  out.table += fmt::format("{:<6} {:>3} {:>9} {:>8} {:>8} {:>8} {:>8} {:>9}\n", "run", "P", "NQ", "bg s",
                           "quads s", "seam s", "wall s", "speed-up");
  for (const Run& r : runs) {
    const PatchReport& p = r.report.patches.at(0);
    out.table +=
        fmt::format("{:<6} {:>3} {:>9} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>9.2f}\n", r.name, r.ranks,
                    r.report.quality.n_quads, r.report.seconds_background, r.report.seconds_quads,
                    p.seconds_seam, r.wall, c1.wall / std::max(r.wall, 1e-12));
    out.json["runs"].push_back({{"name", r.name},
                                {"ranks", r.ranks},
                                {"NQ", r.report.quality.n_quads},
                                {"triangles_left", r.report.quality.n_triangles},
                                {"seconds_background", r.report.seconds_background},
                                {"seconds_quads", r.report.seconds_quads},
                                {"seconds_seam", p.seconds_seam},
                                {"seconds_wall", r.wall},
                                {"status", r.report.status == MeshStatus::Done ? "done" : "partial"}});
  }
  out.table += fmt::format(
      "(speed-up: the cut run at P = 1 over the row's wall time; whole over cut at P = 1: {:.2f}; each cut "
      "row the fastest of {} rounds; static: the items dealt beforehand by expected quads)\n",
      w.wall / std::max(c1.wall, 1e-12), repeats);
  std::string ps;
  for (std::size_t k = 1; k < runs.size(); ++k)
    ps += fmt::format("{}{}{}", k > 1 ? ", " : "", runs[k].ranks, runs[k].name == "static" ? " static" : "");
  out.table += fmt::format("files of the cut runs at P = {}: {}\n", ps,
                           runs.size() > 2 ? (identical ? "identical" : "DIFFER") : "(one run)");

  // Each rank's share at the largest P of the dynamic dealing, and at P = 2 dealt beforehand.
  for (std::size_t k = 2; k < runs.size(); ++k) {
    const Run& last = runs[k];
    if (k + 1 < runs.size() && runs[k + 1].name == "cut") continue;
    const PatchReport& pl = last.report.patches.at(0);
    out.table +=
        fmt::format("shares at P = {}{}:", last.ranks, last.name == "static" ? " dealt beforehand" : "");
    for (int r = 0; r < last.ranks; ++r) {
      int n = 0;
      double q = 0.0, s = 0.0;
      for (const PatchReport::Piece& piece : pl.pieces)
        if (piece.rank == r) {
          ++n;
          q += piece.expected_quads;
          s += piece.seconds_background + piece.seconds_quads;
        }
      out.table += fmt::format(" rank {}: {} pieces, {:.1f}% of the expected quads, {:.2f} s;", r, n,
                               100 * q / std::max(pl.expected_quads, 1e-12), s);
      out.json[last.name == "static" ? "shares_static" : "shares"].push_back(
          {{"rank", r}, {"pieces", n}, {"expected_quads", q}, {"seconds", s}});
    }
    const std::vector<double>& t = last.report.rank_item_seconds;
    const double idle = last.report.idle_share();
    std::string busy;
    for (std::size_t r = 0; r < t.size(); ++r) busy += fmt::format("{}{:.2f}", r > 0 ? " / " : "", t[r]);
    out.table += fmt::format(" ranks busy {} s (idle {:.1f} %); stitch {:.2f} s on rank {}\n", busy,
                             100 * idle, pl.seconds_seam, pl.rank);
    out.json[last.name == "static" ? "idle_static" : "idle"] = idle;
  }

  // Predicted: the measured P = 1 seconds of each piece, dealt as the pipeline deals them
  // (tickets, largest expected quads first, each taken by the rank free first).
  std::vector<double> cost, secs;
  for (const PatchReport::Piece& piece : pc.pieces) {
    cost.push_back(piece.expected_quads);
    secs.push_back(piece.seconds_background + piece.seconds_quads);
  }
  const double serial = std::accumulate(secs.begin(), secs.end(), 0.0) + pc.seconds_seam;
  out.table += "predicted from the P = 1 pieces' seconds and the dealing (slowest rank + stitch):";
  for (const int p : {2, 4, 8, 16, 32, 64}) {
    const std::vector<int> owner = deal_dynamically(cost, secs, p);
    std::vector<double> load(static_cast<std::size_t>(p), 0.0);
    for (std::size_t k = 0; k < secs.size(); ++k) load[static_cast<std::size_t>(owner[k])] += secs[k];
    const double makespan = *std::max_element(load.begin(), load.end()) + pc.seconds_seam;
    const double sp = serial / std::max(makespan, 1e-12);
    out.table += fmt::format(" P={} {:.2f} ({:.0f}%)", p, sp, 100 * sp / p);
    out.json["predicted"].push_back({{"ranks", p}, {"speedup", sp}, {"efficiency", sp / p}});
  }
  out.table += "\n";

  out.table += fmt::format("{:<22} {:>9} {:>9} {:>9} {:>7} {:>7} {:>9}\n", "quality (u,v metric)", "quads",
                           "L.71-1.41", "ang45-135", "minSJ", "meanSJ", "irreg");
  const auto whole_row = [](const QualityReport& q) {
    return fmt::format("{:>9} {:>8.1f}% {:>8.1f}% {:>7.3f} {:>7.3f} {:>8.1f}%\n", q.n_quads,
                       100 * q.fraction_length_in_sqrt2(), 100 * q.fraction_quads_45_135(),
                       q.min_scaled_jacobian(), q.mean_scaled_jacobian(),
                       100 * q.fraction_irregular_interior());
  };
  out.table += fmt::format("{:<22} ", "whole patch") + whole_row(w.report.quality);
  out.table += fmt::format("{:<22} ", "cut patch") + whole_row(c1.report.quality);
  out.table += region_row("  its seam band", pc.seam);
  out.table += region_row("  the rest", pc.off_seam);
  out.table += fmt::format(
      "(whole and cut rows: the mesh command's figures, on the surface; band and rest: the patch's (u,v) "
      "metric, the band = {} rings of quads round the cuts)\n",
      4);
  out.json["c"] = opt.c;
  out.json["subpatch_quads"] = opt.subpatch_quads;
  out.json["pieces"] = pc.sub_patches;
  out.json["identical"] = identical;
  out.json["seam"] = region_json(pc.seam);
  out.json["off_seam"] = region_json(pc.off_seam);
  return out;
}

}  // namespace aniquad
