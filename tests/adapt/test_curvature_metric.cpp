// The geometry's curvature metric on analytic surfaces: principal curvatures and directions,
// and the sizes √(8 D / |κ|) bounded to [h_min, h_max].
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "adapt/curvature_metric.hpp"

namespace aniquad::adapt {
namespace {

class Cylinder final : public Surface {  // r(u, v) = (R cos u, R sin u, v)
 public:
  explicit Cylinder(double R) : R_(R) {}
  void evaluate(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Vec3> ru,
                std::span<Vec3> rv) const override {
    for (std::size_t i = 0; i < uv.size(); ++i) {
      const double u = uv[i].x(), v = uv[i].y();
      if (!xyz.empty()) xyz[i] = Vec3(R_ * std::cos(u), R_ * std::sin(u), v);
      if (!ru.empty()) ru[i] = Vec3(-R_ * std::sin(u), R_ * std::cos(u), 0.0);
      if (!rv.empty()) rv[i] = Vec3::UnitZ();
    }
  }

 private:
  double R_;
};

class Sphere final : public Surface {  // longitude u, latitude v
 public:
  explicit Sphere(double R) : R_(R) {}
  void evaluate(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Vec3> ru,
                std::span<Vec3> rv) const override {
    for (std::size_t i = 0; i < uv.size(); ++i) {
      const double u = uv[i].x(), v = uv[i].y();
      if (!xyz.empty()) xyz[i] = R_ * Vec3(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
      if (!ru.empty()) ru[i] = R_ * Vec3(-std::cos(v) * std::sin(u), std::cos(v) * std::cos(u), 0.0);
      if (!rv.empty()) rv[i] = R_ * Vec3(-std::sin(v) * std::cos(u), -std::sin(v) * std::sin(u), std::cos(v));
    }
  }

 private:
  double R_;
};

constexpr double pi = std::numbers::pi;

TEST(CurvatureMetric, CylinderCurvesRoundOnly) {
  const Cylinder s(2.0);
  const Curvature c = principal_curvatures(s, Vec2(0.7, 0.3), Vec2(0, 0), Vec2(2 * pi, 1));
  EXPECT_NEAR(std::abs(c.k1), 0.5, 1e-6);
  EXPECT_NEAR(c.k2, 0.0, 1e-6);
  EXPECT_NEAR(std::abs(c.d1.dot(Vec3(-std::sin(0.7), std::cos(0.7), 0.0))), 1.0, 1e-6);  // round
  EXPECT_NEAR(std::abs(c.d2.z()), 1.0, 1e-6);                                            // along the axis
  const CurvatureMetricOptions o{1e-3, 1e-3, 0.5};
  const Mat3 M = curvature_metric(c, o);
  const double h_round = std::sqrt(8 * 1e-3 * 2.0);  // 0.126
  EXPECT_NEAR(1.0 / std::sqrt(c.d1.dot(M * c.d1)), h_round, 1e-6);
  EXPECT_NEAR(1.0 / std::sqrt(c.d2.dot(M * c.d2)), 0.5, 1e-9);  // flat: h_max
}

TEST(CurvatureMetric, SphereIsotropicAndBounded) {
  const Sphere s(1.0);
  for (const Vec2& uv : {Vec2(0.3, 0.2), Vec2(2.0, -1.0), Vec2(1.0, pi / 2)}) {  // the last at a pole
    SCOPED_TRACE(uv.transpose());
    const Curvature c = principal_curvatures(s, uv, Vec2(0, -pi / 2), Vec2(2 * pi, pi / 2));
    EXPECT_NEAR(std::abs(c.k1), 1.0, 1e-4);
    EXPECT_NEAR(std::abs(c.k2), 1.0, 1e-4);
    const Mat3 M = curvature_metric(c, {1e-3, 1e-3, 1.0});
    EXPECT_TRUE(M.allFinite());
    const Eigen::SelfAdjointEigenSolver<Mat3> es(M);
    EXPECT_NEAR(1.0 / std::sqrt(es.eigenvalues()(2)), std::sqrt(8e-3), 1e-4);  // both tangent sizes
    EXPECT_NEAR(1.0 / std::sqrt(es.eigenvalues()(1)), std::sqrt(8e-3), 1e-4);
  }
  // Bounded: a tolerance so large that the size would exceed h_max, and one below h_min.
  const Curvature c = principal_curvatures(s, Vec2(0.3, 0.2), Vec2(0, -pi / 2), Vec2(2 * pi, pi / 2));
  const Eigen::SelfAdjointEigenSolver<Mat3> big(curvature_metric(c, {10.0, 0.01, 0.5}));
  EXPECT_NEAR(1.0 / std::sqrt(big.eigenvalues()(2)), 0.5, 1e-9);
  const Eigen::SelfAdjointEigenSolver<Mat3> small(curvature_metric(c, {1e-8, 0.01, 0.5}));
  EXPECT_NEAR(1.0 / std::sqrt(small.eigenvalues()(2)), 0.01, 1e-9);
}

TEST(CurvatureMetric, BadOptionsAreNamed) {
  const Curvature c;
  EXPECT_THROW((void)curvature_metric(c, {0.0, 1e-3, 1.0}), std::invalid_argument);
  EXPECT_THROW((void)curvature_metric(c, {std::nan(""), 1e-3, 1.0}), std::invalid_argument);
  try {
    (void)curvature_metric(c, {1e-3, 1.0, 0.5});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--hmax 0.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aniquad::adapt
