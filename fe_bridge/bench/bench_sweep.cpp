// The cylinder sweep of `aniquad bench --sweep K` (paper §4.4, Table 1): c = 2^(−k/2), the
// triangle count doubling per step; NT, NQ, seconds per stage, quads/s, the paper's figures
// beside the first rows, Gmsh's recombination time on the same triangles (where affordable),
// the fitted exponent of time ∝ NQᵏ and the peak RSS per quad.
#include <fmt/format.h>
#include <sys/resource.h>
#include <time.h>

#include <array>
#include <cmath>

#include "fe_bridge/api/api.hpp"
#include "fe_bridge/bench/bench.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad::bench_detail {
namespace {

// The paper's Table 1 (the paper's examples; README "What it gives today"): CPU seconds of the conversion and
// the quality enhancement (the background mesh not included, §4.4) on a Pentium III 500 MHz.
constexpr std::array<long, 8> kPaperNT{188, 426, 816, 1684, 3380, 6496, 12354, 20654};
constexpr std::array<long, 8> kPaperNQ{143, 248, 469, 867, 1708, 3196, 6086, 10249};
constexpr std::array<double, 8> kPaperSeconds{0.16, 0.34, 0.65, 1.22, 2.53, 5.16, 10.16, 18.72};

long peak_rss_kb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;  // Linux: kilobytes
}

/// Slope of log t against log NQ over the paper's rows present in `rows` with NQ ≥ 1000
/// (smaller rows are dominated by fixed costs): today's conversion times, or the paper's own.
double paper_rows_exponent(const std::vector<SweepRow>& rows, bool paper) {
  std::vector<SweepRow> pts;
  for (const SweepRow& r : rows) {
    if (r.k < 0 || r.k >= static_cast<int>(kPaperNT.size())) continue;
    SweepRow p = r;
    if (paper) p.nq = kPaperNQ[r.k], p.s_conversion = kPaperSeconds[r.k];
    pts.push_back(p);
  }
  return fitted_exponent(pts, true, 1000);
}

}  // namespace

double sweep_c(int k) {
  // The paper's sizes first (c = 2^(−k/2): NT doubles per row); beyond them NQ grows by 2^1.2
  // per row, so that 14 rows reach over a million quads (NQ ≈ 0.37 NT here).
  constexpr int last_paper = static_cast<int>(kPaperNT.size()) - 1;
  if (k <= last_paper) return std::pow(2.0, -0.5 * k);
  return std::pow(2.0, -0.5 * last_paper - 0.6 * (k - last_paper));
}

namespace {

/// One row: the case built afresh, every patch meshed and converted, nothing kept; then
/// (after the peak RSS is read) Gmsh's recombination of the same triangles where allowed.
SweepRow sweep_row(int k, const SweepOptions& opt) {
  SweepRow row;
  row.k = k;
  row.c = sweep_c(k);
  const Case c = make_case("cylinder", {{"c", row.c}});
  const BackgroundOptions bopt;
  double t0 = cpu_now();
  const CurveSet curves = discretise_curves(c.model, *c.metric, bopt);
  row.s_background += cpu_now() - t0;
  struct GmshInput {
    std::vector<Vec2> pts;
    std::vector<std::array<int, 3>> tris;
  };
  std::vector<GmshInput> inputs;
  bool gmsh0 = opt.with_gmsh, gmsh1 = opt.with_gmsh;
  for (const PatchInfo& p : c.model.patches) {
    t0 = cpu_now();
    Mesh m = mesh_patch(c.model, p.tag, curves, *c.metric, bopt);
    row.s_background += cpu_now() - t0;
    row.nt += m.n_triangles();
    gmsh0 = gmsh0 && row.nt <= opt.gmsh0_max_triangles;
    gmsh1 = gmsh1 && gmsh0 && m.n_triangles() <= opt.gmsh1_max_triangles;
    if (gmsh0) {
      GmshInput& in = inputs.emplace_back();
      gmsh_input(m, in.pts, in.tris);
    }
    const SurfaceMetric sm(*p.surface, *c.metric);
    t0 = cpu_now();
    SmtOptions smt;
    if (opt.fast) use_fast_preset(smt);
    convert_to_quads(m, smt, &sm);
    row.s_conversion += cpu_now() - t0;
    row.nq += m.n_quads();
    row.triangles_left += m.n_triangles();
    m.for_each_face([&](FaceH f) { row.inverted += !is_face_valid_uv(m, f); });
  }
  row.peak_rss_kb = peak_rss_kb();
  for (const int alg : {0, 1}) {
    if (!(alg == 0 ? gmsh0 : gmsh1)) continue;
    double total = 0.0, s = 0.0;
    for (const GmshInput& in : inputs) {
      (void)timed_gmsh_recombine(in.pts, in.tris, alg, s);
      total += s;
    }
    (alg == 0 ? row.s_gmsh0 : row.s_gmsh1) = total;
  }
  return row;
}

}  // namespace

std::vector<SweepRow> run_sweep(const SweepOptions& opt,
                                const std::function<void(std::string_view)>& progress) {
  GmshSession session;
  std::vector<SweepRow> rows;
  for (int k = 0; k < opt.steps; ++k) {
    rows.push_back(sweep_row(k, opt));
    const SweepRow& r = rows.back();
    if (progress)
      progress(fmt::format("sweep k={} c={:.4f}: NT {} NQ {} background {:.3f} s conversion {:.3f} s", k, r.c,
                           r.nt, r.nq, r.s_background, r.s_conversion));
  }
  return rows;
}

