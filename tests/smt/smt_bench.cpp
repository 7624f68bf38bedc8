// smt_bench: robustness over seeded random cases and a size sweep of the SMT.
//   smt_bench [n_random=2000] [max_quads=1000000] [--level] [--verbose] [--worst] [--passes N] [--nopost]
//             [--unguarded] [--no-transition] [--front-split] [--fast] [--gmsh]
// Prints: all-quad %, inverted, failures over the random family (--gmsh: with Gmsh's all-quad
// pipelines on the same cases, means of the figures side by side); then for the graded
// (cylinder-like) structured anisotropic triangulations NQ, seconds, quads/s, the fitted
// exponent k of t ∝ NQ^k, the process's peak RSS (input mesh included; sizes grow, so the
// largest case sets it) per quad, and quality figures (mesher/core/quality.hpp).
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "adapt/mesh_metric_field.hpp"
#include "fe_bridge/bench/bench.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/core/quality.hpp"
#include "mesher/core/surface.hpp"
#include "mesher/core/surface_check.hpp"
#include "mesher/core/validate.hpp"
#include "mesher/smt/smt.hpp"
#include "tests/support/random_trimesh_gmsh.hpp"

using namespace aniquad;

namespace {

long peak_rss_kb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

void print_quality(const Mesh& m) {
  QualityOptions qo;
  qo.keep_values = false;
  const QualityReport q = measure_quality(m, qo);
  std::printf(
      "    quality: inverted %lld, lengths in [1/√2,√2] %.1f%%, in [0.5,2] %.1f%%, angles min/mean/max "
      "%.1f/%.1f/%.1f°, quads all angles in [45,135] %.1f%%, [60,120] %.1f%%, irregular interior %.1f%%\n",
      static_cast<long long>(q.n_inverted), 100.0 * q.n_length_in_sqrt2 / std::max<double>(1, q.n_edges),
      100.0 * q.n_length_in_2 / std::max<double>(1, q.n_edges), q.angle.min, q.angle.mean(), q.angle.max,
      100.0 * q.n_quads_45_135 / std::max<double>(1, q.n_quads),
      100.0 * q.n_quads_60_120 / std::max<double>(1, q.n_quads),
      100.0 * q.n_irregular_interior / std::max<double>(1, q.n_interior_nodes));
}

// The worst face by metric scaled Jacobian, with each corner's angle, whether its node is on
// the boundary and its number of faces (where to look for the cause).
void print_worst(const Mesh& m, int seed) {
  FaceH w;
  double ws = 2.0;
  m.for_each_face([&](FaceH f) {
    const double s = scaled_jacobian(m, f);
    if (s < ws) ws = s, w = f;
  });
  if (!w.is_valid()) return;
  std::array<double, 4> deg{};
  const int k = metric_corner_angles(m, w, deg);
  const auto ns = m.face_nodes(w);
  std::printf("  seed %d worst face %d sj %.4f:", seed, w.idx, ws);
  for (int j = 0; j < k; ++j)
    std::printf(" [%s f%d %.1f°]", m.is_boundary(ns[j]) ? "B" : "I",
                static_cast<int>(m.faces_around(ns[j]).size()), deg[j]);
  std::printf("\n");
}

// The metric of a random case's triangles as a field on the plane (the project's own
// interpolation, log-Euclidean in the containing triangle): what the nodes Gmsh's subdivision
// adds get, the case's metric being given only at the triangles' nodes.
adapt::MeshMetricField triangle_metric(const Mesh& m) {
  FeMesh fe;
  std::vector<Mat3> M;
  std::vector<std::int64_t> id(static_cast<std::size_t>(m.n_nodes_allocated()), -1);
  m.for_each_node([&](NodeH n) {
    id[static_cast<std::size_t>(n.idx)] = static_cast<std::int64_t>(fe.nodes.size());
    fe.nodes.push_back(m.xyz(n));
    Mat3 M3 = Mat3::Identity();  // the plane's normal direction: any size, never used
    M3.topLeftCorner<2, 2>() = m.metric(n);
    M.push_back(M3);
  });
  m.for_each_face([&](FaceH f) {
    const auto ns = m.face_nodes(f);
    fe.add_cell({id[static_cast<std::size_t>(ns[0].idx)], id[static_cast<std::size_t>(ns[1].idx)],
                 id[static_cast<std::size_t>(ns[2].idx)]});
  });
  return {std::move(fe), std::move(M), "random case"};
}

/// Means over the random family of one pipeline's all-quad, uninverted meshes.
struct FamilyFigures {
  int runs = 0, broken = 0, all_quad = 0, uninverted = 0, measured = 0;
  double len = 0, ang = 0, sj = 0, irr = 0, worst_sj = 2.0;
  void add(const Mesh& m) {
    ++runs;
    int inv = 0;
    m.for_each_face([&](FaceH f) { inv += is_face_valid_uv(m, f) ? 0 : 1; });
    all_quad += m.n_triangles() == 0, uninverted += inv == 0;
    if (m.n_triangles() != 0 || inv != 0) return;
    ++measured;
    const QualityReport q = bench_detail::quality_of(m);
    len += q.fraction_length_in_sqrt2(), ang += q.fraction_quads_45_135(), sj += q.min_scaled_jacobian();
    worst_sj = std::min(worst_sj, q.min_scaled_jacobian());
    irr +=
        static_cast<double>(q.n_irregular_interior) / std::max<double>(1.0, static_cast<double>(q.n_quads));
  }
  void print(const char* name) const {
    const double n = std::max(1, measured);
    std::printf("  %-44s %5d %6d %6d %6d | %7.4f %7.4f %7.4f %7.4f %7.4f\n", name, runs, broken, all_quad,
                uninverted, len / n, ang / n, sj / n, worst_sj, irr / n);
  }
};

}  // namespace

