// Patches with a degenerate edge (cone apex, sphere poles) through the background stage: the
// apex is ONE node of the patch (a pole, see loop_nodes in background.cpp), every node has
// (u,v), xyz and an SPD metric, no triangle is inverted in (u,v) or folded on the surface, no
// triangle has zero area in 3D, edges at the apex have sane metric lengths, parity is even.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <span>

#include "mesher/background/background.hpp"
#include "mesher/background/pole_fix.hpp"
#include "mesher/core/metric.hpp"
#include "mesher/core/quality.hpp"
#include "mesher/core/validate.hpp"
#include "mesher/gmsh/load_geometry.hpp"
#include "tests/support/analytic_models.hpp"
#include "tests/support/degenerate_models_gmsh.hpp"

namespace aniquad {
namespace {

constexpr double kPi = std::numbers::pi;

double len3(const MetricField& field, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  return std::sqrt(d.dot(field.at(0.5 * (a + b)) * d));
}

struct PatchFigures {
  int n_poles = 0;     // nodes at a degenerate curve's point
  int pole_faces = 0;  // triangles around them
  int n_inverted_uv = 0;
  int n_folded = 0;  // 3D normal against r_u × r_v
  double min_area_3d = 1e300;
  double pole_len_min = 1e300, pole_len_max = 0.0;  // 3D metric lengths of the pole's edges
  double frac_in = 0.0;                             // 3D metric lengths in [1/√2, √2]
  int n_boundary = 0;
};

/// Checks what holds on every patch (node data, validity) and returns the figures.
PatchFigures figures(const CadModel& model, const PatchMesh& pm, const MetricField& field) {
  const Mesh& m = pm.mesh;
  const PatchInfo& p = model.patch(pm.patch);
  std::set<int> pole_points;
  for (const auto& loop : p.loops)
    for (const CurveUse& u : loop)
      if (model.curve(u.curve).is_degenerate) pole_points.insert(model.curve(u.curve).start_point);
  PatchFigures f;
  EXPECT_TRUE(validate(m).ok()) << "patch " << pm.patch << ": " << validate(m).summary();
  std::vector<int> is_pole(static_cast<std::size_t>(m.n_nodes_allocated()), 0);
  m.for_each_node([&](NodeH n) {
    const Classification& c = m.cls(n);
    const Mat2& M = m.metric(n);
    EXPECT_TRUE(std::isfinite(m.uv(n).x()) && std::isfinite(m.uv(n).y())) << "node " << n.idx;
    EXPECT_TRUE(M.allFinite() && M(0, 0) > 0.0 && M.determinant() > 0.0) << "node " << n.idx << " metric";
    if (c.kind == NodeKind::Vertex && pole_points.count(c.tag) > 0) {
      ++f.n_poles;
      is_pole[n.idx] = 1;
      EXPECT_EQ(m.xyz(n), model.point(c.tag).xyz);
    } else {
      EXPECT_NEAR((m.xyz(n) - p.surface->point(m.uv(n))).norm(), 0.0, 1e-9) << "node " << n.idx;
    }
    // No other node at a pole's 3D point (the apex is one node).
    for (int pt : pole_points) {
      if (!(c.kind == NodeKind::Vertex && c.tag == pt)) {
        EXPECT_GT((m.xyz(n) - model.point(pt).xyz).norm(), 1e-6) << "node " << n.idx;
      }
    }
  });
  m.for_each_face([&](FaceH fh) {
    const auto v = m.face_nodes(fh);
    if (face_area_uv(m, fh) <= 0.0) ++f.n_inverted_uv;
    const Vec3 n3 = (m.xyz(v[1]) - m.xyz(v[0])).cross(m.xyz(v[2]) - m.xyz(v[0]));
    f.min_area_3d = std::min(f.min_area_3d, 0.5 * n3.norm());
    Vec3 ns = Vec3::Zero();
    bool at_pole = false;
    for (int k = 0; k < 3; ++k) {
      if (is_pole[v[k].idx]) {
        at_pole = true;
        continue;
      }
      const Vec2 uv = m.uv(v[k]);
      Vec3 ru, rv;
      p.surface->evaluate({&uv, 1}, {}, {&ru, 1}, {&rv, 1});
      ns += ru.cross(rv);
    }
    if (!(n3.dot(ns) > 0.0)) ++f.n_folded;  // (u,v)-positive faces r_u × r_v
    if (at_pole) ++f.pole_faces;
  });
  int n_in = 0, n_e = 0;
  m.for_each_edge([&](EdgeH e) {
    const HalfedgeH h = Mesh::halfedge(e, 0);
    const NodeH a = m.from_node(h), b = m.to_node(h);
    const double l = len3(field, m.xyz(a), m.xyz(b));
    ++n_e;
    n_in += (l >= std::sqrt(0.5) && l <= std::sqrt(2.0)) ? 1 : 0;
    f.n_boundary += m.is_boundary(e) ? 1 : 0;
    if (is_pole[a.idx] || is_pole[b.idx]) {
      f.pole_len_min = std::min(f.pole_len_min, l);
      f.pole_len_max = std::max(f.pole_len_max, l);
    }
  });
  f.frac_in = n_e > 0 ? static_cast<double>(n_in) / n_e : 0.0;
  return f;
}

/// The expectations every degenerate patch meets; `frac` the fraction of unit edges expected.
void expect_good(const CadModel& model, const BackgroundResult& r, const MetricField& field, double frac,
                 double area_floor) {
  ASSERT_EQ(r.patches.size(), model.patches.size());
  for (const PatchMesh& pm : r.patches) {
    SCOPED_TRACE("patch " + std::to_string(pm.patch));
    const PatchFigures f = figures(model, pm, field);
    EXPECT_EQ(f.n_poles, 1);
    EXPECT_GE(f.pole_faces, 1);
    EXPECT_EQ(f.n_inverted_uv, 0);
    EXPECT_EQ(f.n_folded, 0);
    EXPECT_GT(f.min_area_3d, area_floor);  // no zero-area fan at the apex
    EXPECT_GE(f.pole_len_min, 0.5);
    EXPECT_LE(f.pole_len_max, 2.0);
    EXPECT_GE(f.frac_in, frac);
    EXPECT_EQ(f.n_boundary % 2, 0);
  }
}

// A surface given by a function r(u,v), derivatives by central differences.
class FunctionSurface final : public Surface {
 public:
  explicit FunctionSurface(std::function<Vec3(const Vec2&)> r) : r_(std::move(r)) {}
  void evaluate(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Vec3> ru,
                std::span<Vec3> rv) const override {
    constexpr double d = 1e-6;
    for (std::size_t i = 0; i < uv.size(); ++i) {
      if (!xyz.empty()) xyz[i] = r_(uv[i]);
      if (!ru.empty()) ru[i] = (r_(uv[i] + Vec2(d, 0)) - r_(uv[i] - Vec2(d, 0))) / (2 * d);
      if (!rv.empty()) rv[i] = (r_(uv[i] + Vec2(0, d)) - r_(uv[i] - Vec2(0, d))) / (2 * d);
    }
  }
  /// The pull-back of the identity metric, Jᵀ J.
  [[nodiscard]] Mat2 metric(const Vec2& uv) const {
    Vec3 x, ru, rv;
    evaluate({&uv, 1}, {&x, 1}, {&ru, 1}, {&rv, 1});
    Mat2 M;
    M << ru.dot(ru), ru.dot(rv), ru.dot(rv), rv.dot(rv);
    return M;
  }

