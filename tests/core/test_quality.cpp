#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "mesher/core/metric.hpp"
#include "mesher/core/quality.hpp"
#include "tests/support/tiny_meshes.hpp"

namespace aniquad {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / kPi;

NodeData node(double u, double v, const Mat2& M = Mat2::Identity()) {
  NodeData d;
  d.uv = Vec2(u, v);
  d.xyz = Vec3(u, v, 0.0);
  d.M = M;
  return d;
}

Mesh one_face(const std::vector<Vec2>& p, const Mat2& M = Mat2::Identity()) {
  std::vector<NodeData> nodes;
  std::vector<int> f;
  for (const Vec2& q : p) {
    f.push_back(static_cast<int>(nodes.size()));
    nodes.push_back(node(q.x(), q.y(), M));
  }
  const std::vector<std::vector<int>> faces{f};
  return Mesh::from_index_faces(std::move(nodes), faces);
}

// k quads around a centre node: (c, s_i, b_i, s_i+1), spokes s at radius 1, b at radius R.
Mesh quad_fan(int k, double R) {
  std::vector<NodeData> nodes{node(0, 0)};
  for (int i = 0; i < k; ++i) {
    const double a = 2 * kPi * i / k;
    const double b = a + kPi / k;
    nodes.push_back(node(std::cos(a), std::sin(a)));
    nodes.push_back(node(R * std::cos(b), R * std::sin(b)));
  }
  std::vector<std::vector<int>> faces;
  for (int i = 0; i < k; ++i) faces.push_back({0, 1 + 2 * i, 2 + 2 * i, 1 + (2 * i + 2) % (2 * k)});
  return Mesh::from_index_faces(std::move(nodes), faces);
}

void set_metric_everywhere(Mesh& m, const Mat2& M) {
  m.for_each_node([&](NodeH n) { m.set_metric(n, M); });
}

TEST(Quality, UnitSquareInIdentityMetric) {
  const Mesh m = one_face({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  const FaceAngles a = metric_angles(m, FaceH(0));
  EXPECT_NEAR(a.min, 90.0, 1e-12);
  EXPECT_NEAR(a.max, 90.0, 1e-12);
  EXPECT_NEAR(scaled_jacobian(m, FaceH(0)), 1.0, 1e-15);
  const QualityReport r = measure_quality(m);
  EXPECT_EQ(r.n_nodes, 4);
  EXPECT_EQ(r.n_quads, 1);
  EXPECT_EQ(r.n_triangles, 0);
  EXPECT_EQ(r.n_inverted, 0);
  EXPECT_EQ(r.n_interior_nodes, 0);
  EXPECT_EQ(r.n_edges, 4);
  EXPECT_DOUBLE_EQ(r.length.min, 1.0);
  EXPECT_DOUBLE_EQ(r.length.max, 1.0);
  EXPECT_EQ(r.n_length_in_sqrt2, 4);
  EXPECT_EQ(r.length_hist.counts[10], 4);  // [1.0, 1.1)
  EXPECT_EQ(r.n_quads_60_120, 1);
  EXPECT_DOUBLE_EQ(r.fraction_quads_45_135(), 1.0);
  EXPECT_NEAR(r.mean_scaled_jacobian(), 1.0, 1e-15);
  EXPECT_EQ(r.face_scaled_jacobian.size(), 1u);
  EXPECT_TRUE(std::isnan(r.face_aspect[0]));
  EXPECT_TRUE(std::isnan(r.fraction_irregular_interior()));  // no interior node
}

TEST(Quality, RhombusAnglesAndJacobian) {
  for (double deg : {60.0, 45.0, 30.0}) {
    SCOPED_TRACE("rhombus angle " + std::to_string(deg));
    const double t = deg / kDeg;
    const Vec2 s(std::cos(t), std::sin(t));
    const Mesh m = one_face({{0, 0}, {1, 0}, Vec2(1, 0) + s, s});
    std::array<double, 4> c{};
    ASSERT_EQ(metric_corner_angles(m, FaceH(0), c), 4);
    EXPECT_NEAR(c[0], deg, 1e-12);
    EXPECT_NEAR(c[1], 180.0 - deg, 1e-12);
    EXPECT_NEAR(c[2], deg, 1e-12);
    EXPECT_NEAR(c[3], 180.0 - deg, 1e-12);
    EXPECT_NEAR(scaled_jacobian(m, FaceH(0)), std::sin(t), 1e-14);
    const QualityReport r = measure_quality(m);
    EXPECT_EQ(r.n_quads_60_120, deg >= 60.0 ? 1 : 0);
    EXPECT_EQ(r.n_quads_45_135, deg >= 45.0 ? 1 : 0);
    EXPECT_NEAR(r.angle.mean(), 90.0, 1e-12);
    EXPECT_NEAR(r.quad_min_angle.min, deg, 1e-12);
    EXPECT_NEAR(r.quad_max_angle.max, 180.0 - deg, 1e-12);
  }
}

TEST(Quality, ThinRectangleIsUnitSquareInStretchedMetric) {
  // [0,1] × [0,0.01] with h = 1 along u and h = 0.01 along v; then the same rotated by 30°.
  for (double rot : {0.0, 30.0}) {
    SCOPED_TRACE("rotation " + std::to_string(rot));
    const double t = rot / kDeg;
    const Vec2 e1(std::cos(t), std::sin(t));
    const Vec2 e2(-e1.y(), e1.x());
    const Mat2 M = metric::from_sizes(e1, 1.0, 0.01);
    const Mesh m = one_face({Vec2(0, 0), e1, e1 + 0.01 * e2, 0.01 * e2}, M);
    const QualityReport r = measure_quality(m);
    EXPECT_NEAR(r.length.min, 1.0, 1e-12);
    EXPECT_NEAR(r.length.max, 1.0, 1e-12);
    EXPECT_NEAR(r.angle.min, 90.0, 1e-9);
    EXPECT_NEAR(r.angle.max, 90.0, 1e-9);
    EXPECT_NEAR(r.sj_quads.min, 1.0, 1e-12);
    // Measured in the identity metric instead, the same quad is long and thin, not square.
    Mesh plain = m;
    set_metric_everywhere(plain, Mat2::Identity());
    const QualityReport p = measure_quality(plain);
    EXPECT_NEAR(p.length.min, 0.01, 1e-12);
    EXPECT_EQ(p.n_length_in_2, 2);
  }
}

TEST(Quality, TrianglesEquilateralInMetric) {
  // Equilateral in M = diag(1, 1/h²): (0,0), (1,0), (½, h √3/2).
  const double h = 0.01;
  const Mat2 M = Mat2(Vec2(1.0, 1.0 / (h * h)).asDiagonal());
  const Mesh m = one_face({{0, 0}, {1, 0}, {0.5, h * std::sqrt(3.0) / 2}}, M);
  const FaceAngles a = metric_angles(m, FaceH(0));
  EXPECT_NEAR(a.min, 60.0, 1e-10);
  EXPECT_NEAR(a.max, 60.0, 1e-10);
  EXPECT_NEAR(scaled_jacobian(m, FaceH(0)), 1.0, 1e-12);
  // e_big = u (h = 1), e_small = v (h = 0.01): extents 1 and h √3/2.
  const TriangleAspect ta = triangle_aspect(m, FaceH(0));
  EXPECT_NEAR(ta.anisotropy, 100.0, 1e-10);
  EXPECT_NEAR(ta.ratio, 2.0 / (h * std::sqrt(3.0)), 1e-8);
  const QualityReport r = measure_quality(m);
  EXPECT_EQ(r.n_triangles, 1);
  EXPECT_NEAR(r.tri_aspect_over_anisotropy.max, 2.0 / std::sqrt(3.0), 1e-10);
  EXPECT_EQ(r.angle.n, 0);  // angle statistics are over quads only
  EXPECT_NEAR(r.face_min_angle[0], 60.0, 1e-10);
  // Right isosceles in the identity metric: min corner sine sin 45°, scaled by 2/√3.
  const Mesh rt = one_face({{0, 0}, {1, 0}, {0, 1}});
  EXPECT_NEAR(scaled_jacobian(rt, FaceH(0)), std::sqrt(0.5) * 2.0 / std::sqrt(3.0), 1e-14);
  // Stretched across the metric's long direction: far from the anisotropy.
  const Mesh across = one_face({{0, 0}, {h, 0}, {0.5 * h, 1.0}}, M);
  EXPECT_LT(triangle_aspect(across, FaceH(0)).ratio, 0.02);
}

TEST(Quality, TriangleAspectOfQuadThrows) {
  const Mesh m = one_face({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  try {
    (void)triangle_aspect(m, FaceH(0));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("face 0 has 4 sides"), std::string::npos) << e.what();
  }
}

TEST(Quality, HistogramCounts) {
  // 4 × 2 grid on [0,1]²: 12 edges of length 0.25 along u, 10 of length 0.5 along v.
  // M = diag(25, 49): lengths 1.25 (bin 12 of [0,3) in 30 bins) and 3.5 (overflow).
  Mesh m = test::quad_grid(4, 2);
  set_metric_everywhere(m, Mat2(Vec2(25.0, 49.0).asDiagonal()));
  const QualityReport r = measure_quality(m);
  ASSERT_EQ(r.length_hist.counts.size(), 30u);
  EXPECT_EQ(r.n_edges, 22);
  EXPECT_EQ(r.length_hist.counts[12], 12);
  EXPECT_EQ(r.length_hist.overflow, 10);
  EXPECT_EQ(r.length_hist.underflow, 0);
  EXPECT_EQ(r.length_hist.total(), 22);
  EXPECT_EQ(r.n_length_in_sqrt2, 12);
  EXPECT_EQ(r.n_length_in_2, 12);
  EXPECT_NEAR(r.fraction_length_in_2(), 12.0 / 22.0, 1e-15);
  EXPECT_NEAR(r.length.mean(), (12 * 1.25 + 10 * 3.5) / 22.0, 1e-12);
  // The metric is constant, so angles stay 90°: bin 18 = [90°, 95°).
  ASSERT_EQ(r.min_angle_hist.counts.size(), 36u);
  EXPECT_EQ(r.min_angle_hist.counts[18], 8);
  EXPECT_EQ(r.max_angle_hist.counts[18], 8);
  EXPECT_EQ(r.edge_lengths.size(), 22u);
  int n_short = 0;
  for (double l : r.edge_lengths) n_short += std::abs(l - 1.25) < 1e-12 ? 1 : 0;
  EXPECT_EQ(n_short, 12);
  // Histogram binning rules.
  Histogram h(0.0, 1.0, 4);
  for (double x : {-0.1, 0.0, 0.2499, 0.25, 0.999, 1.0, std::nan("")}) h.add(x);
  EXPECT_EQ(h.underflow, 1);
  EXPECT_EQ(h.overflow, 1);
  EXPECT_EQ(h.counts, (std::vector<std::int64_t>{2, 1, 0, 1}));
  EXPECT_THROW(Histogram(1.0, 1.0, 3), std::invalid_argument);
}

TEST(Quality, InvertedDetection) {
  // Dart with a reflex corner at node 1: interior angle 180° + 2 atan(0.3).
  const Mesh dart = one_face({{0, 0}, {1, 0.3}, {2, 0}, {1, 1}});
  const QualityReport r = measure_quality(dart);
  EXPECT_EQ(r.n_inverted, 1);
  EXPECT_DOUBLE_EQ(r.fraction_inverted(), 1.0);
  std::array<double, 4> c{};
  (void)metric_corner_angles(dart, FaceH(0), c);
  EXPECT_NEAR(c[1], 180.0 + 2.0 * std::atan(0.3) * kDeg, 1e-10);
  EXPECT_NEAR(r.sj_quads.min, -std::sin(2.0 * std::atan(0.3)), 1e-12);
  EXPECT_EQ(r.max_angle_hist.overflow, 1);  // > 180°
  EXPECT_EQ(r.n_quads_45_135, 0);
  // A clockwise triangle is inverted and has a negative scaled Jacobian.
  const Mesh cw = one_face({{0, 0}, {0, 1}, {1, 0}});
  EXPECT_EQ(measure_quality(cw).n_inverted, 1);
  EXPECT_LT(scaled_jacobian(cw, FaceH(0)), 0.0);
  // The regular grid has none.
  EXPECT_EQ(measure_quality(test::quad_grid(3, 3)).n_inverted, 0);
}

TEST(Quality, IrregularInteriorVertices) {
  const QualityReport g = measure_quality(test::quad_grid(4, 4));
  EXPECT_EQ(g.n_interior_nodes, 9);
  EXPECT_EQ(g.n_irregular_interior, 0);
  for (int k : {3, 4, 5, 6}) {
    SCOPED_TRACE("fan of " + std::to_string(k) + " quads");
    const Mesh m = quad_fan(k, 1.2);
    m.for_each_face([&](FaceH f) { ASSERT_TRUE(is_face_valid_uv(m, f)); });
    const QualityReport r = measure_quality(m);
    EXPECT_EQ(r.n_quads, k);
    EXPECT_EQ(r.n_interior_nodes, 1);
    EXPECT_EQ(r.n_irregular_interior, k == 4 ? 0 : 1);
  }
  // Triangle grid: interior nodes have valence 6.
  const QualityReport t = measure_quality(test::tri_grid(3, 3));
  EXPECT_EQ(t.n_interior_nodes, 4);
  EXPECT_EQ(t.n_irregular_interior, 4);
}

TEST(Quality, CombineAddsUp) {
  const Mesh a = test::quad_grid(3, 2);
  Mesh b = quad_fan(5, 1.2);
  set_metric_everywhere(b, Mat2(4.0 * Mat2::Identity()));
  const QualityReport ra = measure_quality(a);
  const QualityReport rb = measure_quality(b);
  QualityReport t;
  combine(t, ra);
  combine(t, rb);
  EXPECT_EQ(t.n_nodes, ra.n_nodes + rb.n_nodes);
  EXPECT_EQ(t.n_quads, 6 + 5);
  EXPECT_EQ(t.n_edges, ra.n_edges + rb.n_edges);
  EXPECT_EQ(t.n_interior_nodes, ra.n_interior_nodes + rb.n_interior_nodes);
  EXPECT_EQ(t.n_irregular_interior, 1);
  EXPECT_EQ(t.n_length_in_sqrt2, ra.n_length_in_sqrt2 + rb.n_length_in_sqrt2);
  EXPECT_EQ(t.length_hist.total(), t.n_edges);
  for (std::size_t k = 0; k < t.length_hist.counts.size(); ++k)
    EXPECT_EQ(t.length_hist.counts[k], ra.length_hist.counts[k] + rb.length_hist.counts[k]);
  EXPECT_EQ(t.min_angle_hist.total(), 11);
  EXPECT_DOUBLE_EQ(t.length.min, std::min(ra.length.min, rb.length.min));
  EXPECT_DOUBLE_EQ(t.length.max, std::max(ra.length.max, rb.length.max));
  EXPECT_NEAR(t.length.mean(), (ra.length.sum + rb.length.sum) / double(t.n_edges), 1e-14);
  EXPECT_DOUBLE_EQ(t.fraction_quads_60_120(), double(ra.n_quads_60_120 + rb.n_quads_60_120) / 11.0);
  ASSERT_EQ(t.face_scaled_jacobian.size(), 11u);
  EXPECT_EQ(t.face_scaled_jacobian[6], rb.face_scaled_jacobian[0]);
  EXPECT_EQ(t.edge_lengths.size(), static_cast<std::size_t>(t.n_edges));
  EXPECT_NEAR(t.min_scaled_jacobian(), std::min(ra.min_scaled_jacobian(), rb.min_scaled_jacobian()), 0.0);
  // Different binnings refuse, and leave the total unchanged.
  QualityOptions other;
  other.length_bins = 10;
  const QualityReport rc = measure_quality(a, other);
  try {
    combine(t, rc);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("30 bins"), std::string::npos) << e.what();
  }
  EXPECT_EQ(t.n_quads, 11);
}

TEST(Quality, PerFaceVectorsAndKeepValues) {
  Mesh m = test::two_triangles();
  const std::vector<double> sj = face_scaled_jacobians(m);
  ASSERT_EQ(sj.size(), 2u);
  for (int f = 0; f < 2; ++f) EXPECT_EQ(sj[f], scaled_jacobian(m, FaceH(f)));
  const QualityReport r = measure_quality(m);
  EXPECT_EQ(r.face_scaled_jacobian, sj);
  EXPECT_NEAR(r.face_aspect[0], 1.0, 1e-12);  // isotropic: extents along u and v
  QualityOptions o;
  o.keep_values = false;
  const QualityReport q = measure_quality(m, o);
  EXPECT_TRUE(q.edge_lengths.empty());
  EXPECT_TRUE(q.face_scaled_jacobian.empty());
  EXPECT_EQ(q.n_edges, 5);
  EXPECT_DOUBLE_EQ(q.sj_triangles.mean(), r.sj_triangles.mean());
  // After a diagonal swap the old faces are deleted (NaN), the new ones appended.
  const std::vector<FaceH> old{FaceH(0), FaceH(1)};
  const std::vector<std::vector<NodeH>> nf{{NodeH(0), NodeH(1), NodeH(3)}, {NodeH(1), NodeH(2), NodeH(3)}};
  const std::vector<FaceH> added = m.replace_faces(old, nf);
  const std::vector<double> sj2 = face_scaled_jacobians(m);
  ASSERT_EQ(sj2.size(), static_cast<std::size_t>(m.n_faces_allocated()));
  for (FaceH f : old) EXPECT_TRUE(std::isnan(sj2[f.idx]));
  for (FaceH f : added) EXPECT_NEAR(sj2[f.idx], std::sqrt(0.5) * 2.0 / std::sqrt(3.0), 1e-14);
  EXPECT_EQ(measure_quality(m).face_scaled_jacobian.size(), 2u);
}

}  // namespace
}  // namespace aniquad
