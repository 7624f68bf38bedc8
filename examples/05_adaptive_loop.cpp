// ---------------------------------------------------------------------------------------
//  aniquad example 05: the adaptive loop, closed
//
//  −Δu = f on the unit square with the exact solution u = tanh((x + y − 1)/δ), a layer of
//  width δ = 0.01 along the anti-diagonal. Starting from a coarse 16 × 16 grid of Q1 quads,
//  each cycle recovers the Hessian of the discrete solution, builds the Lp-optimal metric
//  with target complexity N (∫ √det M = N), meshes the square into quads in that metric
//  (background triangles → SMT), transfers the solution onto the new nodes and solves again.
//  Several N, a few fixed-point cycles each; then uniform n × n grids spanning the same range.
//
//  Prints every cycle (errors, the error outside the layer, seconds per stage), the table of
//  adapted errors against the uniform curve interpolated at the same node count (log–log), each
//  N's cycles as a sample (worst and mean L2, smallest ratio), the fitted convergence rates (last
//  cycles, and every cycle), and plots error vs nodes (log–log) to OUT/convergence.png.
//
//  Run:   ./05_adaptive_loop --out out/     (N = 500 … 32000, 3 cycles each, 2 more at N = 500)
//         ./05_adaptive_loop --small        (N = 250, 500, 1000, 2 cycles: the smoke test)
//  Options: --n 250,500,1000  --cycles K  --warmup W (extra cycles at the first N run)  --delta D
//           --gradation B  --hmax H  --max-anisotropy A  --p P
//           --descending (the N from the largest down: each starts from the finer mesh above it;
//           for thin layers, δ = 0.001, that the small N cannot find upwards)
//           --verbose (a line per pipeline stage, on stderr)
// ---------------------------------------------------------------------------------------
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "fe_bridge/adaptive/adaptive_loop.hpp"
#include "io/draw_plot.hpp"

using namespace aniquad;

namespace {

struct Args {
  AdaptiveLoopOptions loop = [] {
    AdaptiveLoopOptions o;
    o.complexities = {500, 1000, 2000, 4000, 8000, 16000, 32000};  // the adaptive-loop issue's range
    return o;
  }();
  std::string out = "out";
  bool verbose = false;
};

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) v.push_back(std::stod(item));
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const bool has = i + 1 < argc;
    if (k == "--small") {
      a.loop.complexities = {250, 500, 1000};
      a.loop.cycles = 2;
    } else if (k == "--descending") {
      a.loop.descending = true;
    } else if (k == "--verbose") {
      a.verbose = true;
    } else if (k == "--out" && has) {
      a.out = argv[++i];
    } else if (k == "--delta" && has) {
      a.loop.delta = std::stod(argv[++i]);
    } else if (k == "--n" && has) {
      a.loop.complexities = parse_list(argv[++i]);
    } else if (k == "--cycles" && has) {
      a.loop.cycles = std::stoi(argv[++i]);
    } else if (k == "--warmup" && has) {
      a.loop.warmup_cycles = std::stoi(argv[++i]);
    } else if (k == "--gradation" && has) {
      a.loop.metric.gradation = std::stod(argv[++i]);
    } else if (k == "--hmax" && has) {
      a.loop.metric.h_max = std::stod(argv[++i]);
    } else if (k == "--max-anisotropy" && has) {
      a.loop.metric.max_anisotropy = std::stod(argv[++i]);
    } else if (k == "--p" && has) {
      a.loop.metric.p = std::stod(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: %s [--small] [--out DIR] [--delta D] [--n N1,N2,..] [--cycles K] [--warmup W] "
                   "[--gradation B] [--hmax H] [--max-anisotropy A] [--p P] [--descending] [--verbose]\n",
                   argv[0]);
      std::exit(1);
    }
  }
  std::filesystem::create_directories(a.out);
  return a;
}

void print_cycles(const AdaptiveLoopResult& r) {
  std::printf("coarse %dx%d grid: %ld nodes, L2 %.3e, H1 %.3e\n\n", r.coarse.n, r.coarse.n, r.coarse.n_nodes,
              r.coarse.l2, r.coarse.h1);
  std::printf(
      "every cycle (L2 far: the error where |x + y - 1| > 5 sqrt(2) delta, u = +-1 to 1e-6; interp L2: "
      "nodal\n"
      " interpolant of u; transfer L2: previous u_h on the new nodes)\n");
  std::printf(
      "(C(graded): the metric's complexity after gradation; 1st: the quads of the first mesh, meshed again\n"
      " in the metric scaled by N / 1st when off N by more than 5 %%, a third time from the two counts when\n"
      " still off (m: meshes made); quads: the mesh nearest N, kept)\n");
  std::printf("%6s %3s %9s %6s %6s %1s %6s %4s %4s %10s %10s %10s %10s %10s | seconds: %6s %6s %6s %6s\n",
              "N", "cyc", "C(graded)", "nodes", "1st", "m", "quads", "tris", "ncvx", "L2", "L2 far", "H1",
              "interp L2", "transf L2", "metric", "mesh", "transf", "solve");
  for (const CycleRecord& c : r.cycles)
    std::printf(
        "%6.0f %3d %9.0f %6ld %6ld %1d %6ld %4ld %4ld %10.3e %10.3e %10.3e %10.3e %10.3e |          %6.2f "
        "%6.2f "
        "%6.2f %6.2f%s\n",
        c.target, c.cycle, c.complexity, c.n_nodes, c.quads_first, c.meshings, c.n_quads, c.n_triangles,
        c.n_nonconvex, c.l2, c.l2_far, c.h1, c.interp_l2, c.transfer_l2, c.seconds_metric, c.seconds_mesh,
        c.seconds_transfer, c.seconds_solve, c.partial ? ("  (partial: " + c.message + ")").c_str() : "");
}