 private:
  std::function<Vec3(const Vec2&)> r_;
};

// IGES and healed OCC models can leave out the degenerate edge of a collapsed (u,v) side: the
// patch's curves then meet at one (u,v) point of that side, and only the metric there shows
// it (singular). collapsed_side finds the side, so mesh_patch makes the node a pole.
TEST(BackgroundDegenerate, CollapsedSideWithoutDegenerateCurve) {
  const Vec2 lo(0, 0), hi(1, 1);
  // A triangle sheet: the side v = 0 is the origin (r_u = 0 along it).
  const FunctionSurface sheet([](const Vec2& q) { return Vec3((q.x() - 0.5) * q.y(), q.y(), 0.0); });
  for (double u : {0.5, 0.3, 1.0}) {
    const Vec2 uv(u, 0.0);
    EXPECT_EQ(bg::collapsed_side(sheet, lo, hi, uv, sheet.metric(uv)), 0) << u;
  }
  EXPECT_EQ(bg::collapsed_side(sheet, lo, hi, Vec2(0.5, 0.5), sheet.metric(Vec2(0.5, 0.5))), -1);
  // The same with u and v exchanged and the collapse at u = 1, in a scaled parameter range.
  const FunctionSurface turned(
      [](const Vec2& q) { return Vec3(3.0 - q.x(), (q.y() - 5.0) * (3.0 - q.x()), 1.0); });
  const Vec2 lo2(2, 0), hi2(3, 10);
  EXPECT_EQ(bg::collapsed_side(turned, lo2, hi2, Vec2(3, 5), turned.metric(Vec2(3, 5))), 1);
  // A metric that is only nearly singular (λ₁/λ₂ = 1e-13, an anisotropic but regular chart)
  // is left alone: it is the metric that decides, before any evaluation.
  EXPECT_EQ(bg::collapsed_side(sheet, lo, hi, Vec2(0.5, 0.5), Mat2(Vec2(1e-13, 1.0).asDiagonal())), -1);
  // r_u = 0 along the interior line u = 0.5, which is no collapsed side: a singular corner,
  // whose metric is regularised to an SPD one of the same size along the regular direction.
  const FunctionSurface fold([](const Vec2& q) { return Vec3(std::pow(q.x() - 0.5, 3), q.y(), 0.0); });
  const Mat2 Mf = fold.metric(Vec2(0.5, 0.25));
  EXPECT_EQ(bg::collapsed_side(fold, lo, hi, Vec2(0.5, 0.25), Mf), bg::kSingularCorner);
  const Mat2 R = bg::regularised_corner_metric(Mf);
  EXPECT_TRUE(metric::is_spd(R));
  EXPECT_NEAR(R(1, 1), Mf(1, 1), 1e-9 * Mf(1, 1));
  EXPECT_NO_THROW((void)metric::log(R));
}

TEST(BackgroundDegenerate, ModelsHaveADegenerateCurve) {
  const CadModel cone = test::occ_cone(1.0, 2.0, 2 * kPi);
  int n_deg = 0;
  for (const CurveInfo& c : cone.curves) n_deg += c.is_degenerate ? 1 : 0;
  EXPECT_EQ(n_deg, 1);
  const CadModel sphere = test::occ_sphere(1.0, 2 * kPi);
  n_deg = 0;
  for (const CurveInfo& c : sphere.curves) n_deg += c.is_degenerate ? 1 : 0;
  EXPECT_EQ(n_deg, 2);
  EXPECT_EQ(sphere.patches.size(), 2U);
}

TEST(BackgroundDegenerate, ClosedConeIsotropic) {
  const CadModel model = test::occ_cone(1.0, 2.0, 2 * kPi);
  const auto field = test::isotropic_metric(0.15);
  const BackgroundResult r = mesh_background(model, *field);
  expect_good(model, r, *field, 0.95, 0.05 * 0.15 * 0.15);
  // The apex fan: angle sum 2π sin α (sin α = 1/√5), about one equilateral triangle per π/3.
  const PatchFigures f = figures(model, r.patches[0], *field);
  EXPECT_NEAR(f.pole_faces, 6.0 / std::sqrt(5.0), 1.5);
  // The degenerate curve keeps one segment and never takes a parity segment.
  for (const CurveDiscretisation& d : r.curves.curves) {
    if (model.curve(d.curve).is_degenerate) {
      EXPECT_EQ(d.n_segments(), 1);
    }
  }
  for (int c : r.curves.parity_added) EXPECT_FALSE(model.curve(c).is_degenerate);
}

TEST(BackgroundDegenerate, QuarterConeWithoutSeam) {
  const CadModel model = test::occ_cone(1.0, 2.0, 0.5 * kPi);
  ASSERT_FALSE(model.patches[0].periodic_u);
  const auto field = test::isotropic_metric(0.15);
  expect_good(model, mesh_background(model, *field), *field, 0.95, 0.05 * 0.15 * 0.15);
}

TEST(BackgroundDegenerate, ApexAtEitherEndFlatOrSteep) {
  // The generator traversed rim → apex (apex at v_max), and a nearly flat cone (a disc with
  // its centre as the pole: angle sum ≈ 2π, about 6 triangles around it).
  const auto field = test::isotropic_metric(0.12);
  for (const CadModel& model :
       {test::occ_cone(1.0, 2.0, 2 * kPi, false), test::occ_cone(1.0, 1e-4, 2 * kPi)}) {
    SCOPED_TRACE(model.source);
    const BackgroundResult r = mesh_background(model, *field);
    expect_good(model, r, *field, 0.95, 0.05 * 0.12 * 0.12);
  }
  const CadModel flat = test::occ_cone(1.0, 1e-4, 2 * kPi);
  const BackgroundResult r = mesh_background(flat, *field);
  EXPECT_NEAR(figures(flat, r.patches[0], *field).pole_faces, 6.0, 2.0);
}

TEST(BackgroundDegenerate, SphereWithTwoPolesSharesItsEquator) {
  const CadModel model = test::occ_sphere(1.0, 2 * kPi);
  const auto field = test::isotropic_metric(0.1);
  const BackgroundResult r = mesh_background(model, *field);
  expect_good(model, r, *field, 0.95, 0.05 * 0.1 * 0.1);
  std::map<int, std::set<std::pair<double, double>>> equator;  // patch → (t, z) on the shared curve
  int shared = -1;
  for (const CurveInfo& c : model.curves)
    if (c.patches.size() == 2) shared = c.tag;
  ASSERT_GE(shared, 0);
  for (const PatchMesh& pm : r.patches)
    pm.mesh.for_each_node([&](NodeH n) {
      if (pm.mesh.cls(n).kind == NodeKind::Curve && pm.mesh.cls(n).tag == shared)
        equator[pm.patch].insert({pm.mesh.cls(n).t, pm.mesh.xyz(n).x()});
    });
  ASSERT_EQ(equator.size(), 2U);
  EXPECT_EQ(equator.begin()->second, std::next(equator.begin())->second);
  EXPECT_GE(equator.begin()->second.size(), 40U);  // 2π / 0.1 ≈ 63 segments
}

TEST(BackgroundDegenerate, AnisotropicMetricAtTheApexAndThePoles) {
  const auto field = test::rotated_metric(0.2, 0.05, 0.3);
  for (const CadModel& model : {test::occ_cone(1.0, 2.0, 2 * kPi), test::occ_sphere(1.0, 2 * kPi)}) {
    SCOPED_TRACE(model.source);
    expect_good(model, mesh_background(model, *field), *field, 0.9, 1e-5);
  }
}

TEST(BackgroundDegenerate, Deterministic) {
  const CadModel model = test::occ_sphere(1.0, 2 * kPi);
  const auto field = test::rotated_metric(0.2, 0.05, 0.3);
  const BackgroundResult a = mesh_background(model, *field), b = mesh_background(model, *field);
  for (std::size_t k = 0; k < a.patches.size(); ++k) {
    const Mesh &ma = a.patches[k].mesh, &mb = b.patches[k].mesh;
    ASSERT_EQ(ma.n_nodes(), mb.n_nodes());
    ASSERT_EQ(ma.n_faces(), mb.n_faces());
    ma.for_each_node([&](NodeH n) { EXPECT_EQ(ma.uv(n), mb.uv(n)); });
    ma.for_each_face([&](FaceH f) { EXPECT_EQ(ma.face_nodes(f), mb.face_nodes(f)); });
  }
}

TEST(BackgroundDegenerate, ConeFromAGeoFileWithItsBase) {
  // Gmsh's own cone (addCone through a .geo): lateral surface + base disc sharing a circle.
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "aniquad_bg_cone.geo";
  {
    std::ofstream out(path);
    out << test::cone_geo(1.0, 1.5);
  }
  const CadModel model = load_geometry(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(model.patches.size(), 2U);
  const auto field = test::isotropic_metric(0.12);
  const BackgroundResult r = mesh_background(model, *field);
  for (const PatchMesh& pm : r.patches) {
    SCOPED_TRACE("patch " + std::to_string(pm.patch));
    const PatchFigures f = figures(model, pm, *field);
    EXPECT_EQ(f.n_inverted_uv, 0);
    EXPECT_EQ(f.n_folded, 0);
    EXPECT_GT(f.min_area_3d, 0.05 * 0.12 * 0.12);
    EXPECT_GE(f.frac_in, 0.95);
    EXPECT_EQ(f.n_boundary % 2, 0);
    if (model.patch(pm.patch).type == "Cone") {
      EXPECT_EQ(f.n_poles, 1);
      EXPECT_GE(f.pole_len_min, 0.5);
      EXPECT_LE(f.pole_len_max, 2.0);
    }
  }
}

}  // namespace
}  // namespace aniquad
