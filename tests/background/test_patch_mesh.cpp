#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "mesher/background/background.hpp"
#include "mesher/core/quality.hpp"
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
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Median of the metric-aligned aspect ratio and of its ratio to the metric's anisotropy.
std::pair<double, double> median_aspect(const Mesh& m) {
  std::vector<double> r, q;
  m.for_each_face([&](FaceH f) {
    const TriangleAspect ta = triangle_aspect(m, f);
    r.push_back(ta.ratio);
    q.push_back(ta.ratio / ta.anisotropy);
  });
  return {median(r), median(q)};
}

int n_boundary_edges(const Mesh& m) {
  int n = 0;
  m.for_each_edge([&](EdgeH e) { n += m.is_boundary(e) ? 1 : 0; });
  return n;
}

double uv_area(const Mesh& m) {
  double a = 0;
  m.for_each_face([&](FaceH f) { a += face_area_uv(m, f); });
  return a;
}

TEST(BackgroundPatch, RotatedConstantMetric) {
  // 0.1 × 0.005 rotated by 30°: what Gmsh's BAMG gets wrong (its anisotropic mode loses the rotation).
  const CadModel model = test::unit_square();
  const auto field = test::rotated_metric(0.1, 0.005, std::numbers::pi / 6.0);
  const BackgroundResult r = mesh_background(model, *field);
  const Mesh& m = r.patches[0].mesh;
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  EXPECT_EQ(n_inverted(m), 0);
  EXPECT_GE(edge_stats(m).frac_in, 0.9);
  const auto [stretch, rel] = median_aspect(m);
  EXPECT_NEAR(stretch, 20.0, 3.0);
  EXPECT_NEAR(rel, 1.0, 0.15);
  // An ideal unit mesh has area_M / (√3/4) = 1 / (0.1·0.005·√3/4) ≈ 4619 triangles.
  EXPECT_GT(m.n_triangles(), 4619 * 0.8);
  EXPECT_LT(m.n_triangles(), 4619 * 1.25);
  EXPECT_EQ(n_boundary_edges(m) % 2, 0);
}

TEST(BackgroundPatch, RotatingField) {
  // Principal directions turn by 90° across the square; anisotropy 10:1.
  const CadModel model = test::unit_square();
  const auto field = std::make_shared<test::FunctionMetric>(
      [](const Vec3& x) -> Mat3 {
        const double a = 0.5 * std::numbers::pi * x.x();
        const Vec3 e1(std::cos(a), std::sin(a), 0.0), e2(-std::sin(a), std::cos(a), 0.0);
        return e1 * e1.transpose() / 0.01 + e2 * e2.transpose() / 1e-4 +
               Vec3::UnitZ() * Vec3::UnitZ().transpose();
      },
      "rotating");
  const BackgroundResult r = mesh_background(model, *field);
  const Mesh& m = r.patches[0].mesh;
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  EXPECT_EQ(n_inverted(m), 0);
  EXPECT_GE(edge_stats(m).frac_in, 0.9);
  const auto [stretch, rel] = median_aspect(m);
  EXPECT_NEAR(stretch, 10.0, 2.0);
  EXPECT_NEAR(rel, 1.0, 0.2);
}

TEST(BackgroundPatch, HoleStaysEmpty) {
  const CadModel model = test::rectangle(2.0, 1.0, true);
  const BackgroundResult r = mesh_background(model, *test::isotropic_metric(0.08));
  const Mesh& m = r.patches[0].mesh;
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  EXPECT_NEAR(uv_area(m), 2.0 - 0.6 * 0.3, 1e-12);
  m.for_each_face([&](FaceH f) {
    Vec2 c = Vec2::Zero();
    for (NodeH n : m.face_nodes(f))
      if (n.is_valid()) c += m.uv(n) / 3.0;
    EXPECT_FALSE(c.x() > 0.7 && c.x() < 1.3 && c.y() > 0.35 && c.y() < 0.65) << "face " << f.idx;
  });
  EXPECT_GE(edge_stats(m).frac_in, 0.9);
}

TEST(BackgroundPatch, SeamCylinder) {
  const CadModel model = test::seam_cylinder(1.0, 2.0);
  const BackgroundResult r = mesh_background(model, *test::isotropic_metric(0.15));
  const Mesh& m = r.patches[0].mesh;
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  EXPECT_NEAR(uv_area(m), 2.0 * std::numbers::pi * 2.0, 1e-9);
  EXPECT_EQ(n_boundary_edges(m) % 2, 0);
  // Seam nodes come twice, at u = 0 and u = 2π, with the same classification and xyz.
  std::map<double, std::vector<NodeH>> on_seam;
  m.for_each_node([&](NodeH n) {
    if (m.cls(n).kind == NodeKind::Curve && m.cls(n).tag == 3) on_seam[m.cls(n).t].push_back(n);
  });
  ASSERT_GT(on_seam.size(), 5U);
  for (const auto& [t, ns] : on_seam) {
    ASSERT_EQ(ns.size(), 2U) << "t = " << t;
    EXPECT_NEAR(std::abs(m.uv(ns[0]).x() - m.uv(ns[1]).x()), 2.0 * std::numbers::pi, 1e-12);
    EXPECT_EQ(m.xyz(ns[0]), m.xyz(ns[1]));
  }
  // Node xyz is r(u,v).
  m.for_each_node([&](NodeH n) {
    EXPECT_NEAR((m.xyz(n) - model.patches[0].surface->point(m.uv(n))).norm(), 0.0, 1e-12);
  });
  EXPECT_GE(edge_stats(m).frac_in, 0.9);
}