/// log e at log n, piecewise linear in log–log through the uniform points (the end segments
/// extended outside them).
double on_curve(const std::vector<UniformRecord>& uni, double n, bool h1) {
  std::size_t k = 1;
  while (k + 1 < uni.size() && static_cast<double>(uni[k].n_nodes) < n) ++k;
  const UniformRecord &a = uni[k - 1], &b = uni[k];
  const double ea = h1 ? a.h1 : a.l2, eb = h1 ? b.h1 : b.l2;
  const double t = std::log(n / static_cast<double>(a.n_nodes)) /
                   std::log(static_cast<double>(b.n_nodes) / static_cast<double>(a.n_nodes));
  return std::exp(std::log(ea) + t * (std::log(eb) - std::log(ea)));
}

/// A warm-up cycle: one of the first N run's extra cycles, which start from the coarse grid.
bool warm_up(const CycleRecord& c, const std::vector<CycleRecord>& all, int warmup) {
  return c.target == all.front().target && c.cycle < warmup;
}

/// Each N's cycles as a sample: the worst L2 error over them and its ratio to the uniform curve
/// (the warm-up cycles of the N run first, which start from the coarse grid, left out); N ascending.
void print_worst(const AdaptiveLoopResult& r, const std::vector<UniformRecord>& uni, int warmup) {
  std::printf(
      "\nevery cycle of each N (the first N run without its %d warm-up cycles): L2 error, worst and "
      "geometric mean, and the smallest ratio to the uniform curve\n",
      warmup);
  std::printf("%8s %6s | %10s %10s %8s\n", "N target", "cycles", "worst L2", "mean L2", "min ratio");
  struct Sample {
    double worst = 0.0, log_sum = 0.0, min_ratio = 1e300;
    int k = 0;
  };
  std::map<double, Sample> by_n;
  for (const CycleRecord& c : r.cycles) {
    if (warm_up(c, r.cycles, warmup)) continue;
    Sample& s = by_n[c.target];
    s.worst = std::max(s.worst, c.l2), s.log_sum += std::log(c.l2), ++s.k;
    s.min_ratio = std::min(s.min_ratio, on_curve(uni, static_cast<double>(c.n_nodes), false) / c.l2);
  }
  for (const auto& [n, s] : by_n)
    std::printf("%8.0f %6d | %10.3e %10.3e %8.1f\n", n, s.k, s.worst, std::exp(s.log_sum / s.k), s.min_ratio);
}

