// ---------------------------------------------------------------------------------------
//  aniquad example 04: the quarter cylinder of the paper's §4.4 — speed and quality
//
//  A quarter cylindrical shell (R = 1, height 2) with a metric whose sizes all scale with
//  one factor c: 20:1 anisotropy at the edge θ = 0, isotropic far from it. Halving c
//  about quadruples the element count, so a sweep over c measures how the conversion time
//  grows with the number of quads NQ (the paper finds O(NQ^1.1), Table 1 and Fig. 22).
//
//  For each c this program runs the three stages by hand (curves, background triangles
//  per patch, SMT), timing each with the CPU clock of this thread (robust on a loaded
//  machine), and prints NT (background triangles), NQ (quads) and the CPU seconds of the
//  conversion (SMT + quality enhancement, what the paper timed) next to the paper's row
//  (Pentium III 500 MHz). Two sizes beyond the paper's continue the sweep. The seconds
//  against NQ go into a log-log plot (Fig. 22) with the fitted exponent of time ∝ NQ^k
//  (the paper's k is 1.1).
//
//  For c = 0.70 and 0.18 it also keeps the quality measures of the quads (measure_quality,
//  the same function as the report's) and draws the histograms of Fig. 23, both sizes on
//  common axes: metric edge lengths, and minimum and maximum metric angles per quad. The
//  smaller the elements against the domain, the closer the lengths gather around 1 and
//  the angles around 90°.
//
//  Run:   ./04_cylinder --out out/    (the paper's eight values of c and two more)
//         ./04_cylinder --small       (c = 1.0, 0.7 and 0.5, histograms for 0.7)
// ---------------------------------------------------------------------------------------
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "examples/example_util.hpp"
#include "fe_bridge/api/api.hpp"
#include "io/draw_plot.hpp"
#include "io/pictures.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

using namespace aniquad;

namespace {

struct PaperRow {
  double c;
  int nt, nq;
  double seconds;  ///< 0: beyond the paper's table
};
// Table 1 of the paper (the third value of c reads 0.55 in the scan; the sweep is c = 2^(-k/2)).
constexpr PaperRow kPaper[] = {{1.00, 188, 143, 0.16},     {0.70, 426, 248, 0.34},
                               {0.50, 816, 469, 0.65},     {0.35, 1684, 867, 1.22},
                               {0.25, 3380, 1708, 2.53},   {0.18, 6496, 3196, 5.16},
                               {0.13, 12354, 6086, 10.16}, {0.10, 20654, 10249, 18.72},
                               {0.0707, 0, 0, 0.0},        {0.05, 0, 0, 0.0}};
constexpr std::size_t kPaperRows = 8;

/// CPU seconds of this thread (the stages are serial).
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Row {
  double c = 0.0;
  long nt = 0, nq = 0, triangles_left = 0, inverted = 0;
  double s_background = 0.0, s_conversion = 0.0;
};

/// One size: the curves, then each patch's background triangles and their conversion;
/// with `keep`, the quality measures of the quads (per-edge and per-quad values kept).
Row run_size(double c, QualityReport* keep = nullptr) {
  Row row;
  row.c = c;
  const Case cyl = make_case("cylinder", {{"c", c}});
  double t0 = cpu_now();
  const CurveSet curves = discretise_curves(cyl.model, *cyl.metric, BackgroundOptions{});
  row.s_background += cpu_now() - t0;
  for (const PatchInfo& p : cyl.model.patches) {
    t0 = cpu_now();
    Mesh m = mesh_patch(cyl.model, p.tag, curves, *cyl.metric, BackgroundOptions{});
    row.s_background += cpu_now() - t0;
    row.nt += m.n_triangles();
    const SurfaceMetric sm(*p.surface, *cyl.metric);  // (u,v) -> xyz and M where nodes move
    t0 = cpu_now();
    convert_to_quads(m, SmtOptions{}, &sm);
    row.s_conversion += cpu_now() - t0;
    row.nq += m.n_quads();
    row.triangles_left += m.n_triangles();
    m.for_each_face([&](FaceH f) { row.inverted += !is_face_valid_uv(m, f); });
    if (keep) combine(*keep, measure_quality(m));
  }
  return row;
}

/// Standard deviation of the finite values.
double spread(const std::vector<double>& v) {
  double s = 0, ss = 0;
  int n = 0;
  for (const double x : v)
    if (std::isfinite(x)) s += x, ss += x * x, ++n;
  return n > 1 ? std::sqrt(std::max(0.0, (ss - s * s / n) / (n - 1))) : NAN;
}

/// Fig. 23: both sizes' histograms on common axes.
void draw_fig23(const std::vector<std::string>& labels, const std::vector<QualityReport>& q,
                const examples::Args& args) {
  std::vector<io::HistogramSeries> lengths, angles;
  for (std::size_t i = 0; i < q.size(); ++i) {
    lengths.push_back({labels[i], q[i].edge_lengths});
    angles.push_back({labels[i] + " min", q[i].face_min_angle});
    angles.push_back({labels[i] + " max", q[i].face_max_angle});
    std::printf(
        "%s: %lld quads; metric edge lengths mean %.3f, std dev %.3f, in [1/sqrt2, sqrt2] %.1f%%; "
        "per-quad angles min %.1f / max %.1f deg on average (std dev %.1f / %.1f), quads in "
        "[45,135] %.1f%%\n",
        labels[i].c_str(), static_cast<long long>(q[i].n_quads), q[i].length.mean(),
        spread(q[i].edge_lengths), 100 * q[i].fraction_length_in_sqrt2(), q[i].quad_min_angle.mean(),
        q[i].quad_max_angle.mean(), spread(q[i].face_min_angle), spread(q[i].face_max_angle),
        100 * q[i].fraction_quads_45_135());
  }
  io::HistogramOptions h;
  h.width = std::max(640, args.px * 3 / 4);
  h.height = h.width * 2 / 3;
  h.title = "Fig. 23a: metric edge lengths";
  h.x_label = "edge length in the metric";
  h.markers = {1.0};
  io::draw_histogram(lengths, args.out + "/cylinder_lengths.png", h);
  h.title = "Fig. 23b: min and max metric angle per quad";
  h.x_label = "degrees";
  h.lo = 0.0, h.hi = 180.0, h.bins = 36, h.markers = {90.0};
  io::draw_histogram(angles, args.out + "/cylinder_angles.png", h);
  std::printf("histograms: %s/cylinder_lengths.png, cylinder_angles.png\n", args.out.c_str());
}

/// Least-squares slope of log y against log x over the points with x >= x_min.
double slope(const std::vector<double>& x, const std::vector<double>& y, double x_min) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] < x_min || y[i] <= 0) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ++n;
  }
  return n >= 2 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : NAN;
}

}  // namespace

