#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "mesher/cases/basic_metrics.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/cases/case_metrics.hpp"

namespace aniquad {
namespace {

double signed_loop_area(const CadModel& m, int patch, const std::vector<CurveUse>& loop) {
  std::vector<Vec2> poly;
  for (const CurveUse& use : loop) {
    const auto [t0, t1] = m.curve(use.curve).geom->range();
    for (int k = 0; k < 16; ++k) {
      const double t = use.forward ? t0 + (t1 - t0) * k / 16.0 : t1 - (t1 - t0) * k / 16.0;
      poly.push_back(m.curve(use.curve).geom->uv_on(patch, t, use.which));
    }
  }
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i)
    a += poly[i].x() * poly[(i + 1) % poly.size()].y() - poly[(i + 1) % poly.size()].x() * poly[i].y();
  return 0.5 * a;
}

/// Size of M along the unit vector e: 1/sqrt(eᵀMe).
double size_along(const Mat3& M, const Vec3& e) {
  return 1.0 / std::sqrt(e.dot(M * e));
}

void expect_points(const CadModel& m, std::vector<Vec3> expected) {
  ASSERT_EQ(m.points.size(), expected.size());
  for (const Vec3& x : expected) {
    bool found = false;
    for (const PointInfo& p : m.points) found = found || (p.xyz - x).norm() < 1e-9;
    EXPECT_TRUE(found) << m.source << ": no point at " << x.transpose();
  }
}

TEST(Cases, NamesAndErrors) {
  EXPECT_EQ(case_names(), (std::vector<std::string>{"cylinder", "nozzle", "plate", "wing"}));
  try {
    (void)make_case("bracket");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown case 'bracket' (valid: cylinder, nozzle, plate, wing)");
  }
  try {
    (void)make_case("plate", {{"k", 1.0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "case 'plate': unknown parameter 'k' (valid: h0, h_max, s, scale)");
  }
  try {
    (void)make_case("cylinder", {{"c", -1.0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("case 'cylinder': parameter 'c' = -1"), std::string::npos)
        << e.what();
  }
}

TEST(Cases, PlateGeometryAndMetric) {
  const Case c = make_case("plate");
  EXPECT_EQ(c.params.at("s"), 0.64);
  ASSERT_EQ(c.model.patches.size(), 1u);
  ASSERT_EQ(c.model.curves.size(), 4u);
  expect_points(c.model, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  const PatchInfo& p = c.model.patches[0];
  ASSERT_EQ(p.loops.size(), 1u);
  EXPECT_EQ(p.loops[0].size(), 4u);
  EXPECT_NEAR(std::abs(signed_loop_area(c.model, p.tag, p.loops[0])), 1.0, 1e-12);
  EXPECT_GT(signed_loop_area(c.model, p.tag, p.loops[0]), 0.0);
  const double sq = std::sqrt(0.5);
  const Vec3 e1(sq, sq, 0), e2(-sq, sq, 0);
  // Centre: on both diagonals, 0.005 across each, so 0.005 in every in-plane direction.
  const Mat3 Mc = c.metric->at(Vec3(0.5, 0.5, 0));
  EXPECT_NEAR(size_along(Mc, e1), 0.005, 1e-12);
  EXPECT_NEAR(size_along(Mc, e2), 0.005, 1e-12);
  // On diagonal 1 at (0.1, 0.1): across (e2) 0.005; along e1, M2's across size h2 (< 0.2).
  const double d2 = std::abs(0.1 + 0.1 - 1.0) * sq;
  const double h2 = 0.2 - 0.195 * std::exp(-d2 / 0.64);
  const Mat3 M = c.metric->at(Vec3(0.1, 0.1, 0));
  EXPECT_NEAR(size_along(M, e2), 0.005, 1e-12);
  EXPECT_NEAR(size_along(M, e1), h2, 1e-12);
  EXPECT_NEAR(e1.dot(M * e2), 0.0, 1e-6 * M.norm());
  // Overrides: scale multiplies every size.
  const Case half = make_case("plate", {{"scale", 0.5}, {"h0", 0.01}});
  EXPECT_NEAR(size_along(half.metric->at(Vec3(0.5, 0.5, 0)), e1), 0.005, 1e-12);
}

TEST(Cases, WingGeometryAndMetric) {
  const Case c = make_case("wing");
  ASSERT_EQ(c.model.patches.size(), 1u);
  ASSERT_EQ(c.model.curves.size(), 4u);
  expect_points(c.model, {{0, 0, 0}, {1, 0, 0}, {0.9, 2, 0}, {0.5, 2, 0}});
  const PatchInfo& p = c.model.patches[0];
  EXPECT_GT(signed_loop_area(c.model, p.tag, p.loops[0]), 0.0);
  // Leading-edge midpoint: 0.005 across the edge, 0.1 along it.
  const Vec3 t = Vec3(0.5, 2, 0).normalized(), n(-t.y(), t.x(), 0);
  const Mat3 M = c.metric->at(Vec3(0.25, 1.0, 0));
  EXPECT_NEAR(size_along(M, n), 0.005, 1e-9);
  EXPECT_NEAR(size_along(M, t), 0.1, 1e-3);
  // 0.05 inside the leading edge (the trailing edge is 0.65 away): across = 0.1 - 0.095 e^-0.5.
  const Vec3 inside = Vec3(0.25, 1.0, 0) - 0.05 * n;  // n points out of the planform (to -x)
  EXPECT_NEAR(size_along(c.metric->at(inside), n), 0.1 - 0.095 * std::exp(-0.5), 1e-6);
  EXPECT_NEAR(size_along(c.metric->at(inside), t), 0.1, 2e-4);  // the trailing edge: e^-6.5
  // Mid-span between the edges, about 0.34 from both: nearly isotropic 0.1.
  EXPECT_NEAR(size_along(c.metric->at(Vec3(0.6, 1.0, 0)), Vec3::UnitY()), 0.1, 2e-3);
}

TEST(Cases, NozzleThreePatchesSharingTwoCircles) {
  const Case c = make_case("nozzle");
  const CadModel& m = c.model;
  ASSERT_EQ(m.patches.size(), 3u);
  ASSERT_EQ(m.curves.size(), 7u);  // 3 seams + 4 circles
  int n_shared = 0;
  for (const CurveInfo& cv : m.curves) {
    const auto [t0, t1] = cv.geom->range();
    std::vector<double> ts{t0, 0.5 * (t0 + t1)};
    std::vector<Vec3> x(2);
    cv.geom->evaluate(ts, x, {});
    const bool is_circle = std::abs(x[0].z() - x[1].z()) < 1e-9;
    if (is_circle && cv.patches.size() == 2) {
      ++n_shared;
      EXPECT_TRUE(std::abs(x[0].z() - 30) < 1e-9 || std::abs(x[0].z() - 60) < 1e-9) << "curve " << cv.tag;
    } else {
      EXPECT_EQ(cv.patches.size(), 1u) << "curve " << cv.tag;
    }
  }
  EXPECT_EQ(n_shared, 2);
  for (const PatchInfo& p : m.patches) {
    EXPECT_TRUE(p.periodic_u) << "patch " << p.tag;
    ASSERT_EQ(p.loops.size(), 1u);
    ASSERT_EQ(p.loops[0].size(), 4u);
    EXPECT_GT(signed_loop_area(m, p.tag, p.loops[0]), 0.0) << "patch " << p.tag;
    std::map<int, int> uses;
    for (const CurveUse& u : p.loops[0]) uses[u.curve] += 1 + 10 * u.which;
    int n_seams = 0;
    for (const auto& [cv, code] : uses) n_seams += code == 12;  // used once with which 0, once with 1
    EXPECT_EQ(n_seams, 1) << "patch " << p.tag;
    // The radius profile: 20 up to z = 30, 20 -> 10 up to z = 60, 10 up to z = 100.
    const Vec3 x = p.surface->point(0.5 * (p.uv_min + p.uv_max));
    const double r = x.head<2>().norm();
    const double expected = x.z() < 30 ? 20.0 : x.z() < 60 ? 20.0 - (x.z() - 30) / 3.0 : 10.0;
    EXPECT_NEAR(r, expected, 1e-9) << "patch " << p.tag << " at z = " << x.z();
  }
  for (double z : {0.0, 45.0, 100.0}) {
    const Mat3 M = c.metric->at(Vec3(15, 0, z));
    EXPECT_NEAR(size_along(M, Vec3::UnitZ()), 7.5 - 7.3 * std::exp(-0.05 * z), 1e-12);
    EXPECT_NEAR(size_along(M, Vec3::UnitX()), std::min(75 - 73 * std::exp(-0.05 * z), 10.0), 1e-12);
    EXPECT_NEAR(size_along(M, Vec3::UnitY()), std::min(75 - 73 * std::exp(-0.05 * z), 10.0), 1e-12);
  }
}

TEST(Cases, CylinderQuarterShellAndMetric) {
  const Case c = make_case("cylinder", {{"c", 0.5}});
  const CadModel& m = c.model;
  ASSERT_EQ(m.patches.size(), 1u);
  ASSERT_EQ(m.curves.size(), 4u);
  expect_points(m, {{1, 0, 0}, {0, 1, 0}, {1, 0, 2}, {0, 1, 2}});
  const PatchInfo& p = m.patches[0];
  EXPECT_FALSE(p.periodic_u || p.periodic_v);
  ASSERT_EQ(p.loops.size(), 1u);
  EXPECT_GT(signed_loop_area(m, p.tag, p.loops[0]), 0.0);
  for (double fu : {0.0, 0.3, 1.0})
    for (double fv : {0.0, 0.6, 1.0}) {
      const Vec2 uv = p.uv_min + Vec2(fu * (p.uv_max - p.uv_min).x(), fv * (p.uv_max - p.uv_min).y());
      const Vec3 x = p.surface->point(uv);
      EXPECT_NEAR(x.head<2>().norm(), 1.0, 1e-12);
      EXPECT_GE(x.z(), -1e-12);
      EXPECT_LE(x.z(), 2 + 1e-12);
      EXPECT_GE(std::atan2(x.y(), x.x()), -1e-12);
      EXPECT_LE(std::atan2(x.y(), x.x()), std::numbers::pi / 2 + 1e-12);
    }
  for (double theta : {0.0, 0.2, 1.5}) {
    const Vec3 x(std::cos(theta), std::sin(theta), 1.0);
    const Vec3 e_theta(-std::sin(theta), std::cos(theta), 0), e_r(std::cos(theta), std::sin(theta), 0);
    const Mat3 M = c.metric->at(x);
    EXPECT_NEAR(size_along(M, e_theta), 0.5 * (0.25 - 0.2375 * std::exp(-theta / 0.25)), 1e-12);
    EXPECT_NEAR(size_along(M, Vec3::UnitZ()), 0.5 * 0.25, 1e-12);
    EXPECT_NEAR(size_along(M, e_r), 0.5 * 0.25, 1e-12);
  }
  EXPECT_NEAR(size_along(c.metric->at(Vec3(1, 0, 0)), Vec3::UnitY()) /
                  size_along(c.metric->at(Vec3(1, 0, 0)), Vec3::UnitZ()),
              1.0 / 20.0, 1e-12);  // 20:1 at θ = 0
}

TEST(Cases, OutwardSideIsAwayFromTheAxisOrUp) {
  for (const std::string& name : case_names()) {
    const Case c = make_case(name);
    for (const PatchInfo& p : c.model.patches) {
      const Vec2 uv = 0.5 * (p.uv_min + p.uv_max);
      Vec3 x, ru, rv;
      p.surface->evaluate({&uv, 1}, {&x, 1}, {&ru, 1}, {&rv, 1});
      const Vec3 n = p.orientation * ru.cross(rv);
      const Vec3 away = name == "plate" || name == "wing" ? Vec3::UnitZ() : Vec3(x.x(), x.y(), 0.0);
      EXPECT_GT(n.dot(away), 0.0) << name << " patch " << p.tag;
    }
  }
}

TEST(BasicMetrics, ConstantAndIsotropic) {
  const IsotropicMetric iso(0.25);
  EXPECT_TRUE(iso.at(Vec3(3, 4, 5)).isApprox(Mat3::Identity() * 16.0));
  EXPECT_EQ(iso.describe(), "isotropic h=0.25");
  EXPECT_THROW(IsotropicMetric(0.0), std::invalid_argument);
  Mat3 A = Mat3::Identity();
  A(0, 1) = A(1, 0) = 0.5;
  const ConstantMetric cm(A);
  EXPECT_EQ(cm.at(Vec3::Zero()), A);
  Mat3 bad = Mat3::Identity();
  bad(2, 2) = -1;
  EXPECT_THROW(ConstantMetric{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace aniquad