void print_table(const std::vector<CycleRecord>& last, const std::vector<UniformRecord>& uni) {
  std::printf("\nuniform n x n grids\n%5s %7s %10s %10s\n", "n", "nodes", "L2", "H1");
  for (const UniformRecord& u : uni) std::printf("%5d %7ld %10.3e %10.3e\n", u.n, u.n_nodes, u.l2, u.h1);
  std::printf("\nadapted (last cycle of each N) vs the uniform curve at the same number of nodes\n");
  std::printf("%8s | %7s %7s %10s %10s | %10s %10s | %8s %8s\n", "N target", "nodes", "quads", "L2", "H1",
              "unif L2", "unif H1", "L2 ratio", "H1 ratio");
  for (const CycleRecord& a : last) {
    const double n = static_cast<double>(a.n_nodes);
    const double ul = on_curve(uni, n, false), uh = on_curve(uni, n, true);
    std::printf("%8.0f | %7ld %7ld %10.3e %10.3e | %10.3e %10.3e | %8.1f %8.1f\n", a.target, a.n_nodes,
                a.n_quads, a.l2, a.h1, ul, uh, ul / a.l2, uh / a.h1);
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
  std::ostringstream d;
  d << delta;
  o.title = "-Δu = f, u = tanh((x+y-1)/" + d.str() + "): Q1 error vs nodes";
  o.x_label = "number of nodes";
  o.y_label = "error";
  io::draw_loglog({al, ul, ah, uh, s1, s2}, path, o);
}

void print_rates(const std::vector<CycleRecord>& last, const std::vector<CycleRecord>& all,
                 const std::vector<UniformRecord>& uni, int warmup) {
  std::vector<long> an, un;
  std::vector<double> al, ah, ul, uh;
  for (const CycleRecord& c : last) an.push_back(c.n_nodes), al.push_back(c.l2), ah.push_back(c.h1);
  for (const UniformRecord& u : uni) un.push_back(u.n_nodes), ul.push_back(u.l2), uh.push_back(u.h1);
  std::printf("\nfitted rates (least squares, log error vs log nodes; optimal Q1: L2 -1, H1 -0.5)\n");
  if (an.size() >= 2) {
    const RateFit fa = fit_rates(an, al, ah);
    std::printf("  adapted, all N:        L2 %.2f  H1 %.2f\n", fa.l2_rate, fa.h1_rate);
  }
  // Without the smallest N: upwards it is the one that starts from the coarse grid; either way
  // the one furthest from the asymptotic regime.
  if (an.size() >= 3) {
    const RateFit fa =
        fit_rates({an.begin() + 1, an.end()}, {al.begin() + 1, al.end()}, {ah.begin() + 1, ah.end()});
    std::printf("  adapted, without the smallest N: L2 %.2f  H1 %.2f\n", fa.l2_rate, fa.h1_rate);
  }
  {  // every cycle but the warm-up ones, of every N but the smallest, as a point: the rate of the
     // distribution, not of one sample
    std::vector<long> cn;
    std::vector<double> cl, ch;
    for (const CycleRecord& c : all)
      if (c.target != last.front().target && !warm_up(c, all, warmup))
        cn.push_back(c.n_nodes), cl.push_back(c.l2), ch.push_back(c.h1);
    if (last.size() >= 3) {
      const RateFit fc = fit_rates(cn, cl, ch);
      std::printf("  adapted, every cycle without the smallest N: L2 %.2f  H1 %.2f\n", fc.l2_rate,
                  fc.h1_rate);
    }
  }
  const RateFit fu = fit_rates(un, ul, uh);
  std::printf("  uniform, all grids:    L2 %.2f  H1 %.2f\n", fu.l2_rate, fu.h1_rate);
}

/// How near the quads come to the complexity asked, over every cycle.
void print_counts(const std::vector<CycleRecord>& all) {
  if (all.empty()) return;
  auto ratio = [](const CycleRecord& c) { return static_cast<double>(c.n_quads) / c.target; };
  const auto [lo, hi] =
      std::minmax_element(all.begin(), all.end(),
                          [&](const CycleRecord& a, const CycleRecord& b) { return ratio(a) < ratio(b); });
  long scaled = 0, third = 0;
  for (const CycleRecord& c : all) scaled += c.complexity_scale != 1.0, third += c.meshings == 3;
  std::printf(
      "\nquads / N over every cycle: %.3f (N %.0f cycle %d) to %.3f (N %.0f cycle %d); %ld of %zu with a "
      "scaled metric's mesh kept, %ld meshed three times\n",
      ratio(*lo), lo->target, lo->cycle, ratio(*hi), hi->target, hi->cycle, scaled, all.size(), third);
}

}  // namespace

int main(int argc, char** argv) {
  Args args = parse(argc, argv);
  AdaptiveLoopOptions& opt = args.loop;
  // Uniform grids from 8 × 8 up to beyond the largest target, about √2 apart in n.
  const double n_max = 1.3 * std::sqrt(2.5 * opt.complexities.back());
  for (double n = 8; n <= n_max; n *= std::sqrt(2.0))
    opt.uniform_n.push_back(static_cast<int>(std::lround(n)));
  opt.on_cycle = [](const CycleRecord& c) {
    std::printf("  N %.0f cycle %d: %ld nodes, L2 %.3e, H1 %.3e (metric %.2f s, mesh %.2f s, solve %.2f s)\n",
                c.target, c.cycle, c.n_nodes, c.l2, c.h1, c.seconds_metric, c.seconds_mesh, c.seconds_solve);
    std::fflush(stdout);
  };
  if (args.verbose)
    opt.pipeline_progress = [](std::string_view line) {
      std::fprintf(stderr, "    %.*s\n", static_cast<int>(line.size()), line.data());
    };
  const AdaptiveLoopResult r = run_adaptive_loop(opt);
  print_cycles(r);
  const std::vector<CycleRecord> last = r.last_cycles();
  print_table(last, r.uniform);
  print_worst(r, r.uniform, opt.warmup_cycles);
  print_rates(last, r.cycles, r.uniform, opt.warmup_cycles);
  print_counts(r.cycles);
  const std::string png = args.out + "/convergence.png";
  plot(last, r.uniform, png, opt.delta);
  std::printf("\nplot: %s\n", png.c_str());
  return 0;
}
