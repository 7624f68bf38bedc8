#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mesher/background/background.hpp"
#include "mesher/core/validate.hpp"
#include "tests/support/analytic_models.hpp"

namespace aniquad {
namespace {

struct EdgeStats {
  double frac_in = 0.0;  // fraction of edges with metric length in [1/√2, √2]
  int n = 0;
};

EdgeStats edge_stats(const Mesh& m) {
  EdgeStats st;
  int in = 0;
  m.for_each_edge([&](EdgeH e) {
    const HalfedgeH h = Mesh::halfedge(e, 0);
    const NodeH a = m.from_node(h), b = m.to_node(h);
    const Vec2 d = m.uv(b) - m.uv(a);
    const double l = 0.5 * (std::sqrt(d.dot(m.metric(a) * d)) + std::sqrt(d.dot(m.metric(b) * d)));
    ++st.n;
    if (l >= std::sqrt(0.5) && l <= std::sqrt(2.0)) ++in;
  });
  st.frac_in = st.n > 0 ? static_cast<double>(in) / st.n : 0.0;
  return st;
}

int n_inverted(const Mesh& m) {
  int n = 0;
  m.for_each_face([&](FaceH f) { n += face_area_uv(m, f) <= 0.0 ? 1 : 0; });
  return n;
}

TEST(BackgroundPatch, UnitSquareIsotropic) {
  const CadModel model = test::unit_square();
  const auto field = test::isotropic_metric(0.1);
  const BackgroundResult r = mesh_background(model, *field);
  ASSERT_EQ(r.patches.size(), 1U);
  const Mesh& m = r.patches[0].mesh;
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  EXPECT_EQ(n_inverted(m), 0);
  const EdgeStats es = edge_stats(m);
  EXPECT_GE(es.frac_in, 0.9);
  // Unit square / equilateral of side 0.1: about 1/(0.1²·√3/4) ≈ 231 triangles.
  EXPECT_GT(m.n_triangles(), 150);
  EXPECT_LT(m.n_triangles(), 330);
  std::printf("square iso: NT=%d in=%.3f\n", m.n_triangles(), es.frac_in);
}

TEST(BackgroundPatch, RotatedConstantMetric) {
  const CadModel model = test::unit_square();
  const auto field = test::rotated_metric(0.1, 0.005, std::numbers::pi / 6.0);
  const BackgroundResult r = mesh_background(model, *field);
  const Mesh& m = r.patches[0].mesh;
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  EXPECT_EQ(n_inverted(m), 0);
  const EdgeStats es = edge_stats(m);
  std::printf("rotated: NT=%d in=%.3f\n", m.n_triangles(), es.frac_in);
  EXPECT_GE(es.frac_in, 0.9);
}

}  // namespace
}  // namespace aniquad
