// measure_quality() and combine(): the mesh-wide quality report (see quality.hpp).
#include "mesher/core/quality.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace aniquad {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Angle classes are closed intervals; the slack keeps an exact 45° / 60° corner (a rhombus,
// an equilateral triangle) inside despite the round-off of eq. A5.
constexpr double kAngleSlackDeg = 1e-9;

double ratio(std::int64_t num, std::int64_t den) {
  return den > 0 ? static_cast<double>(num) / static_cast<double>(den) : kNaN;
}

void measure_nodes(const Mesh& m, QualityReport& r) {
  m.for_each_node([&](NodeH n) {
    if (m.is_boundary(n)) return;  // isolated nodes count as boundary
    ++r.n_interior_nodes;
    if (m.valence(n) != 4) ++r.n_irregular_interior;
  });
}

void measure_edges(const Mesh& m, const QualityOptions& opt, QualityReport& r) {
  const double lo1 = std::numbers::sqrt2 / 2.0;
  const double hi1 = std::numbers::sqrt2;
  if (opt.keep_values) r.edge_lengths.reserve(static_cast<std::size_t>(m.n_edges()));
  m.for_each_edge([&](EdgeH e) {
    const double l = metric_edge_length(m, e);
    ++r.n_edges;
    r.length.add(l);
    r.length_hist.add(l);
    if (l >= lo1 && l <= hi1) ++r.n_length_in_sqrt2;
    if (l >= 0.5 && l <= 2.0) ++r.n_length_in_2;
    if (opt.keep_values) r.edge_lengths.push_back(l);
  });
}

void measure_quad_angles(const std::array<double, 4>& deg, QualityReport& r) {
  double lo = deg[0];
  double hi = deg[0];
  for (double a : deg) {
    r.angle.add(a);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  r.quad_min_angle.add(lo);
  r.quad_max_angle.add(hi);
  r.min_angle_hist.add(lo);
  r.max_angle_hist.add(hi);
  if (lo >= 45.0 - kAngleSlackDeg && hi <= 135.0 + kAngleSlackDeg) ++r.n_quads_45_135;
  if (lo >= 60.0 - kAngleSlackDeg && hi <= 120.0 + kAngleSlackDeg) ++r.n_quads_60_120;
}

void measure_faces(const Mesh& m, const QualityOptions& opt, QualityReport& r) {
  if (opt.keep_values) {
    const auto nf = static_cast<std::size_t>(m.n_faces());
    r.face_min_angle.reserve(nf);
    r.face_max_angle.reserve(nf);
    r.face_scaled_jacobian.reserve(nf);
    r.face_aspect.reserve(nf);
  }
  m.for_each_face([&](FaceH f) {
    if (!is_face_valid_uv(m, f)) ++r.n_inverted;
    std::array<double, 4> deg{};
    const int k = metric_corner_angles(m, f, deg);
    const double sj = scaled_jacobian(m, f);
    double aspect = kNaN;
    if (k == 4) {
      measure_quad_angles(deg, r);
      r.sj_quads.add(sj);
    } else {
      r.sj_triangles.add(sj);
      const TriangleAspect ta = triangle_aspect(m, f);
      aspect = ta.ratio;
      r.tri_aspect.add(ta.ratio);
      r.tri_anisotropy.add(ta.anisotropy);
      r.tri_aspect_over_anisotropy.add(ta.ratio / ta.anisotropy);
    }
    if (opt.keep_values) {
      r.face_min_angle.push_back(*std::min_element(deg.begin(), deg.begin() + k));
      r.face_max_angle.push_back(*std::max_element(deg.begin(), deg.begin() + k));
      r.face_scaled_jacobian.push_back(sj);
      r.face_aspect.push_back(aspect);
    }
  });
}

template <class T>
void append(std::vector<T>& a, const std::vector<T>& b) {
  a.insert(a.end(), b.begin(), b.end());
}

}  // namespace