int main(int argc, char** argv) {
  int n_random = 2000;
  int max_quads = 1000000;
  bool verbose = false;
  bool worst = false;
  bool with_gmsh = false;
  SmtOptions opt;
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--level"))
      opt.selection = BaseSelection::Level;
    else if (!std::strcmp(argv[i], "--verbose"))
      verbose = true;
    else if (!std::strcmp(argv[i], "--worst"))
      worst = true;
    else if (!std::strcmp(argv[i], "--passes") && i + 1 < argc)
      opt.smoothing_passes = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--gmsh"))
      with_gmsh = true;
    else if (!std::strcmp(argv[i], "--fast"))
      use_fast_preset(opt);
    else if (!std::strcmp(argv[i], "--nopost"))
      opt.post = false;
    else if (!std::strcmp(argv[i], "--unguarded"))
      opt.guarded_smoothing = false;
    else if (!std::strcmp(argv[i], "--no-neighbours"))
      opt.smooth_neighbours = false;
    else if (!std::strcmp(argv[i], "--no-transition"))
      opt.transition_seams = false;
    else if (!std::strcmp(argv[i], "--front-split"))
      opt.front_splitting = true;
    else if (!std::strcmp(argv[i], "--no-enhance"))
      opt.structural_enhancement = false, opt.seaming = false;
    else
      pos.emplace_back(argv[i]);
  }
  if (!pos.empty()) n_random = std::atoi(pos[0].c_str());
  if (pos.size() > 1) max_quads = std::atoi(pos[1].c_str());

  FamilyFigures aniquad_row, gmsh_rows[2];
  int all_quad = 0, inverted = 0, failures = 0, invalid = 0, off_surface = 0;
  long total_quads = 0;
  SmtCounts sum;
  double q_len = 0, q_ang = 0, q_sj = 0, q_irr = 0;
  int q_n = 0;
  for (int s = 1; s <= n_random; ++s) {
    Mesh m = test::random_trimesh(static_cast<std::uint64_t>(s),
                                  test::random_tri_family(static_cast<std::uint64_t>(s)));
    if (with_gmsh) {
      // A Gmsh user after all quads meshes at twice the size, recombines and subdivides: the
      // same triangles are that background for the metric 4 M (edges twice as long in it), and
      // Gmsh's quads are measured in 4 M, as aniquad's in M.
      Mesh bg = m;
      bg.for_each_node([&](NodeH n) { bg.set_metric(n, 4.0 * bg.metric(n)); });
      const adapt::MeshMetricField field3(triangle_metric(bg));
      const PlaneXY plane;
      const SurfaceMetric field(plane, field3);
      std::vector<Vec2> pts;
      std::vector<std::array<int, 3>> tris;
      bench_detail::gmsh_input(bg, pts, tris);
      for (int k = 0; k < 2; ++k) {
        try {
          gmsh_rows[k].add(bench_detail::mesh_from_gmsh(bg, gmsh_recombine(pts, tris, k + 2), field, 1));
        } catch (const std::exception& e) {  // Gmsh's elements are no mesh (an edge used twice one way)
          ++gmsh_rows[k].runs, ++gmsh_rows[k].broken;
          if (verbose) std::printf("  seed %d: gmsh alg %d: %s\n", s, k + 2, e.what());
        }
      }
    }
    const SmtResult r = convert_to_quads(m, opt);
    if (with_gmsh) aniquad_row.add(m);
    int inv = 0;
    m.for_each_face([&](FaceH f) { inv += is_face_valid_uv(m, f) ? 0 : 1; });
    const ValidationReport vr = validate(m);
    const bool ok_valid = vr.ok();
    const SurfaceCheck sc = check_on_surface(m, nullptr);  // the plane: folds and collapsed edges
    off_surface += sc.ok() ? 0 : 1;
    if (verbose && !sc.ok()) std::printf("  seed %d: invalid on the surface: %s\n", s, sc.summary().c_str());
    inverted += inv;
    invalid += ok_valid ? 0 : 1;
    total_quads += m.n_quads();
    if (r.status == SmtStatus::Done && m.n_triangles() == 0)
      ++all_quad;
    else
      ++failures;
    if (worst) print_worst(m, s);
    if (m.n_triangles() == 0) {
      QualityOptions qo;
      qo.keep_values = false;
      const QualityReport q = measure_quality(m, qo);
      q_len += q.fraction_length_in_sqrt2(), q_ang += q.fraction_quads_45_135(),
          q_sj += q.min_scaled_jacobian();
      q_irr += static_cast<double>(q.n_irregular_interior);
      ++q_n;
    }
    sum.quads_front += r.counts.quads_front;
    sum.quads_closing += r.counts.quads_closing;
    sum.quads_pairing += r.counts.quads_pairing;
    sum.fallback_rings += r.counts.fallback_rings;
    sum.fallback_moves += r.counts.fallback_moves;
    sum.seams += r.counts.seams;
    sum.splits += r.counts.splits;
    sum.transition_seams += r.counts.transition_seams;
    sum.front_splits += r.counts.front_splits;
    if (verbose && (r.status != SmtStatus::Done || inv || !ok_valid))
      std::printf("  seed %d: %s, inverted %d, valid %d %s\n", s, r.message.c_str(), inv, ok_valid ? 1 : 0,
                  vr.summary().substr(0, 300).c_str());
  }
  std::printf(
      "random family: %d cases, all-quad %.2f%%, inverted %d, invalid %d, invalid on the surface %d, "
      "failures %d, "
      "quads %ld\n",
      n_random, 100.0 * all_quad / std::max(1, n_random), inverted, invalid, off_surface, failures,
      total_quads);
  std::printf(
      "  quads by front %d, closing %d, pairing %d; fallback rings %d (in %.2f%% of quads), moves %d; "
      "seams %d (transition %d), divisions %d, front splits %d\n",
      sum.quads_front, sum.quads_closing, sum.quads_pairing, sum.fallback_rings,
      100.0 * sum.fallback_rings / std::max<double>(1, static_cast<double>(total_quads)), sum.fallback_moves,
      sum.seams, sum.transition_seams, sum.splits, sum.front_splits);

  q_n = std::max(q_n, 1);
  std::printf(
      "  mean over the all-quad cases: lengths in [1/√2,√2] %.4f, quads in [45°,135°] %.4f, min SJ %.4f, "
      "irregular interior nodes %.1f\n",
      q_len / q_n, q_ang / q_n, q_sj / q_n, q_irr / q_n);
  if (with_gmsh) {
    std::printf(
        "  against Gmsh's all-quad pipelines on the same cases (the triangles as their background at "
        "twice the size, recombination, subdivision, measured in 4 M); broken: elements that are no "
        "mesh (an edge used twice one way); means over the all-quad, uninverted meshes\n");
    std::printf("  %-44s %5s %6s %6s %6s | %7s %7s %7s %7s %7s\n", "", "runs", "broken", "allq", "noinv",
                "L√2", "A45", "minSJ", "worstSJ", "irr/q");
    aniquad_row.print("aniquad (the triangles in M)");
    gmsh_rows[0].print("Gmsh simple + subdivision (alg 2)");
    gmsh_rows[1].print("Gmsh Blossom + subdivision (alg 3)");
  }
  std::printf("size sweep (graded anisotropic triangulations, local smoothing on):\n");
  std::printf("  %10s %10s %10s %12s %10s %12s\n", "NT", "NQ", "seconds", "quads/s", "fallback",
              "peakRSS B/q");
  std::vector<double> lx, ly;
  for (int target = 1000; target <= max_quads; target *= 4) {
    Mesh m = test::graded_trimesh(1, target);
    const int nt = m.n_triangles();
    const auto t0 = std::chrono::steady_clock::now();
    const SmtResult r = convert_to_quads(m, opt);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long rss1 = peak_rss_kb();
    std::printf("  %10d %10d %10.3f %12.0f %10d %12.0f  (front %.3f s, fallback %.3f s, post %.3f s) %s\n",
                nt, r.n_quads, sec, r.n_quads / sec, r.counts.fallback_rings,
                1024.0 * static_cast<double>(rss1) / std::max(1, r.n_quads), r.seconds_front,
                r.seconds_fallback, r.seconds_post, r.status == SmtStatus::Done ? "" : r.message.c_str());
    lx.push_back(std::log(r.n_quads));
    ly.push_back(std::log(sec));
    if (target == 4000 || target * 4 > max_quads) print_quality(m);
  }
  if (lx.size() >= 2) {
    const std::size_t n = lx.size();
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < n; ++i) mx += lx[i] / n, my += ly[i] / n;
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < n; ++i)
      sxy += (lx[i] - mx) * (ly[i] - my), sxx += (lx[i] - mx) * (lx[i] - mx);
    std::printf("  fitted exponent k (t ∝ NQ^k): %.3f\n", sxy / sxx);
  }
  return failures == 0 && inverted == 0 && invalid == 0 ? 0 : 1;
}
