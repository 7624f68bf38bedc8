// ---------------------------------------------------------------------------------------
//  aniquad example 02: the wing of the paper's §4.2
//
//  A planar trapezoidal wing (chord 1 at the root, 0.4 at the tip, span 2) with a metric
//  that packs long thin elements along the leading edge, as a flow solver wants them near
//  a boundary layer. The whole pipeline runs in memory through aniquad::mesh_quads, and the
//  result is written for a solver with io::write_h5 (HDF5 + an XDMF sidecar that ParaView
//  and meshio open).
//
//  The paper's claim for this example is that both the anisotropic and the isotropic
//  character of the metric survive the conversion (its Fig. 18). We measure it: for each
//  quad, the metric at its centroid gives the sizes h_big >= h_small along e_big, e_small;
//  the quad's extents along e_big and e_small give its aspect ratio in the metric's own
//  frame. Where the metric is stretched (h_big / h_small >= 4) the quads must be as
//  stretched as the metric asks (aspect / anisotropy near 1); where it is isotropic
//  (<= 1.25) they must be near squares. A picture colours the quads by their aspect.
//
//  Run:   ./02_wing --out out/      (the paper's size; --px 640 for smaller pictures)
//         ./02_wing --small         (the case's own sizes: about a tenth of the elements)
// ---------------------------------------------------------------------------------------
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>

#include "examples/example_util.hpp"
#include "fe_bridge/api/api.hpp"
#include "io/pictures.hpp"
#include "io/write_h5.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

using namespace aniquad;

namespace {

/// One quad against the metric at its centroid (plane z = 0: the xy block of M).
struct QuadVsMetric {
  double anisotropy = 1.0;  ///< h_big / h_small of the metric
  double aspect = 1.0;      ///< extent along e_big / extent along e_small
  int unit_edges = 0;       ///< of its 4 edges, those of metric length in [1/√2, √2]
};

/// Metric length of the segment ab: the mean of its lengths in the metrics at a and at b
/// (as mesher/core/quality.hpp measures edges).
double metric_length(const Vec3& a, const Vec3& b, const MetricField& metric) {
  const Vec3 e = b - a;
  return 0.5 * (std::sqrt(e.dot(metric.at(a) * e)) + std::sqrt(e.dot(metric.at(b) * e)));
}

QuadVsMetric quad_vs_metric(const OutputMesh& m, std::size_t q, const MetricField& metric) {
  Vec3 c = Vec3::Zero();
  for (const std::int64_t n : m.quads[q]) c += 0.25 * m.nodes[static_cast<std::size_t>(n)];
  const Mat2 M = metric.at(c).topLeftCorner<2, 2>();
  const Eigen::SelfAdjointEigenSolver<Mat2> eig(M);  // ascending: λ0 ↔ the big size
  const Vec2 e_big = eig.eigenvectors().col(0), e_small = eig.eigenvectors().col(1);
  double lo_b = std::numeric_limits<double>::infinity(), hi_b = -lo_b, lo_s = lo_b, hi_s = hi_b;
  for (const std::int64_t n : m.quads[q]) {
    const Vec2 p = m.nodes[static_cast<std::size_t>(n)].head<2>();
    lo_b = std::min(lo_b, p.dot(e_big)), hi_b = std::max(hi_b, p.dot(e_big));
    lo_s = std::min(lo_s, p.dot(e_small)), hi_s = std::max(hi_s, p.dot(e_small));
  }
  QuadVsMetric v{std::sqrt(eig.eigenvalues()(1) / eig.eigenvalues()(0)), (hi_b - lo_b) / (hi_s - lo_s)};
  for (int k = 0; k < 4; ++k) {
    const double l = metric_length(m.nodes[static_cast<std::size_t>(m.quads[q][k])],
                                   m.nodes[static_cast<std::size_t>(m.quads[q][(k + 1) % 4])], metric);
    v.unit_edges += l >= std::sqrt(0.5) && l <= std::sqrt(2.0);
  }
  return v;
}

struct Region {
  const char* name;
  int n = 0, unit_edges = 0;
  double anisotropy = 0.0, aspect = 0.0, ratio = 0.0, sj = 0.0;  ///< sums
  void add(const QuadVsMetric& v, double scaled_jacobian) {
    ++n, anisotropy += v.anisotropy, aspect += v.aspect, ratio += v.aspect / v.anisotropy,
        sj += scaled_jacobian, unit_edges += v.unit_edges;
  }
  void print() const {
    std::printf(
        "  %-12s %5d quads: metric anisotropy %5.2f, quad aspect %5.2f, aspect/anisotropy %4.2f, quad edges "
        "of metric length in [1/sqrt2, sqrt2] %5.1f%%, mean scaled Jacobian (metric) %.3f\n",
        name, n, anisotropy / n, aspect / n, ratio / n, 25.0 * unit_edges / n, sj / n);
  }
};

}  // namespace

