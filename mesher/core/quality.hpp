#pragma once
// Quality measures of a patch mesh in its metric, the same everywhere (tests, benchmarks, the
// JSON report, the pictures; the paper's Fig. 23). Everything is measured in the parametric
// metric M stored at the nodes ("normalised space", Appendix A):
//   - edge length: metric::length(a, b, Ma, Mb), the mean of the end-metric lengths;
//   - corner angle (eq. A5) at node i of a face, from the edge to the next node to the edge to
//     the previous node, in the metric of node i; degrees; > 180 at a reflex corner;
//   - scaled Jacobian at a corner: the normalised cross product of the two corner edges after
//     mapping them by M_i^(1/2), = sin(metric angle); a face's value is the minimum over its
//     corners, for a triangle scaled by 2/√3 so that a triangle equilateral in the metric
//     gives 1 (a square in the metric gives 1; ≤ 0 means an inverted corner);
//   - triangle aspect (background meshes): with the metric at the centroid (log-Euclidean
//     mean of the three node metrics) decomposed into sizes h_big ≥ h_small along e_big,
//     e_small, ratio = extent of the triangle along e_big / extent along e_small, compared with
//     the metric's own anisotropy h_big / h_small (a triangle equilateral in the metric gives
//     ratio / anisotropy in [√3/2, 2/√3], depending on its orientation).
// Reports hold counts and sums, not only fractions, so the reports of several patches (or
// ranks) add up with combine().
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "mesher/core/mesh.hpp"

namespace aniquad {

/// Fixed-bin histogram on [lo, hi): bin k covers [lo + k w, lo + (k+1) w), w = (hi − lo)/n.
/// Values below lo count as underflow, values ≥ hi as overflow; NaN values are not counted.
struct Histogram {
  double lo = 0.0;
  double hi = 1.0;
  std::vector<std::int64_t> counts;
  std::int64_t underflow = 0;
  std::int64_t overflow = 0;

  Histogram() = default;
  /// Throws std::invalid_argument if n_bins < 1 or !(lo < hi).
  Histogram(double lo_, double hi_, int n_bins);
  void add(double x);
  [[nodiscard]] double bin_width() const { return (hi - lo) / static_cast<double>(counts.size()); }
  [[nodiscard]] double bin_lo(int k) const { return lo + k * bin_width(); }
  [[nodiscard]] std::int64_t total() const;  ///< all counted values, under/overflow included
  /// Adds other's counts. Throws std::invalid_argument if the binnings differ.
  void merge(const Histogram& other);
};

/// Running min / max / mean of a sample; empty: n == 0, min = +inf, max = −inf, mean NaN.
struct Stats {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  std::int64_t n = 0;
  void add(double x);
  void merge(const Stats& other);
  [[nodiscard]] double mean() const {
    return n > 0 ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
  }
};

struct QualityOptions {
  int length_bins = 30;  ///< metric edge length histogram on [0, length_max)
  double length_max = 3.0;
  int angle_bins = 36;  ///< min / max angle histograms on [0°, angle_max_deg)
  double angle_max_deg = 180.0;
  bool keep_values = true;  ///< fill the per-edge / per-face vectors of the report
};

struct QualityReport {
  // ---- counts ----
  std::int64_t n_nodes = 0;
  std::int64_t n_quads = 0;
  std::int64_t n_triangles = 0;
  std::int64_t n_inverted = 0;            ///< faces with !is_face_valid_uv
  std::int64_t n_interior_nodes = 0;      ///< not on the boundary, not isolated
  std::int64_t n_irregular_interior = 0;  ///< interior nodes with valence ≠ 4

  // ---- metric edge lengths (all live edges) ----
  std::int64_t n_edges = 0;
  Stats length;
  std::int64_t n_length_in_sqrt2 = 0;  ///< lengths in [1/√2, √2]
  std::int64_t n_length_in_2 = 0;      ///< lengths in [0.5, 2]
  Histogram length_hist;

  // ---- metric angles of quads, degrees ----
  Stats angle;                      ///< over all quad corners
  Stats quad_min_angle;             ///< over quads, of the per-quad minimum
  Stats quad_max_angle;             ///< over quads, of the per-quad maximum
  std::int64_t n_quads_45_135 = 0;  ///< quads with every angle in [45°, 135°]
  std::int64_t n_quads_60_120 = 0;  ///< quads with every angle in [60°, 120°]
  Histogram min_angle_hist;         ///< per-quad minimum angle (Fig. 23b)
  Histogram max_angle_hist;         ///< per-quad maximum angle (Fig. 23b)

