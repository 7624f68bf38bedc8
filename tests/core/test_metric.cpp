#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "mesher/core/metric.hpp"

namespace aniquad {
namespace {

constexpr double kPi = std::numbers::pi;

// A random SPD 2×2 metric with sizes in [1e-3, 1] (anisotropy up to 1000) and a random axis.
Mat2 random_metric2(std::mt19937& rng) {
  std::uniform_real_distribution<double> ang(0.0, kPi);
  std::uniform_real_distribution<double> lg(-3.0, 0.0);
  const double a = ang(rng);
  return metric::from_sizes(Vec2(std::cos(a), std::sin(a)), std::pow(10.0, lg(rng)), std::pow(10.0, lg(rng)));
}

Mat3 random_metric3(std::mt19937& rng) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> lg(-2.0, 0.0);
  Mat3 E;
  for (int i = 0; i < 9; ++i) E.data()[i] = g(rng);
  return metric::from_sizes(E,
                            Vec3(std::pow(10.0, lg(rng)), std::pow(10.0, lg(rng)), std::pow(10.0, lg(rng))));
}

template <class M>
double rel_diff(const M& A, const M& B) {
  return (A - B).norm() / std::max(A.norm(), B.norm());
}

// Literal eq. A5 (acos form), as an independent reference for metric::angle.
double angle_a5(const Mat2& M, const Vec2& du, const Vec2& dv) {
  const double c = du.dot(M * dv) / (std::sqrt(du.dot(M * du)) * std::sqrt(dv.dot(M * dv)));
  const double t = std::acos(std::clamp(c, -1.0, 1.0));
  return du.x() * dv.y() - du.y() * dv.x() > 0.0 ? t : 2.0 * kPi - t;
}

TEST(Metric, Eig2DecomposesRandomSymmetric) {
  const unsigned seed = 12345;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  for (int it = 0; it < 200; ++it) {
    const double a = g(rng), b = g(rng), c = g(rng);
    const Mat2 M{{a, b}, {b, c}};
    const metric::Eig2 e = metric::eig(M);
    EXPECT_LE(e.values(0), e.values(1));
    EXPECT_LT((e.vectors.transpose() * e.vectors - Mat2::Identity()).norm(), 1e-14);
    EXPECT_LT((M * e.vectors - e.vectors * e.values.asDiagonal()).norm(), 1e-13 * (1.0 + M.norm()));
  }
  const metric::Eig2 r = metric::eig(Mat2(3.0 * Mat2::Identity()));
  EXPECT_EQ(r.values, Vec2(3.0, 3.0));
  EXPECT_EQ(r.vectors, Mat2::Identity());
  const metric::Eig2 d = metric::eig(Mat2(Vec2(5.0, 2.0).asDiagonal()));
  EXPECT_EQ(d.values, Vec2(2.0, 5.0));
  EXPECT_NEAR(std::abs(d.vectors(1, 0)), 1.0, 1e-15);  // smallest along v
  EXPECT_NEAR(std::abs(d.vectors(0, 1)), 1.0, 1e-15);
}

// An ill-conditioned metric (a surface metric near a pole): [1 1; 1 1+2⁻ᵏ] has the exact
// determinant 2⁻ᵏ, so λ₁ = 2⁻ᵏ / λ₂ to an ulp or two. mean − radius loses it (relative error
// ~2⁻⁵²⁺ᵏ: it gave 0 at k = 52, and metric::log threw "not SPD" on a valid metric).
TEST(Metric, Eig2SmallEigenvalueOfIllConditionedMetricIsAccurate) {
  for (int k = 10; k <= 52; ++k) {
    SCOPED_TRACE("k " + std::to_string(k));
    const double eps = std::ldexp(1.0, -k);
    const Mat2 M{{1.0, 1.0}, {1.0, 1.0 + eps}};
    const metric::Eig2 e = metric::eig(M);
    const double big = 0.5 * ((2.0 + eps) + std::sqrt(4.0 + eps * eps));
    EXPECT_NEAR(e.values(1), big, 4e-16 * big);
    EXPECT_NEAR(e.values(0), eps / big, 4e-16 * (eps / big));
    EXPECT_LT((M * e.vectors - e.vectors * e.values.asDiagonal()).norm(), 1e-15 * M.norm());
    EXPECT_TRUE(metric::is_spd(M));
    const Mat2 L = metric::log(M);  // threw at k = 52
    EXPECT_LT(rel_diff(Mat2(metric::exp(L)), M), 1e-12);
  }
  // The same for a negative definite matrix (the larger magnitude is mean − radius).
  const metric::Eig2 n = metric::eig(Mat2{{-1.0, -1.0}, {-1.0, -1.0 - 0x1p-52}});
  EXPECT_NEAR(n.values(1), -0x1p-52 / 2.0, 4e-16 * 0x1p-53);
  EXPECT_FALSE(metric::is_spd(Mat2{{-1.0, -1.0}, {-1.0, -1.0 - 0x1p-52}}));
}

TEST(Metric, Eig3DecomposesRandomSymmetric) {
  const unsigned seed = 777;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  for (int it = 0; it < 50; ++it) {
    const Mat3 M = random_metric3(rng);
    const metric::Eig3 e = metric::eig(M);
    EXPECT_LE(e.values(0), e.values(1));
    EXPECT_LE(e.values(1), e.values(2));
    EXPECT_LT((M * e.vectors - e.vectors * e.values.asDiagonal()).norm(), 1e-12 * M.norm());
  }
}

TEST(Metric, FromSizes2RecoversSizesAndDirections) {
  const Vec2 dir(3.0, 4.0);  // not unit on purpose
  const Mat2 M = metric::from_sizes(dir, 0.1, 2.0);
  const metric::Eig2 e = metric::eig(M);
  // Smallest eigenvalue 1/h² belongs to the largest size h = 2 along e₂ ⟂ e₁.
  EXPECT_NEAR(1.0 / std::sqrt(e.values(0)), 2.0, 1e-13);
  EXPECT_NEAR(1.0 / std::sqrt(e.values(1)), 0.1, 1e-15);
  EXPECT_NEAR(std::abs(e.vectors.col(1).dot(dir.normalized())), 1.0, 1e-14);
  EXPECT_NEAR(metric::length(dir.normalized(), M), 10.0, 1e-13);
  EXPECT_NEAR(metric::length(Vec2(-4.0, 3.0) / 5.0, M), 0.5, 1e-14);
}

TEST(Metric, FromSizes3RecoversSizesAndOrthonormalisesDirections) {
  Mat3 E;
  E.col(0) = Vec3(1.0, 1.0, 0.0);
  E.col(1) = Vec3(0.0, 1.0, 0.0);  // not orthogonal to e₁: Gram–Schmidt keeps e₁, then its plane
  E.col(2) = Vec3(0.0, 0.0, 5.0);
  const Mat3 M = metric::from_sizes(E, Vec3(0.5, 0.25, 4.0));
  const Vec3 e1 = Vec3(1, 1, 0).normalized();
  const Vec3 e2 = Vec3(-1, 1, 0).normalized();
  EXPECT_NEAR(e1.dot(M * e1), 4.0, 1e-13);
  EXPECT_NEAR(e2.dot(M * e2), 16.0, 1e-13);
  EXPECT_NEAR(M(2, 2), 1.0 / 16.0, 1e-15);
  EXPECT_NEAR(e1.dot(M * e2), 0.0, 1e-13);
}

TEST(Metric, FromSizesAndIsotropicRejectNonPositiveSizes) {
  try {
    (void)metric::from_sizes(Vec2(1, 0), 0.1, -2.0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("h = -2"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)metric::isotropic(0.0), std::invalid_argument);
  EXPECT_THROW((void)metric::from_sizes(Vec2(0, 0), 1.0, 1.0), std::domain_error);
  Mat3 E = Mat3::Identity();
  E.col(2) = E.col(0);
  EXPECT_THROW((void)metric::from_sizes(E, Vec3(1, 1, 1)), std::domain_error);
  EXPECT_EQ(metric::isotropic(0.5), Mat3(4.0 * Mat3::Identity()));
}

TEST(Metric, IsSpd) {
  EXPECT_TRUE(metric::is_spd(Mat2(Mat2::Identity())));
  const Mat2 indefinite{{1, 2}, {2, 1}};
  EXPECT_FALSE(metric::is_spd(indefinite));
  const Mat2 asym{{2, 1}, {0, 2}};
  EXPECT_FALSE(metric::is_spd(asym));
  EXPECT_FALSE(metric::is_spd(Mat2(Mat2::Zero())));
  EXPECT_FALSE(metric::is_spd(Mat2{{std::nan(""), 0}, {0, 1}}));
  EXPECT_TRUE(metric::is_spd(metric::isotropic(0.1)));
  Mat3 semi = Mat3::Identity();
  semi(2, 2) = 0.0;
  EXPECT_FALSE(metric::is_spd(semi));
  Mat3 neg = Mat3::Identity();
  neg(0, 1) = neg(1, 0) = 1.5;
  EXPECT_FALSE(metric::is_spd(neg));
}

TEST(Metric, MatrixFunctionRoundTrips2) {
  const unsigned seed = 4242;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  for (int it = 0; it < 200; ++it) {
    const Mat2 M = random_metric2(rng);
    const Mat2 S = metric::sqrt(M);
    const Mat2 Si = metric::inv_sqrt(M);
    EXPECT_LT(rel_diff(Mat2(S * S), M), 1e-12);
    EXPECT_LT((Si * M * Si - Mat2::Identity()).norm(), 1e-9);  // κ(M) up to 1e6
    EXPECT_LT((S * Si - Mat2::Identity()).norm(), 1e-9);
    EXPECT_LT(rel_diff(metric::exp(metric::log(M)), M), 1e-12);
    EXPECT_TRUE(metric::is_spd(S));
  }
  // Known values: log of diag(e, e²), sqrt of diag(4, 9).
  const Mat2 L = metric::log(Mat2(Vec2(std::exp(1.0), std::exp(2.0)).asDiagonal()));
  EXPECT_NEAR(L(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(L(1, 1), 2.0, 1e-15);
  EXPECT_EQ(metric::sqrt(Mat2(Vec2(4.0, 9.0).asDiagonal())), Mat2(Vec2(2.0, 3.0).asDiagonal()));
}

TEST(Metric, MatrixFunctionRoundTrips3) {
  const unsigned seed = 99;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  for (int it = 0; it < 50; ++it) {
    const Mat3 M = random_metric3(rng);
    const Mat3 S = metric::sqrt(M);
    const Mat3 Si = metric::inv_sqrt(M);
    EXPECT_LT(rel_diff(Mat3(S * S), M), 1e-12);
    EXPECT_LT((Si * M * Si - Mat3::Identity()).norm(), 1e-10);
    EXPECT_LT(rel_diff(metric::exp(metric::log(M)), M), 1e-12);
  }
}

TEST(Metric, MatrixFunctionsOfNonSpdThrow) {
  const Mat2 bad{{1, 2}, {2, 1}};  // eigenvalues −1, 3
  try {
    (void)metric::log(bad);
    FAIL() << "no throw";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)metric::sqrt(Mat3(-Mat3::Identity())), std::domain_error);
  EXPECT_NO_THROW((void)metric::exp(bad));  // exp takes any symmetric matrix
  EXPECT_THROW((void)metric::intersect(bad, Mat2(Mat2::Identity())), std::domain_error);
  EXPECT_THROW((void)metric::intersect(Mat2(Mat2::Identity()), bad), std::domain_error);
  EXPECT_THROW((void)metric::intersect(Mat3(Mat3::Identity()), Mat3(-Mat3::Identity())), std::domain_error);
}

// Checks the defining properties of A ∩ B on random directions and on the generalised
// eigenvectors p of (B, A), an independent solver: vᵀ(A∩B)v ≥ max(vᵀAv, vᵀBv) for every v,
// with equality along every pᵢ.
template <class M, class V>
void expect_intersection(const M& A, const M& B, std::mt19937& rng) {
  const M I = metric::intersect(A, B);
  std::normal_distribution<double> g;
  for (int k = 0; k < 20; ++k) {
    V v;
    for (int i = 0; i < v.size(); ++i) v(i) = g(rng);
    const double lo = std::max(v.dot(A * v), v.dot(B * v));
    EXPECT_GE(v.dot(I * v), lo * (1.0 - 1e-10));
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<M> ges(B, A);
  for (int i = 0; i < A.rows(); ++i) {
    const V p = ges.eigenvectors().col(i);
    const double want = std::max(p.dot(A * p), p.dot(B * p));
    EXPECT_NEAR(p.dot(I * p), want, 1e-9 * want);
  }
}

TEST(Metric, IntersectionDominatesBothAndIsTight) {
  const unsigned seed = 2024;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  for (int it = 0; it < 200; ++it) {
    const Mat2 A = random_metric2(rng);
    const Mat2 B = random_metric2(rng);
    expect_intersection<Mat2, Vec2>(A, B, rng);
  }
  for (int it = 0; it < 50; ++it) {
    const Mat3 A = random_metric3(rng);
    const Mat3 B = random_metric3(rng);
    expect_intersection<Mat3, Vec3>(A, B, rng);
  }
}

TEST(Metric, IntersectionIsIdempotentAndCommutes) {
  const unsigned seed = 31337;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  for (int it = 0; it < 100; ++it) {
    const Mat2 A = random_metric2(rng);
    const Mat2 B = random_metric2(rng);
    EXPECT_LT(rel_diff(metric::intersect(A, A), A), 1e-13);
    EXPECT_EQ(metric::intersect(A, B), metric::intersect(B, A));  // bit for bit
    // Nearly equal inputs: the result is within round-off of either.
    const Mat2 A2 = A * (1.0 + 1e-13);
    EXPECT_LT(rel_diff(metric::intersect(A, A2), A), 1e-12);
    const Mat3 C = random_metric3(rng);
    const Mat3 D = random_metric3(rng);
    EXPECT_LT(rel_diff(metric::intersect(C, C), C), 1e-12);
    EXPECT_EQ(metric::intersect(C, D), metric::intersect(D, C));
  }
}

TEST(Metric, IntersectionOfCoaxialMetricsIsExact) {
  const Vec2 e(std::cos(0.3), std::sin(0.3));
  const Mat2 A = metric::from_sizes(e, 0.1, 1.0);
  const Mat2 B = metric::from_sizes(e, 0.5, 0.2);
  const Mat2 want = metric::from_sizes(e, 0.1, 0.2);
  EXPECT_LT(rel_diff(metric::intersect(A, B), want), 1e-13);
  // Nested: the smaller ellipse wins entirely; isotropic (repeated eigenvalues) inputs.
  const Mat2 small = metric::from_sizes(e, 0.05, 0.1);
  EXPECT_LT(rel_diff(metric::intersect(A, small), small), 1e-13);
  const Mat2 iso = Mat2::Identity() / 0.04;  // h = 0.2
  EXPECT_LT(rel_diff(metric::intersect(iso, Mat2(Mat2::Identity())), iso), 1e-14);
  EXPECT_LT(rel_diff(metric::intersect(A, iso), metric::from_sizes(e, 0.1, 0.2)), 1e-13);
  const Mat3 E = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Mat3 A3 = metric::from_sizes(E, Vec3(0.1, 1.0, 0.3));
  const Mat3 B3 = metric::from_sizes(E, Vec3(0.5, 0.2, 0.3));  // repeated on the third axis
  EXPECT_LT(rel_diff(metric::intersect(A3, B3), metric::from_sizes(E, Vec3(0.1, 0.2, 0.3))), 1e-12);
}

TEST(Metric, InterpolationOfEqualMetricsIsExact) {
  std::mt19937 rng(5);
  const Mat2 A = random_metric2(rng);
  const std::vector<Mat2> Ms{A, A, A};
  const std::vector<double> w{0.2, 0.3, 0.5};
  EXPECT_EQ(metric::interpolate(Ms, w), A);
  const Mat3 C = random_metric3(rng);
  const std::vector<Mat3> Cs{C, C};
  const std::vector<double> w2{1.0, 3.0};
  EXPECT_EQ(metric::interpolate(Cs, w2), C);
}

TEST(Metric, InterpolationIsLogEuclidean) {
  // Coaxial metrics: eigenvalues interpolate geometrically, λ = λ₀^(1−t) λ₁^t.
  const Vec2 e(std::cos(1.1), std::sin(1.1));
  const std::vector<Mat2> Ms{metric::from_sizes(e, 0.01, 1.0), metric::from_sizes(e, 1.0, 0.01)};
  const std::vector<double> half{1.0, 1.0};  // normalised to ½, ½
  EXPECT_LT(rel_diff(metric::interpolate(Ms, half), metric::from_sizes(e, 0.1, 0.1)), 1e-12);
  const std::vector<double> quarter{3.0, 1.0};
  EXPECT_LT(rel_diff(metric::interpolate(Ms, quarter),
                     metric::from_sizes(e, std::pow(10.0, -1.5), std::pow(10.0, -0.5))),
            1e-12);
  const std::vector<double> first{1.0, 0.0};
  EXPECT_LT(rel_diff(metric::interpolate(Ms, first), Ms[0]), 1e-12);
  const std::vector<double> bad_w{1.0};
  EXPECT_THROW((void)metric::interpolate(Ms, bad_w), std::invalid_argument);
  const std::vector<double> zero_w{0.0, 0.0};
  EXPECT_THROW((void)metric::interpolate(Ms, zero_w), std::domain_error);
}

TEST(Metric, LengthOfSegmentIsMeanOfEndLengths) {
  const Mat2 Ma = Mat2(Vec2(4.0, 1.0).asDiagonal());
  const Mat2 Mb = Mat2(Vec2(16.0, 9.0).asDiagonal());
  EXPECT_DOUBLE_EQ(metric::length(Vec2(1.0, 0.0), Ma), 2.0);
  EXPECT_DOUBLE_EQ(metric::length(Vec2(0.0, 2.0), Mb), 6.0);
  const Vec2 a(0.5, 0.5);
  const Vec2 b(1.5, 0.5);
  EXPECT_DOUBLE_EQ(metric::length(a, b, Ma, Mb), 3.0);  // (2 + 4) / 2
  EXPECT_DOUBLE_EQ(metric::length(b, a, Mb, Ma), 3.0);  // symmetric
  EXPECT_DOUBLE_EQ(metric::length(a, b, Ma, Ma), 2.0);  // exact in a constant metric
  const Mat2 M = metric::from_sizes(Vec2(1.0, 1.0), 0.1, 1.0);
  EXPECT_NEAR(metric::length(Vec2(0.1, 0.1) / std::sqrt(2.0), M), 1.0, 1e-14);
}

TEST(Metric, AngleEqA5) {
  const Mat2 I = Mat2::Identity();
  EXPECT_NEAR(metric::angle(I, Vec2(1, 0), Vec2(0, 1)), kPi / 2, 1e-15);
  EXPECT_NEAR(metric::angle(I, Vec2(0, 1), Vec2(1, 0)), 1.5 * kPi, 1e-15);  // du × dv < 0: reflex
  EXPECT_NEAR(metric::angle(I, Vec2(1, 0), Vec2(-1, 0)), kPi, 1e-15);
  EXPECT_EQ(metric::angle(I, Vec2(1, 0), Vec2(2, 0)), 0.0);
  // In M = diag(1, s²), du = (1,0), dv = (1,1): cos θ = 1/√(1+s²), θ = atan(s).
  const double s = 5.0;
  const Mat2 M = Mat2(Vec2(1.0, s * s).asDiagonal());
  EXPECT_NEAR(metric::angle(M, Vec2(1, 0), Vec2(1, 1)), std::atan(s), 1e-14);
  EXPECT_NEAR(metric::angle(M, Vec2(1, 0), Vec2(1, -1)), 2 * kPi - std::atan(s), 1e-14);
  // Orthogonal along the eigen-directions; (1,0) and (0,1) are squashed together: 2 atan(0.1).
  const Mat2 Ms = metric::from_sizes(Vec2(1, 1), 0.1, 1.0);
  EXPECT_NEAR(metric::angle(Ms, Vec2(1, 1), Vec2(-1, 1)), kPi / 2, 1e-14);  // eigen-directions
  EXPECT_NEAR(metric::angle(Ms, Vec2(1, 0), Vec2(0, 1)), 2 * std::atan(0.1), 1e-14);
}

// angle_exceeds(M, du, dv, t) is angle(M, du, dv) > t exactly: random corners of every kind
// (acute, obtuse, reflex, degenerate), thresholds on both sides of its shortcut's 1.6.
TEST(Metric, AngleExceedsIsTheAngleComparison) {
  const unsigned seed = 4242;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  int above = 0, below = 0;
  for (int it = 0; it < 4000; ++it) {
    const Mat2 M = random_metric2(rng);
    const Vec2 du(g(rng), g(rng));
    const Vec2 dv = it % 10 == 0 ? Vec2(2.0 * du) : Vec2(g(rng), g(rng));  // some collinear
    for (const double t : {0.5, 1.5707963267948966, 1.6, 2.0, 2.6179938779914944, 3.1, 5.0}) {
      const bool want = metric::angle(M, du, dv) > t;
      ASSERT_EQ(metric::angle_exceeds(M, du, dv, t), want) << "it " << it << " t " << t;
      (want ? above : below) += 1;
    }
  }
  EXPECT_GT(above, 1000);
  EXPECT_GT(below, 1000);
  EXPECT_FALSE(metric::angle_exceeds(Mat2::Identity(), Vec2(1, 0), Vec2(0, 1), 1.6));
  EXPECT_TRUE(metric::angle_exceeds(Mat2::Identity(), Vec2(1, 0), Vec2(0, -1), 1.6));  // reflex
  EXPECT_TRUE(metric::angle_exceeds(Mat2::Identity(), Vec2(1, 0), Vec2(-1, 0.1), 2.6));
}

TEST(Metric, AngleMatchesLiteralEqA5OnRandomInput) {
  const unsigned seed = 8080;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  for (int it = 0; it < 500; ++it) {
    const Mat2 M = random_metric2(rng);
    const Vec2 du(g(rng), g(rng));
    const Vec2 dv(g(rng), g(rng));
    const double t = metric::angle(M, du, dv);
    EXPECT_TRUE(t >= 0.0 && t < 2 * kPi) << t;
    // acos loses √ε near 0 and π; compare with that tolerance.
    EXPECT_NEAR(t, angle_a5(M, du, dv), 1e-6);
    // The angles from du to dv and from dv to du add up to a full turn.
    EXPECT_NEAR(t + metric::angle(M, dv, du), 2 * kPi, 1e-12);
  }
}

TEST(Metric, SurfaceMetricOfCylinder) {
  const double R = 2.0;
  for (double u : {0.0, 0.4, 2.0, 4.5}) {
    SCOPED_TRACE("u = " + std::to_string(u));
    const Vec3 ru(-R * std::sin(u), R * std::cos(u), 0.0);
    const Vec3 rv(0.0, 0.0, 1.0);
    // Isotropic M3D = I/h²: M = diag(R², 1)/h².
    const double h = 0.1;
    const Mat2 Mi = metric::surface_metric(metric::isotropic(h), ru, rv);
    EXPECT_NEAR(Mi(0, 0), R * R / (h * h), 1e-10);
    EXPECT_NEAR(Mi(1, 1), 1.0 / (h * h), 1e-10);
    EXPECT_NEAR(Mi(0, 1), 0.0, 1e-10);
    EXPECT_EQ(Mi(0, 1), Mi(1, 0));
    // Cylinder-adapted anisotropic M3D (sizes ht around, hz along the axis, hr across):
    // M = diag(R²/ht², 1/hz²) whatever hr.
    Mat3 E;
    E.col(0) = Vec3(std::cos(u), std::sin(u), 0.0);
    E.col(1) = ru.normalized();
    E.col(2) = rv;
    const double ht = 0.05, hz = 0.5;
    const Mat2 Ma = metric::surface_metric(metric::from_sizes(E, Vec3(1e-3, ht, hz)), ru, rv);
    EXPECT_NEAR(Ma(0, 0), R * R / (ht * ht), 1e-8);
    EXPECT_NEAR(Ma(1, 1), 1.0 / (hz * hz), 1e-10);
    EXPECT_NEAR(Ma(0, 1), 0.0, 1e-8);
    // Constant M3D coupling x and z: M = [R²(a sin²u + b cos²u), −R d sin u; ·, c].
    const double a = 3.0, b = 5.0, c = 7.0, d = 1.5;
    const Mat3 M3{{a, 0, d}, {0, b, 0}, {d, 0, c}};
    const Mat2 Mc = metric::surface_metric(M3, ru, rv);
    EXPECT_NEAR(Mc(0, 0), R * R * (a * std::sin(u) * std::sin(u) + b * std::cos(u) * std::cos(u)), 1e-12);
    EXPECT_NEAR(Mc(0, 1), -R * d * std::sin(u), 1e-12);
    EXPECT_NEAR(Mc(1, 1), c, 1e-12);
  }
}

TEST(Metric, HValueEq1) {
  // ½ (1/max λᴬ + 1/max λᴮ): diag(4, 1) → 1/4, diag(1, 100) → 1/100.
  const Mat2 A = Mat2(Vec2(4.0, 1.0).asDiagonal());
  const Mat2 B = Mat2(Vec2(1.0, 100.0).asDiagonal());
  EXPECT_DOUBLE_EQ(metric::h_value(A, B), 0.5 * (0.25 + 0.01));
  EXPECT_DOUBLE_EQ(metric::h_value(A, A), 0.25);
  // Rotation-invariant, symmetric in A, B; = h_min² of the sizes.
  const Mat2 Ar = metric::from_sizes(Vec2(1.0, 2.0), 0.5, 1.0);
  const Mat2 Br = metric::from_sizes(Vec2(-3.0, 1.0), 1.0, 0.1);
  EXPECT_NEAR(metric::h_value(Ar, Br), 0.5 * (0.25 + 0.01), 1e-15);
  EXPECT_EQ(metric::h_value(Ar, Br), metric::h_value(Br, Ar));
}

TEST(Metric, VoigtOrderAndRoundTrip) {
  const Mat3 M{{1, 4, 6}, {4, 2, 5}, {6, 5, 3}};
  const std::array<double, 6> c = metric::to_voigt(M);
  EXPECT_EQ(c, (std::array<double, 6>{1, 2, 3, 4, 5, 6}));  // xx yy zz xy yz xz
  EXPECT_EQ(metric::from_voigt(c), M);
}

}  // namespace
}  // namespace aniquad