int main(int argc, char** argv) {
  const examples::Args args = examples::parse_args(argc, argv);
  const GmshSession gmsh;

  // Step 1: the case and its metric (the case's parameters are printed for the record).
  std::map<std::string, double> params;
  // The case's sizes give ~700 triangles; the paper's wing has 6360: all sizes times 1/3
  // (the count grows like 1/scale^2) brings it to the paper's.
  params["scale"] = args.small ? 1.0 : 1.0 / 3.0;
  const Case wing = make_case("wing", params);
  std::printf("case wing: %s\n", wing.metric->describe().c_str());

  // Step 2: the pipeline, with one line of progress per stage and patch.
  const QuadMesh r = mesh_quads(wing.model, *wing.metric, {}, [](std::string_view line) {
    std::printf("  %.*s\n", static_cast<int>(line.size()), line.data());
  });

  // Step 3: what came out, measured in the metric (the paper's quality measures).
  const QualityReport& q = r.report.quality;
  long nt = 0;
  for (const PatchReport& p : r.report.patches) nt += p.n_background_triangles;
  std::printf(
      "wing: %ld background triangles -> %zu nodes, %zu quads, %zu triangles left, %lld inverted "
      "(paper: 6360 -> 3336 nodes, 3176 quads)\n",
      nt, r.mesh.nodes.size(), r.mesh.quads.size(), r.mesh.triangles.size(),
      static_cast<long long>(q.n_inverted));
  std::printf("  metric edge lengths in [1/sqrt2, sqrt2]: %.1f%%, in [1/2, 2]: %.1f%%\n",
              100 * q.fraction_length_in_sqrt2(), 100 * q.fraction_length_in_2());
  std::printf("  quads with all angles in [45,135]: %.1f%%, mean / min scaled Jacobian: %.3f / %.3f\n",
              100 * q.fraction_quads_45_135(), q.mean_scaled_jacobian(), q.min_scaled_jacobian());
  std::printf("  seconds: background %.2f, quads %.2f\n", r.report.seconds_background,
              r.report.seconds_quads);

  // Step 4: anisotropic and isotropic regions, quad by quad (means over each region).
  Region stretched{"anisotropic"}, round{"isotropic"};
  std::vector<double> log_aspect;
  for (std::size_t i = 0; i < r.mesh.quads.size(); ++i) {
    const QuadVsMetric v = quad_vs_metric(r.mesh, i, *wing.metric);
    log_aspect.push_back(std::log10(v.aspect));
    if (v.anisotropy >= 4.0) stretched.add(v, r.mesh.quad_quality[i]);
    if (v.anisotropy <= 1.25) round.add(v, r.mesh.quad_quality[i]);
  }
  std::printf("regions (anisotropic: metric h_big/h_small >= 4; isotropic: <= 1.25):\n");
  stretched.print();
  round.print();

  // Step 5: files for the solver and pictures for us: quality, and the aspect ratio.
  io::write_h5(r.mesh, args.out + "/wing.h5");
  io::draw_mesh_quality(r.mesh, {}, args.out + "/wing.png",
                        args.picture("wing: " + std::to_string(r.mesh.quads.size()) + " quads"));
  io::MeshPictureOptions aspect = args.picture("wing: quad aspect ratio");
  aspect.quality_label = "log10 aspect ratio (metric asks up to 20:1)";
  aspect.quality_hi = std::log10(20.0);
  aspect.draw_edges = false;  // the thin layers would be all edge lines
  io::draw_mesh_quality(r.mesh, log_aspect, args.out + "/wing_aspect.png", aspect);
  std::printf("wrote %s/wing.h5, wing.xdmf, wing.png, wing_aspect.png\n", args.out.c_str());
  // Both characters kept: stretched quads as stretched as asked (within 2x), round ones
  // below 2:1 on average.
  const double stretch = stretched.n > 0 ? stretched.ratio / stretched.n : 0.0;
  const bool preserved = stretch > 0.5 && stretch < 2.0 && round.n > 0 && round.aspect / round.n < 2.0;
  return r.mesh.quads.empty() || !r.mesh.triangles.empty() || !preserved ? 1 : 0;
}