  // ---- scaled Jacobian in metric space ----
  Stats sj_quads;
  Stats sj_triangles;

  // ---- triangles: metric-aligned aspect ratio ----
  Stats tri_aspect;                  ///< extent along e_big / extent along e_small
  Stats tri_anisotropy;              ///< h_big / h_small of the centroid metric
  Stats tri_aspect_over_anisotropy;  ///< ratio of the two, ≈ 1 when aligned with M

  // ---- raw values (when QualityOptions::keep_values) ----
  // Per-face vectors have one entry per live face, in index order (= the face index after
  // Mesh::compact()); combine() appends. Entries that do not apply are NaN.
  std::vector<double> edge_lengths;          ///< per live edge, index order
  std::vector<double> face_min_angle;        ///< degrees, every face
  std::vector<double> face_max_angle;        ///< degrees, every face
  std::vector<double> face_scaled_jacobian;  ///< every face
  std::vector<double> face_aspect;           ///< triangles: tri aspect ratio; quads NaN

  // ---- fractions (NaN when the denominator is 0) ----
  [[nodiscard]] double fraction_length_in_sqrt2() const;
  [[nodiscard]] double fraction_length_in_2() const;
  [[nodiscard]] double fraction_quads_45_135() const;
  [[nodiscard]] double fraction_quads_60_120() const;
  [[nodiscard]] double fraction_inverted() const;            ///< of all faces
  [[nodiscard]] double fraction_irregular_interior() const;  ///< of interior nodes
  [[nodiscard]] double mean_scaled_jacobian() const;         ///< over all faces
  [[nodiscard]] double min_scaled_jacobian() const;          ///< over all faces
};

/// Corner angles of a face in the metric (eq. A5), degrees.
struct FaceAngles {
  double min = 0.0;
  double max = 0.0;
};

/// Metric length of an edge: metric::length with the metrics of its end nodes.
[[nodiscard]] double metric_edge_length(const Mesh& m, EdgeH e);
/// Metric corner angles (eq. A5) of a live face, degrees, in face_nodes() order; returns the
/// number of corners (3 or 4).
int metric_corner_angles(const Mesh& m, FaceH f, std::array<double, 4>& deg);
/// Minimum and maximum metric corner angle of a live face, degrees.
[[nodiscard]] FaceAngles metric_angles(const Mesh& m, FaceH f);
/// Scaled Jacobian in metric space of a live face (see the file comment); 1 for a square
/// or an equilateral triangle in the metric, ≤ 0 when a corner is inverted.
[[nodiscard]] double scaled_jacobian(const Mesh& m, FaceH f);
/// The scaled Jacobian of every face, indexed by FaceH::idx (size n_faces_allocated();
/// NaN for deleted faces): per-quad quality for the output file.
[[nodiscard]] std::vector<double> face_scaled_jacobians(const Mesh& m);

struct TriangleAspect {
  double ratio = 0.0;       ///< extent along e_big / extent along e_small
  double anisotropy = 1.0;  ///< h_big / h_small of the centroid metric
};
/// Metric-aligned aspect ratio of a live triangle. Throws std::invalid_argument for a quad,
/// std::domain_error when a node metric is not SPD.
[[nodiscard]] TriangleAspect triangle_aspect(const Mesh& m, FaceH f);

/// Every measure of the file comment over the live entities of m. O(size of the mesh).
/// Throws std::domain_error when a triangle's node metric is not SPD (log-Euclidean mean).
[[nodiscard]] QualityReport measure_quality(const Mesh& m, const QualityOptions& opt = {});
/// Adds part's counts, statistics, histograms and raw values to total. A default-constructed
/// total (no histogram bins yet) takes part's binning. Throws std::invalid_argument when the
/// histogram binnings differ.
void combine(QualityReport& total, const QualityReport& part);
/// Empties r's raw per-edge and per-face vectors (a report that travels between ranks keeps its
/// counts, statistics and histograms only) and returns its per-face scaled Jacobians.
std::vector<double> take_face_values(QualityReport& r);

}  // namespace aniquad