QualityReport measure_quality(const Mesh& m, const QualityOptions& opt) {
  QualityReport r;
  r.length_hist = Histogram(0.0, opt.length_max, opt.length_bins);
  r.min_angle_hist = Histogram(0.0, opt.angle_max_deg, opt.angle_bins);
  r.max_angle_hist = Histogram(0.0, opt.angle_max_deg, opt.angle_bins);
  r.n_nodes = m.n_nodes();
  r.n_quads = m.n_quads();
  r.n_triangles = m.n_triangles();
  measure_nodes(m, r);
  measure_edges(m, opt, r);
  measure_faces(m, opt, r);
  return r;
}

void combine(QualityReport& t, const QualityReport& p) {
  // Histograms first: they are the only part that can refuse, and t stays unchanged then.
  Histogram lh = t.length_hist, mnh = t.min_angle_hist, mxh = t.max_angle_hist;
  lh.merge(p.length_hist);
  mnh.merge(p.min_angle_hist);
  mxh.merge(p.max_angle_hist);
  t.length_hist = std::move(lh);
  t.min_angle_hist = std::move(mnh);
  t.max_angle_hist = std::move(mxh);

  t.n_nodes += p.n_nodes;
  t.n_quads += p.n_quads;
  t.n_triangles += p.n_triangles;
  t.n_inverted += p.n_inverted;
  t.n_interior_nodes += p.n_interior_nodes;
  t.n_irregular_interior += p.n_irregular_interior;
  t.n_edges += p.n_edges;
  t.length.merge(p.length);
  t.n_length_in_sqrt2 += p.n_length_in_sqrt2;
  t.n_length_in_2 += p.n_length_in_2;
  t.angle.merge(p.angle);
  t.quad_min_angle.merge(p.quad_min_angle);
  t.quad_max_angle.merge(p.quad_max_angle);
  t.n_quads_45_135 += p.n_quads_45_135;
  t.n_quads_60_120 += p.n_quads_60_120;
  t.sj_quads.merge(p.sj_quads);
  t.sj_triangles.merge(p.sj_triangles);
  t.tri_aspect.merge(p.tri_aspect);
  t.tri_anisotropy.merge(p.tri_anisotropy);
  t.tri_aspect_over_anisotropy.merge(p.tri_aspect_over_anisotropy);
  append(t.edge_lengths, p.edge_lengths);
  append(t.face_min_angle, p.face_min_angle);
  append(t.face_max_angle, p.face_max_angle);
  append(t.face_scaled_jacobian, p.face_scaled_jacobian);
  append(t.face_aspect, p.face_aspect);
}

std::vector<double> take_face_values(QualityReport& r) {
  std::vector<double> sj = std::move(r.face_scaled_jacobian);
  r.face_scaled_jacobian = {};
  r.face_min_angle = {};
  r.face_max_angle = {};
  r.face_aspect = {};
  r.edge_lengths = {};
  return sj;
}

double QualityReport::fraction_length_in_sqrt2() const {
  return ratio(n_length_in_sqrt2, n_edges);
}
double QualityReport::fraction_length_in_2() const {
  return ratio(n_length_in_2, n_edges);
}
double QualityReport::fraction_quads_45_135() const {
  return ratio(n_quads_45_135, n_quads);
}
double QualityReport::fraction_quads_60_120() const {
  return ratio(n_quads_60_120, n_quads);
}
double QualityReport::fraction_inverted() const {
  return ratio(n_inverted, n_quads + n_triangles);
}
double QualityReport::fraction_irregular_interior() const {
  return ratio(n_irregular_interior, n_interior_nodes);
}

double QualityReport::mean_scaled_jacobian() const {
  const std::int64_t n = sj_quads.n + sj_triangles.n;
  return n > 0 ? (sj_quads.sum + sj_triangles.sum) / static_cast<double>(n) : kNaN;
}

double QualityReport::min_scaled_jacobian() const {
  return sj_quads.n + sj_triangles.n > 0 ? std::min(sj_quads.min, sj_triangles.min) : kNaN;
}

}  // namespace aniquad