TEST(BackgroundPatch, EveryPatchOfARingAndABookIsEvenAndValid) {
  const auto field = test::rotated_metric(0.09, 0.03, 0.4);
  for (const CadModel& model : {test::square_chain(4, true), test::three_patch_book()}) {
    SCOPED_TRACE(model.source);
    const BackgroundResult r = mesh_background(model, *field);
    ASSERT_EQ(r.patches.size(), model.patches.size());
    for (const PatchMesh& pm : r.patches) {
      EXPECT_TRUE(validate(pm.mesh).ok()) << "patch " << pm.patch << ": " << validate(pm.mesh).summary();
      EXPECT_EQ(n_boundary_edges(pm.mesh) % 2, 0) << "patch " << pm.patch;
      EXPECT_EQ(n_inverted(pm.mesh), 0);
    }
  }
}

TEST(BackgroundPatch, Deterministic) {
  const CadModel model = test::rectangle(1.0, 1.0, true);
  const auto field = test::rotated_metric(0.1, 0.02, 1.0);
  const BackgroundResult a = mesh_background(model, *field), b = mesh_background(model, *field);
  const Mesh &ma = a.patches[0].mesh, &mb = b.patches[0].mesh;
  ASSERT_EQ(ma.n_nodes(), mb.n_nodes());
  ASSERT_EQ(ma.n_faces(), mb.n_faces());
  ma.for_each_node([&](NodeH n) { EXPECT_EQ(ma.uv(n), mb.uv(n)); });
  ma.for_each_face([&](FaceH f) { EXPECT_EQ(ma.face_nodes(f), mb.face_nodes(f)); });
}

// The refinement's locality renumbering (RemeshOptions::locality_min_triangles, on from 150k
// triangles by default) forced on a small patch: the mesh is as valid and as metric-conforming
// as without it, about as many triangles, and deterministic.
TEST(BackgroundPatch, LocalityRenumberingKeepsTheMesh) {
  const CadModel model = test::unit_square();
  const auto field = test::rotated_metric(0.02, 0.004, 0.7);
  BackgroundOptions forced;
  forced.remesh.locality_min_triangles = 200;
  auto run = [&](const BackgroundOptions& opt, bg::RemeshStats& st) {
    const CurveSet curves = discretise_curves(model, *field, opt);
    return mesh_patch(model, model.patches[0].tag, curves, *field, opt, &st);
  };
  bg::RemeshStats s_default, s_forced, s_again;
  const Mesh d = run(BackgroundOptions{}, s_default);
  const Mesh f = run(forced, s_forced);
  const Mesh g = run(forced, s_again);
  EXPECT_EQ(s_default.n_renumbers, 0);
  EXPECT_GE(s_forced.n_renumbers, 3);
  EXPECT_TRUE(validate(f).ok()) << validate(f).summary();
  EXPECT_EQ(n_inverted(f), 0);
  EXPECT_GE(edge_stats(f).frac_in, 0.95);
  EXPECT_NEAR(static_cast<double>(f.n_triangles()) / d.n_triangles(), 1.0, 0.03);
  ASSERT_EQ(f.n_nodes(), g.n_nodes());
  f.for_each_node([&](NodeH n) { EXPECT_EQ(f.uv(n), g.uv(n)); });
}

// A layer along x + y = 1 stretched up to 80:1 across it (the adaptive loop's tanh layer at
// δ = 0.01): sizes h0 across at the line, growing with the distance to 0.05, 0.05 along.
class LayerMetric final : public MetricField {
 public:
  explicit LayerMetric(double h0) : h0_(h0) {}
  [[nodiscard]] Mat3 at(const Vec3& x) const override {
    const double d = std::abs(x.x() + x.y() - 1.0) / std::sqrt(2.0);
    const double hn = std::min(0.05, h0_ + 0.1 * d), ht = 0.05;
    const Vec3 n = Vec3(1, 1, 0).normalized(), t = Vec3(1, -1, 0).normalized();
    return n * n.transpose() / (hn * hn) + t * t.transpose() / (ht * ht) +
           Vec3::UnitZ() * Vec3::UnitZ().transpose();
  }
  [[nodiscard]] std::string describe() const override { return "layer"; }

 private:
  double h0_;
};

// Regression: splits of (u,v) slivers put new nodes on top of the sliver's opposite corner,
// and the cascade of splits that followed ended in coincident nodes. No edge may be much
// shorter than the metric's smallest size, and every triangle is positive.
TEST(BackgroundPatch, StrongLayerKeepsNodesApart) {
  const CadModel model = test::unit_square();
  for (double h0 : {2e-3, 6e-4}) {
    SCOPED_TRACE("h0 = " + std::to_string(h0));
    const LayerMetric field(h0);
    const BackgroundResult r = mesh_background(model, field);
    const Mesh& m = r.patches[0].mesh;
    EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
    EXPECT_EQ(n_inverted(m), 0);
    double shortest = 1e300;
    m.for_each_edge([&](EdgeH e) {
      const HalfedgeH h = Mesh::halfedge(e, 0);
      shortest = std::min(shortest, (m.uv(m.to_node(h)) - m.uv(m.from_node(h))).norm());
    });
    EXPECT_GT(shortest, 0.1 * h0) << m.n_triangles() << " triangles";
    EXPECT_GE(edge_stats(m).frac_in, 0.9);
  }
}

}  // namespace
}  // namespace aniquad
