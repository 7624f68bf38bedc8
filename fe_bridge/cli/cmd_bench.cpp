// aniquad bench: the cases through the whole pipeline next to Gmsh's recombination of the same
// triangles, the cylinder sweep (--sweep K), the MPI speedup row (--mpi, every rank), or the
// validity on the surface over families and a CAD corpus (--surfaces), or quality as
// distributions over perturbed inputs against Gmsh's all-quad pipelines (--distributions).
#include <fmt/format.h>

#include <iostream>

#include "fe_bridge/bench/bench.hpp"
#include "fe_bridge/cli/cli.hpp"
#include "fe_bridge/cli/commands.hpp"
#include "fe_bridge/driver/mpi_util.hpp"

namespace aniquad::cli {

int run_bench_command(const BenchArgs& args, const CommonArgs& common, MPI_Comm comm) {
  const bool root = mpi_rank(comm) == 0;
  auto progress = [&](std::string_view line) {
    if (!common.quiet) std::cerr << line << std::endl;
  };
  if (args.mpi) {
    const BenchResult r = run_bench_mpi(MpiBenchOptions{}, comm, progress);
    if (root) std::cout << (common.json ? r.json.dump(2) + "\n" : r.table);
    return Done;
  }
  if (args.subpatch) {
    const BenchResult r = run_bench_subpatch(args.subpatch_options, comm, progress);
    if (root) std::cout << (common.json ? r.json.dump(2) + "\n" : r.table);
    return Done;
  }
  if (!root) return Done;
  if (args.surfaces) {
    SurfaceBenchOptions so;
    if (!args.corpus.empty()) so.corpus_dirs = args.corpus;
    if (so.corpus_dirs.size() == 1 && so.corpus_dirs[0] == "none") so.corpus_dirs.clear();
    so.fast = args.fast;
    if (args.surface_refinements >= 0) so.surface_refinements = args.surface_refinements;
    so.order = args.order;
    const BenchResult r = run_bench_surfaces(so, progress);
    std::cout << (common.json ? r.json.dump(2) + "\n" : r.table);
    return Done;
  }
  if (args.distributions) {
    DistributionBenchOptions d;
    if (!args.cases.empty()) d.cases = args.cases;
    d.samples = args.samples;
    const BenchResult r = run_bench_distributions(d, progress);
    std::cout << (common.json ? r.json.dump(2) + "\n" : r.table);
    return Done;
  }
  BenchOptions opt;
  if (!args.cases.empty()) opt.cases = args.cases;
  if (opt.cases.size() == 1 && opt.cases[0] == "none") opt.cases.clear();  // the sweep alone
  opt.sweep_steps = args.sweep;
  opt.with_gmsh = !args.no_gmsh;
  opt.fast = args.fast;
  const BenchResult r = run_bench(opt, progress);
  std::cout << (common.json ? r.json.dump(2) + "\n" : r.table);
  return Done;
}

}  // namespace aniquad::cli
