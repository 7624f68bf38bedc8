// background_bench: the background triangulation of the reference cases (plate, wing, nozzle)
// and the cylinder sweep c = 2^(-k/2), printed as a table. Not a test.
//   background_bench [k_max=14] [k_min=0] [repeats=3]   (k_min > 0: only the sweep k_min..k_max)
// Every sweep size runs `repeats` times (round the sizes); the row shows the run with the median CPU time,
// and the exponent k of time ∝ NT^k is fitted on the medians, both for CPU and for wall time (CPU seconds are
// robust to a loaded machine, wall seconds are what a user waits), and on the fastest CPU run per size.
#include <sys/resource.h>
#include <unistd.h>

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "mesher/background/background.hpp"
#include "mesher/cases/case.hpp"
#include "fe_bridge/process/process.hpp"
#include "mesher/core/quality.hpp"
#include "mesher/core/validate.hpp"

namespace {

using namespace aniquad;

double peak_rss_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) * 1024.0;
}

/// Resident set size now (bytes), from /proc/self/statm.
double rss_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return NAN;
  long pages = 0, resident = 0;
  const int n = std::fscanf(f, "%ld %ld", &pages, &resident);
  std::fclose(f);
  return n == 2 ? static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) : NAN;
}

/// Least-squares slope of log(y) against log(x).
double fit_exponent(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += std::log(x[i]);
    my += std::log(y[i]);
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxy / sxx;
}

struct Row {
  std::string name;
  long nt = 0;
  double cpu = 0;  // process CPU seconds of mesh_background (robust to a loaded machine)
  double s_curves = 0, s_parity = 0, s_initial = 0, s_refine = 0, s_improve = 0, s_mesh = 0, s_total = 0;
  double frac_in = 0;
  double mean_len = 0;
  double nt_unit = 0;  // metric area / (√3/4): the triangle count of an ideal unit mesh
  long n_inverted = 0;
  bool valid = true;
  double aspect0 = NAN, aniso0 = NAN;  // cylinder: triangles touching θ = 0
};

Row run(const std::string& name, const Case& c) {
  Row r;
  r.name = name;
  const std::clock_t c0 = std::clock();
  const BackgroundResult res = mesh_background(c.model, *c.metric);
  r.cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  r.nt = res.n_triangles;
  r.s_curves = res.seconds.curves;
  r.s_parity = res.seconds.parity;
  r.s_initial = res.seconds.initial;
  r.s_refine = res.seconds.refine;
  r.s_improve = res.seconds.improve;
  r.s_mesh = res.seconds.to_mesh;
  r.s_total = res.seconds.wall;
  QualityOptions qo;
  qo.keep_values = false;
  QualityReport total;
  double asum = 0, nsum = 0;
  long na = 0;
  for (const PatchMesh& pm : res.patches) {
    combine(total, measure_quality(pm.mesh, qo));
    pm.mesh.for_each_face([&](FaceH f) {
      const auto v = pm.mesh.face_nodes(f);
      const Mat2 M = (pm.mesh.metric(v[0]) + pm.mesh.metric(v[1]) + pm.mesh.metric(v[2])) / 3.0;
      r.nt_unit += face_area_uv(pm.mesh, f) * std::sqrt(M.determinant()) / (std::sqrt(3.0) / 4.0);
    });
    r.valid = r.valid && validate(pm.mesh).ok();
    if (c.name != "cylinder") continue;
    pm.mesh.for_each_face([&](FaceH f) {
      bool at0 = false;
      for (NodeH n : pm.mesh.face_nodes(f))
        if (n.is_valid() && std::abs(std::atan2(pm.mesh.xyz(n).y(), pm.mesh.xyz(n).x())) < 1e-9) at0 = true;
      if (!at0) return;
      const TriangleAspect ta = triangle_aspect(pm.mesh, f);
      asum += ta.ratio;
      nsum += ta.anisotropy;
      ++na;
    });
  }
  r.frac_in = total.fraction_length_in_sqrt2();
  r.mean_len = total.length.mean();
  r.n_inverted = total.n_inverted;
  if (na > 0) {
    r.aspect0 = asum / na;
    r.aniso0 = nsum / na;
  }
  return r;
}

void print_header() {
  std::printf("%-14s %9s %7s %7s %7s %7s %7s %7s %7s %7s %7s %6s %6s %4s %5s %8s %7s %7s\n", "case", "NT",
              "curves", "parity", "init", "refine", "improve", "to_mesh", "wall", "cpu", "NT_unit", "mean_l",
              "in√2", "inv", "valid", "cpu/MT", "asp@0", "M@0");
}

