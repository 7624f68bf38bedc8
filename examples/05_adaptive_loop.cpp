// ---------------------------------------------------------------------------------------
//  aniquad example 05: the adaptive loop, closed
//
//  −Δu = f on the unit square with the exact solution u = tanh((x + y − 1)/δ), a layer of
//  width δ = 0.01 along the anti-diagonal. Starting from a coarse 16 × 16 grid of Q1 quads,
//  each cycle recovers the Hessian of the discrete solution, builds the Lp-optimal metric
//  with target complexity N (∫ √det M = N), meshes the square into quads in that metric
//  (background triangles → SMT), transfers the solution onto the new nodes and solves again.
//  Several N, a few fixed-point cycles each; then uniform grids with as many nodes.
//
//  Prints the table (N, nodes, quads, L2 and H1-seminorm errors, adapted and uniform), the
//  fitted convergence rates, and plots error vs nodes (log–log) to OUT/convergence.png.
//
//  Run:   ./05_adaptive_loop --out out/     (N = 250 … 8000, 3 cycles each)
//         ./05_adaptive_loop --small        (N = 250, 500, 1000, 2 cycles: the smoke test)
// ---------------------------------------------------------------------------------------
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "fe_bridge/adaptive_loop.hpp"
#include "io/draw_plot.hpp"

using namespace aniquad;

namespace {

struct Args {
  bool small = false;
  std::string out = "out";
  double delta = 0.01;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--small") == 0) {
      a.small = true;
    } else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      a.out = argv[++i];
    } else if (std::strcmp(argv[i], "--delta") == 0 && i + 1 < argc) {
      a.delta = std::stod(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--small] [--out DIR] [--delta D]\n", argv[0]);
      std::exit(1);
    }
  }
  std::filesystem::create_directories(a.out);
  return a;
}

void print_cycles(const AdaptiveLoopResult& r) {
  std::printf("coarse %dx%d grid: %ld nodes, L2 %.3e, H1 %.3e\n\n", r.coarse.n, r.coarse.n, r.coarse.n_nodes,
              r.coarse.l2, r.coarse.h1);
  std::printf("every cycle (transfer L2: the previous solution interpolated on the new nodes, vs u)\n");
  std::printf("%8s %5s %10s %7s %7s %5s %6s %10s %10s %10s %11s %8s %8s\n", "N", "cycle", "C(graded)",
              "nodes", "quads", "tris", "ncvx", "L2", "H1", "interp L2", "transfer L2", "mesh s", "solve s");
  for (const CycleRecord& c : r.cycles)
    std::printf("%8.0f %5d %10.0f %7ld %7ld %5ld %6ld %10.3e %10.3e %10.3e %11.3e %8.2f %8.2f%s\n", c.target,
                c.cycle, c.complexity, c.n_nodes, c.n_quads, c.n_triangles, c.n_nonconvex, c.l2, c.h1,
                c.interp_l2, c.transfer_l2, c.seconds_mesh, c.seconds_solve, c.partial ? "  (partial)" : "");
}

void print_table(const std::vector<CycleRecord>& last, const std::vector<UniformRecord>& uni) {
  std::printf("\nadapted (last cycle of each N) vs uniform grid with about as many nodes\n");
  std::printf("%8s | %7s %7s %10s %10s | %5s %7s %10s %10s | %8s\n", "N target", "nodes", "quads", "L2", "H1",
              "grid", "nodes", "L2", "H1", "L2 ratio");
  for (std::size_t i = 0; i < last.size(); ++i) {
    const CycleRecord& a = last[i];
    const UniformRecord* u = nullptr;  // the grid closest in node count
    for (const UniformRecord& g : uni)
      if (u == nullptr || std::abs(g.n_nodes - a.n_nodes) < std::abs(u->n_nodes - a.n_nodes)) u = &g;
    std::printf("%8.0f | %7ld %7ld %10.3e %10.3e | %5d %7ld %10.3e %10.3e | %8.1f\n", a.target, a.n_nodes,
                a.n_quads, a.l2, a.h1, u->n, u->n_nodes, u->l2, u->h1, u->l2 / a.l2);
  }
}

void plot(const std::vector<CycleRecord>& last, const std::vector<UniformRecord>& uni,
          const std::string& path, double delta) {
  io::PlotSeries al{"adapted L2", {}, {}, true, false, 0}, ah{"adapted H1 seminorm", {}, {}, true, false, 2};
  io::PlotSeries ul{"uniform L2", {}, {}, true, false, 1}, uh{"uniform H1 seminorm", {}, {}, true, false, 3};
  for (const CycleRecord& c : last) {
    al.x.push_back(static_cast<double>(c.n_nodes)), al.y.push_back(c.l2);
    ah.x.push_back(static_cast<double>(c.n_nodes)), ah.y.push_back(c.h1);
  }
  for (const UniformRecord& u : uni) {
    ul.x.push_back(static_cast<double>(u.n_nodes)), ul.y.push_back(u.l2);
    uh.x.push_back(static_cast<double>(u.n_nodes)), uh.y.push_back(u.h1);
  }
  const double x_lo = al.x.front(), x_hi = al.x.back();
  io::PlotSeries s1 = io::slope_line("slope N^-1", -1.0, x_lo, 0.5 * al.y.front(), x_lo, x_hi);
  io::PlotSeries s2 = io::slope_line("slope N^-1/2", -0.5, x_lo, 0.5 * ah.y.front(), x_lo, x_hi);
  s1.colour = 0, s2.colour = 2;
  io::LogLogOptions o;
  o.title = "-Δu = f, u = tanh((x+y-1)/" + std::to_string(delta).substr(0, 5) + "): Q1 error vs nodes";
  o.x_label = "number of nodes";
  o.y_label = "error";
  io::draw_loglog({al, ul, ah, uh, s1, s2}, path, o);
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  AdaptiveLoopOptions opt;
  opt.delta = args.delta;
  if (args.small) {
    opt.complexities = {250, 500, 1000};
    opt.cycles = 2;
  }
  opt.on_cycle = [](const CycleRecord& c) {
    std::printf("  N %.0f cycle %d: %ld nodes, L2 %.3e, H1 %.3e\n", c.target, c.cycle, c.n_nodes, c.l2, c.h1);
    std::fflush(stdout);
  };
  const AdaptiveLoopResult r = run_adaptive_loop(opt);
  print_cycles(r);
  const std::vector<CycleRecord> last = r.last_cycles();
  print_table(last, r.uniform);

  std::vector<long> an, un;
  std::vector<double> al, ah, ul, uh;
  for (const CycleRecord& c : last) an.push_back(c.n_nodes), al.push_back(c.l2), ah.push_back(c.h1);
  for (const UniformRecord& u : r.uniform) un.push_back(u.n_nodes), ul.push_back(u.l2), uh.push_back(u.h1);
  const RateFit fa = fit_rates(an, al, ah), fu = fit_rates(un, ul, uh);
  std::printf("\nfitted rates (least squares, log error vs log nodes; optimal Q1: L2 -1, H1 -0.5)\n");
  std::printf("  adapted: L2 %.2f  H1 %.2f\n  uniform: L2 %.2f  H1 %.2f\n", fa.l2_rate, fa.h1_rate,
              fu.l2_rate, fu.h1_rate);
  const std::string png = args.out + "/convergence.png";
  plot(last, r.uniform, png, opt.delta);
  std::printf("\nplot: %s\n", png.c_str());
  return 0;
}