double fitted_exponent(const std::vector<SweepRow>& rows, bool conversion, long min_nq) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const SweepRow& r : rows) {
    const double t = conversion ? r.s_conversion : r.s_background;
    if (r.nq < min_nq || t <= 0) continue;
    const double x = std::log(double(r.nq)), y = std::log(t);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
  }
  const double den = n * sxx - sx * sx;
  if (n < 2 || den <= 0) return NAN;
  return (n * sxy - sx * sy) / den;
}

std::string format_sweep(const std::vector<SweepRow>& rows) {
  std::string out =
      "cylinder sweep (c = 2^(-k/2) for k <= 7, then 2^(-3.5-0.6(k-7))); CPU s; paper = Table 1 (CPU s of "
      "the "
      "conversion and quality enhancement, Pentium III 500 MHz)\n";
  out += fmt::format(
      "{:>3} {:>8} {:>9} {:>9} {:>5} {:>4} {:>9} {:>9} {:>8} {:>8} {:>8} {:>6} {:>8} {:>6} | {:>6} {:>6} "
      "{:>6} "
      "{:>6}\n",
      "k", "c", "NT", "NQ", "tri", "inv", "bg s", "conv s", "quads/s", "RSS B/q", "gmsh0 s", "g0/aq",
      "gmsh1 s", "g1/aq", "pap NT", "pap NQ", "pap s", "pap/aq");
  auto gmsh = [](double s, double aq) {
    return s < 0 ? fmt::format(" {:>8} {:>6}", "-", "-") : fmt::format(" {:>8.4f} {:>6.2f}", s, s / aq);
  };
  for (const SweepRow& r : rows) {
    const double aq = std::max(r.s_conversion, 1e-12);
    out += fmt::format("{:>3} {:>8.5f} {:>9} {:>9} {:>5} {:>4} {:>9.4f} {:>9.4f} {:>8.0f} {:>8.0f}", r.k, r.c,
                       r.nt, r.nq, r.triangles_left, r.inverted, r.s_background, r.s_conversion, r.nq / aq,
                       1024.0 * r.peak_rss_kb / std::max(r.nq, 1L));
    out += gmsh(r.s_gmsh0, aq) + gmsh(r.s_gmsh1, aq);
    if (r.k >= 0 && r.k < static_cast<int>(kPaperNT.size()))
      out += fmt::format(" | {:>6} {:>6} {:>6.2f} {:>6.0f}", kPaperNT[r.k], kPaperNQ[r.k], kPaperSeconds[r.k],
                         kPaperSeconds[r.k] / aq);
    out += "\n";
  }
  out += fmt::format(
      "fitted exponent of time ∝ NQ^k (least squares on log-log, rows with NQ ≥ 10000): conversion {:.3f}, "
      "background {:.3f}; over the paper's rows (NQ ≥ 1000): today {:.3f}, paper {:.3f}\n"
      "gmshA s = Gmsh recombination algorithm A on the same triangles (the smaller of recombine()'s wall s "
      "and the "
      "call's CPU s; '-': not run, above the size limits), gA/aq = its time / aniquad's conv s; pap/aq = the "
      "paper's s / today's conv s\n"
      "RSS B/q = getrusage peak RSS after aniquad's row (before Gmsh's) / NQ (a high-water mark: monotone "
      "over "
      "the rows, so only the largest row's value is its own)\n",
      fitted_exponent(rows, true), fitted_exponent(rows, false), paper_rows_exponent(rows, false),
      paper_rows_exponent(rows, true));
  return out;
}

nlohmann::json sweep_json(const std::vector<SweepRow>& rows) {
  nlohmann::json j;
  for (const SweepRow& r : rows) {
    nlohmann::json row = {{"k", r.k},
                          {"c", r.c},
                          {"NT", r.nt},
                          {"NQ", r.nq},
                          {"triangles_left", r.triangles_left},
                          {"inverted", r.inverted},
                          {"seconds_background", r.s_background},
                          {"seconds_conversion", r.s_conversion},
                          {"quads_per_second", r.nq / std::max(r.s_conversion, 1e-12)},
                          {"peak_rss_kb", r.peak_rss_kb}};
    if (r.s_gmsh0 >= 0) row["seconds_gmsh_0"] = r.s_gmsh0;
    if (r.s_gmsh1 >= 0) row["seconds_gmsh_1"] = r.s_gmsh1;
    if (r.k < static_cast<int>(kPaperNT.size()))
      row["paper"] = {{"NT", kPaperNT[r.k]}, {"NQ", kPaperNQ[r.k]}, {"cpu_seconds", kPaperSeconds[r.k]}};
    j["rows"].push_back(row);
  }
  const double kc = fitted_exponent(rows, true), kb = fitted_exponent(rows, false);
  j["exponent_conversion"] = std::isnan(kc) ? nlohmann::json(nullptr) : nlohmann::json(kc);
  j["exponent_background"] = std::isnan(kb) ? nlohmann::json(nullptr) : nlohmann::json(kb);
  const double kt = paper_rows_exponent(rows, false), kp = paper_rows_exponent(rows, true);
  j["exponent_conversion_paper_rows"] = std::isnan(kt) ? nlohmann::json(nullptr) : nlohmann::json(kt);
  j["exponent_paper"] = std::isnan(kp) ? nlohmann::json(nullptr) : nlohmann::json(kp);
  return j;
}

}  // namespace aniquad::bench_detail
