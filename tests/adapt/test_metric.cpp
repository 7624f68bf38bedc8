#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "adapt/hessian.hpp"
#include "adapt/metric_build.hpp"
#include "adapt/zz_indicator.hpp"
#include "fe_bridge/solver/grid.hpp"
#include "fe_bridge/solver/test_problems.hpp"
#include "tests/support/random_mesh.hpp"

namespace aniquad::adapt {
namespace {

NodalField sample(const FeMesh& m, const std::function<double(const Vec3&)>& f,
                  const std::string& name = "u") {
  NodalField u{name, 1, {}};
  for (const Vec3& x : m.nodes) u.values.push_back(f(x));
  return u;
}

// Smallest generalised eigenvalue of (A, B): A ⪰ μ B.
double dominance(const Mat3& A, const Mat3& B) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Mat3> es(A, B, Eigen::EigenvaluesOnly);
  return es.eigenvalues()[0];
}

Eigen::Vector2d tangent_eigs(const MeshGraph& g, std::size_t i, const Mat3& M) {
  const auto T = g.frame[i].T();
  Eigen::SelfAdjointEigenSolver<Mat2> es(T.transpose() * M * T);
  return es.eigenvalues();
}

TEST(LpMetric, ComplexityMatchesTargetForEveryNorm) {
  const FeMesh m = test::random_mixed_mesh(20, 20, 7);
  const MeshGraph g = build_graph(m);
  const auto u = sample(m, fe::tanh_problem(0.05).u);
  const auto H = recover_hessian(m, g, u, 0);
  for (const double p : {1.0, 2.0, std::numeric_limits<double>::infinity()})
    for (const double N : {300.0, 3000.0}) {
      SCOPED_TRACE("p " + std::to_string(p) + " N " + std::to_string(N));
      const MetricResult r =
          lp_metric(m, g, H, {.target_complexity = N, .p = p, .h_min = 1e-4, .h_max = 0.5});
      EXPECT_NEAR(r.complexity, N, 0.05 * N);
      EXPECT_NEAR(complexity(m, r.M), N, 1e-3 * N);  // the free function agrees with the result
      EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
      for (const Mat3& M : r.M) EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3>(M).eigenvalues()[0], 0.0);
    }
}

TEST(LpMetric, ConstantHessianGivesTheAnalyticMetric) {
  // u = x² + 100 y²: |H| = diag(2, 200) everywhere, so M = c·diag(1, 100) with c·10·area = N.
  const FeMesh m = test::random_mixed_mesh(8, 8, 3);
  const auto H =
      recover_hessian(m, sample(m, [](const Vec3& x) { return x.x() * x.x() + 100 * x.y() * x.y(); }), 0);
  const double N = 400.0;
  const MetricResult r = lp_metric(m, H, {.target_complexity = N, .p = 2.0});
  const double c = N / 10.0;
  for (std::size_t i = 0; i < r.M.size(); ++i) {
    EXPECT_NEAR(r.M[i](0, 0), c, 1e-6 * c) << "node " << i;
    EXPECT_NEAR(r.M[i](1, 1), 100 * c, 1e-6 * c) << "node " << i;
    EXPECT_NEAR(r.M[i](0, 1), 0.0, 1e-6 * c) << "node " << i;
  }
  EXPECT_NEAR(r.complexity, N, 1e-6 * N);
}

TEST(LpMetric, NormsDistributeTheDensityAsPredicted) {
  // u = e^{2x} + e^{2y}: det|H| = 16 e^{2x+2y}, and √det M ∝ det|H|^{p/(2p+2)}, so between
  // (0.8,0.8) and (0.2,0.2) the density ratio is e^{2.4 p/(2p+2)}: e^0.6, e^0.8, e^1.2.
  const FeMesh m = fe::quad_grid(20, 20);
  const MeshGraph g = build_graph(m);
  const auto H = recover_hessian(
      m, g, sample(m, [](const Vec3& x) { return std::exp(2 * x.x()) + std::exp(2 * x.y()); }), 0);
  const std::size_t lo = 4 * 21 + 4, hi = 16 * 21 + 16;
  for (const auto& [p, expo] :
       {std::pair{1.0, 0.6}, std::pair{2.0, 0.8}, std::pair{std::numeric_limits<double>::infinity(), 1.2}}) {
    const auto r = lp_metric(m, g, H, {.target_complexity = 1000, .p = p});
    const double ratio =
        std::sqrt(r.M[hi].topLeftCorner<2, 2>().determinant() / r.M[lo].topLeftCorner<2, 2>().determinant());
    EXPECT_NEAR(ratio, std::exp(expo), 0.01 * std::exp(expo)) << "p " << p;
  }
}

TEST(LpMetric, BoundsAndAnisotropyAreEnforced) {
  const FeMesh m = test::random_mixed_mesh(16, 16, 9);
  const MeshGraph g = build_graph(m);
  const auto H = recover_hessian(m, g, sample(m, fe::tanh_problem(0.01).u), 0);
  const MetricOptions opt{
      .target_complexity = 2000, .p = 2, .h_min = 0.005, .h_max = 0.1, .max_anisotropy = 8};
  const MetricResult r = lp_metric(m, g, H, opt);
  EXPECT_GT(r.n_clipped_h_max + r.n_clipped_h_min, 0);
  EXPECT_GT(r.n_clipped_aniso, 0);
  EXPECT_NEAR(r.complexity, 2000, 0.05 * 2000);
  for (std::size_t i = 0; i < r.M.size(); ++i) {
    const Vec2 lam = tangent_eigs(g, i, r.M[i]);
    EXPECT_GE(lam[0], (1 - 1e-9) / (0.1 * 0.1)) << "node " << i;
    EXPECT_LE(lam[1], (1 + 1e-9) / (0.005 * 0.005)) << "node " << i;
    EXPECT_LE(lam[1] / lam[0], 64 * (1 + 1e-9)) << "node " << i;
    // normal direction: the coarsest size, so it never constrains
    EXPECT_NEAR(g.frame[i].n.dot(r.M[i] * g.frame[i].n), 1.0 / (0.1 * 0.1), 1e-9 / 0.01) << "node " << i;
  }
}

