// aniquad bench: the cases through the whole pipeline, one table.
#include <fmt/format.h>

#include <iostream>

#include "fe_bridge/bench.hpp"
#include "fe_bridge/cli/cli.hpp"
#include "fe_bridge/cli/commands.hpp"
#include "fe_bridge/mpi_util.hpp"

namespace aniquad::cli {

int run_bench_command(const BenchArgs& args, const CommonArgs& common, MPI_Comm comm) {
  if (mpi_rank(comm) != 0) return Done;
  BenchOptions opt;
  if (!args.cases.empty()) opt.cases = args.cases;
  opt.sweep_steps = args.sweep;
  opt.with_gmsh = !args.no_gmsh;
  auto progress = [&](std::string_view line) {
    if (!common.quiet) std::cerr << line << std::endl;
  };
  const BenchResult r = run_bench(opt, progress);
  std::cout << (common.json ? r.json.dump(2) + "\n" : r.table);
  return Done;
}

}  // namespace aniquad::cli