int main(int argc, char** argv) {
  const examples::Args args = examples::parse_args(argc, argv);
  int status = 0;
  {
    const GmshSession gmsh;
    // Step 1: the sweep, in memory.
    std::printf("%6s | %8s %8s %4s %4s %8s %8s %9s | %8s %8s %8s %8s\n", "c", "NT", "NQ", "tri", "inv",
                "bg CPU s", "conv s", "quads/s", "paper NT", "paper NQ", "paper s", "x faster");
    const std::size_t rows = args.small ? 3 : std::size(kPaper);
    std::vector<double> nq, seconds, background, paper_nq, paper_seconds;
    const std::vector<double> fig23_c =
        args.small ? std::vector<double>{0.70} : std::vector<double>{0.70, 0.18};
    std::vector<std::string> fig23_labels;
    std::vector<QualityReport> fig23;
    for (std::size_t i = 0; i < rows; ++i) {
      const PaperRow& p = kPaper[i];
      const bool keep = std::find(fig23_c.begin(), fig23_c.end(), p.c) != fig23_c.end();
      if (keep) fig23.emplace_back(), fig23_labels.push_back("c = " + std::to_string(p.c).substr(0, 4));
      const Row r = run_size(p.c, keep ? &fig23.back() : nullptr);
      std::printf("%6.4g | %8ld %8ld %4ld %4ld %8.3f %8.3f %9.0f |", p.c, r.nt, r.nq, r.triangles_left,
                  r.inverted, r.s_background, r.s_conversion, r.nq / std::max(r.s_conversion, 1e-9));
      if (i < kPaperRows)
        std::printf(" %8d %8d %8.2f %8.0f\n", p.nt, p.nq, p.seconds,
                    p.seconds / std::max(r.s_conversion, 1e-9));
      else
        std::printf(" %8s\n", "(beyond the paper)");
      if (r.nq == 0 || r.triangles_left > 0 || r.inverted > 0) status = 1;
      nq.push_back(double(r.nq));
      seconds.push_back(r.s_conversion);
      background.push_back(r.s_background);
      if (i < kPaperRows) paper_nq.push_back(p.nq), paper_seconds.push_back(p.seconds);
    }

    // Step 2: Fig. 22, time against NQ in log-log axes, with the fitted exponents. Rows
    // below 1000 quads are left out of the fits: fixed costs dominate them.
    const double k_today = slope(nq, seconds, 1000), k_paper = slope(paper_nq, paper_seconds, 1000);
    std::printf(
        "fitted exponent of time ∝ NQ^k (rows with NQ >= 1000): conversion k = %.3f (paper's table: "
        "%.3f), background k = %.3f\n",
        k_today, k_paper, slope(nq, background, 1000));
    io::LogLogOptions plot;
    plot.width = std::max(720, args.px * 3 / 4);  // a plot compresses well: keep it readable
    plot.height = plot.width * 7 / 9;
    plot.title = "Fig. 22: conversion time against NQ";
    plot.x_label = "NQ (quads)";
    plot.y_label = "seconds";
    const std::string k_str = std::isnan(k_today) ? "-" : std::to_string(k_today).substr(0, 4);
    std::vector<io::PlotSeries> series{
        {"aniquad today, CPU s, k = " + k_str, nq, seconds},
        {"background triangles today, CPU s", nq, background},
        {"paper (Pentium III 500 MHz), k = " + std::to_string(k_paper).substr(0, 4), paper_nq, paper_seconds},
        // The reference line runs a decade past the data, so that the legend (top right)
        // sits above every measured point.
        io::slope_line("NQ^1.1", 1.1, paper_nq.front(), paper_seconds.front(), paper_nq.front(),
                       10 * nq.back())};
    if (args.small) series.erase(series.begin() + 2, series.end());  // keep the smoke run's plot simple
    io::draw_loglog(series, args.out + "/cylinder_time.png", plot);
    std::printf("plot: %s/cylinder_time.png\n", args.out.c_str());

    // Step 3: Fig. 23, the two sizes kept during the sweep.
    draw_fig23(fig23_labels, fig23, args);
  }
  return status;
}