TEST(LpMetric, UnreachableComplexityWarns) {
  const FeMesh m = fe::quad_grid(10, 10);
  const auto H = recover_hessian(m, sample(m, [](const Vec3& x) { return x.x() * x.x(); }), 0);
  const MetricResult r = lp_metric(m, H, {.target_complexity = 1e6, .h_min = 0.1, .h_max = 1.0});
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("not reachable"), std::string::npos) << r.warnings[0];
  EXPECT_NEAR(r.complexity, 100.0, 1e-6);  // every size at h_min: 1 / 0.1² on the unit square
}

TEST(LpMetric, LinearFieldGivesCoarsestMetric) {
  const FeMesh m = fe::tri_grid(6, 6);
  const auto H = recover_hessian(m, sample(m, [](const Vec3& x) { return 2 * x.x() - x.y(); }), 0);
  const MetricResult r = lp_metric(m, H, {.target_complexity = 100, .h_max = 0.5});
  ASSERT_EQ(r.warnings.size(), 1u);
  for (const Mat3& M : r.M) EXPECT_LT((M - 4.0 * Mat3::Identity()).norm(), 1e-12);
}

TEST(LpMetric, SurfaceComplexityIsMeasuredInTheTangentPlane) {
  // Cylinder r = 1, quarter turn, height 1: area π/2. An isotropic tangent metric I/h² has
  // complexity ≈ area/h², whatever the normal component.
  const FeMesh m = test::cylinder_grid(24, 8, 1.0, M_PI / 2, 1.0);
  const MeshGraph g = build_graph(m);
  std::vector<Mat3> M(m.n_nodes());
  for (std::size_t i = 0; i < M.size(); ++i) {
    const Vec3& n = g.frame[i].n;
    M[i] = 100.0 * (Mat3::Identity() - n * n.transpose()) + 7.0 * n * n.transpose();
  }
  EXPECT_NEAR(complexity(m, g, M), 100.0 * M_PI / 2, 0.01 * 100 * M_PI / 2);  // facets vs arc
}

TEST(Intersection, DominatesBothFieldsMetrics) {
  const FeMesh m = test::random_mixed_mesh(14, 12, 4);
  const MeshGraph g = build_graph(m);
  const auto Ha = recover_hessian(m, g, sample(m, fe::tanh_problem(0.05).u, "a"), 0);
  const auto Hb = recover_hessian(m, g,
                                  sample(
                                      m, [](const Vec3& x) { return std::tanh((x.x() - x.y()) / 0.1); }, "b"),
                                  0);
  const MetricOptions opt{.target_complexity = 800, .h_min = 1e-3, .h_max = 0.3};
  const auto A = lp_metric(m, g, Ha, opt).M;
  const auto B = lp_metric(m, g, Hb, opt).M;
  const auto C = intersect(A, B);
  double strict = 0.0;
  for (std::size_t i = 0; i < C.size(); ++i) {
    EXPECT_GE(dominance(C[i], A[i]), 1 - 1e-9) << "node " << i;
    EXPECT_GE(dominance(C[i], B[i]), 1 - 1e-9) << "node " << i;
    strict = std::max(strict, (C[i] - A[i]).norm() / A[i].norm());
  }
  EXPECT_GT(strict, 0.1);  // the second field does add refinement
  EXPECT_GT(complexity(m, g, C), 800.0);
  const auto Cn = scale_to_complexity(m, g, C, opt);
  EXPECT_NEAR(Cn.complexity, 800.0, 0.05 * 800);
}

TEST(ZzIndicator, IsotropicMetricWithTargetComplexity) {
  const auto prob = fe::tanh_problem(0.05);
  std::vector<double> eta;
  for (const int n : {10, 20, 40}) {
    const FeMesh m = test::random_mixed_mesh(n, n, 12, 0.2);
    const MeshGraph g = build_graph(m);
    const ZzResult r =
        zz_indicator(m, g, sample(m, prob.u), 0, {.target_complexity = 500, .h_min = 1e-3, .h_max = 0.5});
    eta.push_back(r.eta_global);
    EXPECT_NEAR(r.metric.complexity, 500, 0.05 * 500);
    for (std::size_t i = 0; i < r.metric.M.size(); ++i) {
      const Vec2 lam = tangent_eigs(g, i, r.metric.M[i]);
      EXPECT_NEAR(lam[0], lam[1], 1e-9 * lam[1]) << "node " << i;
    }
    // the layer (x + y = 1) gets the smallest sizes
    std::size_t finest = 0;
    for (std::size_t i = 1; i < m.n_nodes(); ++i)
      if (r.metric.M[i].trace() > r.metric.M[finest].trace()) finest = i;
    EXPECT_LT(std::abs(m.nodes[finest].x() + m.nodes[finest].y() - 1.0), 0.15);
  }
  EXPECT_GT(eta[0], eta[1]);
  EXPECT_GT(eta[1], eta[2]);
}

TEST(ZzIndicator, VanishesForLinearFields) {
  const FeMesh m = test::random_mixed_mesh(6, 6, 2);
  const ZzResult r =
      zz_indicator(m, build_graph(m), sample(m, [](const Vec3& x) { return 3 * x.x() + x.y(); }), 0, {});
  EXPECT_LT(r.eta_global, 1e-12);
}

}  // namespace
}  // namespace aniquad::adapt