void print(const Row& r) {
  std::printf(
      "%-14s %9ld %7.3f %7.4f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.0f %6.3f %6.3f %4ld %5s %8.2f %7.2f "
      "%7.2f\n",
      r.name.c_str(), r.nt, r.s_curves, r.s_parity, r.s_initial, r.s_refine, r.s_improve, r.s_mesh, r.s_total,
      r.cpu, r.nt_unit, r.mean_len, r.frac_in, r.n_inverted, r.valid ? "yes" : "NO",
      r.cpu / (static_cast<double>(r.nt) * 1e-6), r.aspect0, r.aniso0);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  aniquad::keep_freed_memory();  // as the aniquad command line (fe_bridge/process/process.hpp)
  try {
    const int k_max = argc > 1 ? std::atoi(argv[1]) : 14;
    const int k_min = argc > 2 ? std::atoi(argv[2]) : 0;  // > 0: the sweep only, from k_min
    const int repeats = std::max(1, argc > 3 ? std::atoi(argv[3]) : 3);
    print_header();
    if (k_min == 0)
      for (const char* name : {"plate", "wing", "nozzle"}) print(run(name, make_case(name)));
    std::vector<double> nts, cpus, walls, cpu_mins;
    // Repetitions go round the sizes (all sizes, then all again): the machine's speed drifts
    // over minutes, and consecutive repeats of one size put the drift into the exponent.
    std::vector<Case> cases;
    for (int k = k_min; k <= k_max; ++k)
      cases.push_back(make_case("cylinder", {{"c", std::pow(2.0, -0.5 * k)}}));
    std::vector<std::vector<Row>> rows(cases.size());
    double rss0 = 0.0;
    for (int rep = 0; rep < repeats; ++rep)
      for (std::size_t i = 0; i < cases.size(); ++i) {
        if (rep == 0 && i + 1 == cases.size()) rss0 = rss_bytes();
        rows[i].push_back(run("cylinder k=" + std::to_string(k_min + static_cast<int>(i)), cases[i]));
      }
    for (std::size_t i = 0; i < cases.size(); ++i) {
      std::vector<Row>& rs = rows[i];
      std::vector<double> wall;
      for (const Row& r : rs) wall.push_back(r.s_total);
      std::sort(rs.begin(), rs.end(), [](const Row& a, const Row& b) { return a.cpu < b.cpu; });
      std::sort(wall.begin(), wall.end());
      const Row& med = rs[rs.size() / 2];
      print(med);
      if (med.nt >= 20000) {
        nts.push_back(static_cast<double>(med.nt));
        cpus.push_back(med.cpu);
        cpu_mins.push_back(rs.front().cpu);
        walls.push_back(wall[wall.size() / 2]);
      }
      if (i + 1 == cases.size()) {
        // The high-water mark once the largest case has run: the whole process (Gmsh, the
        // models, and the heap that keep_freed_memory keeps from earlier cases) per triangle.
        const double peak = peak_rss_bytes();
        std::printf(
            "largest case: peak RSS of the process %.0f MB, %.0f bytes per triangle (%.0f MB resident "
            "before its first run)\n",
            peak / 1e6, peak / static_cast<double>(med.nt), rss0 / 1e6);
      }
    }
    if (nts.size() >= 2) {
      std::printf("median of %d runs per size (round the sizes); NT >= 20000, %zu sizes, largest NT %.0f\n",
                  repeats, nts.size(), nts.back());
      std::printf("  cpu : %.2f s per million triangles at the largest size, fitted k (time ∝ NT^k) %.3f\n",
                  cpus.back() / (nts.back() * 1e-6), fit_exponent(nts, cpus));
      std::printf("  wall: %.2f s per million triangles at the largest size, fitted k (time ∝ NT^k) %.3f\n",
                  walls.back() / (nts.back() * 1e-6), fit_exponent(nts, walls));
      // A loaded or throttled machine only ever adds time: the fastest of the runs is the
      // estimate least disturbed by it (the medians above include the drift).
      std::printf(
          "  cpu, fastest of the %d runs per size: %.2f s per million triangles at the largest size, "
          "fitted k %.3f\n",
          repeats, cpu_mins.back() / (nts.back() * 1e-6), fit_exponent(nts, cpu_mins));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
