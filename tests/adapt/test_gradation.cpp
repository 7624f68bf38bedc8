#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "adapt/gradation.hpp"
#include "adapt/hessian.hpp"
#include "adapt/metric_build.hpp"
#include "fe_bridge/solver/test_problems.hpp"
#include "mesher/core/metric.hpp"
#include "tests/support/random_mesh.hpp"

namespace aniquad::adapt {
namespace {

double min_edge_ratio(const FeMesh& m, const MeshGraph& g, const std::vector<Mat3>& M, double beta) {
  double worst = INFINITY;
  for (const auto& [a, b] : g.edges) {
    const auto p = static_cast<std::size_t>(a), q = static_cast<std::size_t>(b);
    worst = std::min(worst, gradation_ratio(m.nodes[p], m.nodes[q], M[p], M[q], beta));
    worst = std::min(worst, gradation_ratio(m.nodes[q], m.nodes[p], M[q], M[p], beta));
  }
  return worst;
}

std::vector<Mat3> layer_metric(const FeMesh& m, const MeshGraph& g, double delta) {
  NodalField u{"u", 1, {}};
  for (const Vec3& x : m.nodes) u.values.push_back(fe::tanh_problem(delta).u(x));
  return lp_metric(m, g, recover_hessian(m, g, u, 0),
                   {.target_complexity = 2000, .h_min = 1e-4, .h_max = 0.5})
      .M;
}

// The plain algorithm gradate() must equal: Gauss–Seidel sweeps over every edge, forward
// and backward, until none changes (gradate skips the edges whose metrics did not change).
int reference_gradation(const FeMesh& m, const MeshGraph& g, std::vector<Mat3>& M, double beta) {
  auto push = [&](std::size_t p, std::size_t q) {
    if (gradation_ratio(m.nodes[p], m.nodes[q], M[p], M[q], beta) >= 1.0 - 1e-6) return false;
    const Vec3 d = m.nodes[q] - m.nodes[p];
    const double eta = 1.0 / (1.0 + std::sqrt(d.dot(M[p] * d)) * std::log(beta));
    M[q] = metric::intersect(M[q], eta * eta * M[p]);
    return true;
  };
  for (int sweep = 1;; ++sweep) {
    int changed = 0;
    for (std::size_t k = 0; k < g.edges.size(); ++k) {
      const auto& [a, b] = g.edges[sweep % 2 == 1 ? k : g.edges.size() - 1 - k];
      changed += push(static_cast<std::size_t>(a), static_cast<std::size_t>(b));
      changed += push(static_cast<std::size_t>(b), static_cast<std::size_t>(a));
    }
    if (changed == 0) return sweep;
  }
}

TEST(Gradation, SkippingUnchangedEdgesGivesThePlainAlgorithmsMetric) {
  for (std::uint32_t seed = 1; seed <= 2; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FeMesh m = test::random_mixed_mesh(20, 20, seed);
    const MeshGraph g = build_graph(m);
    // A layer, and random anisotropic sizes over four decades (many edges change both ends).
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::vector<Mat3> noisy(m.n_nodes());
    for (Mat3& Mi : noisy) {
      const double t = M_PI * U(rng), h1 = std::pow(10.0, -3.0 + 2.0 * U(rng)),
                   h2 = std::pow(10.0, -3.0 + 2.0 * U(rng));
      const Vec3 e1(std::cos(t), std::sin(t), 0.0), e2(-std::sin(t), std::cos(t), 0.0);
      Mi = e1 * e1.transpose() / (h1 * h1) + e2 * e2.transpose() / (h2 * h2) +
           Vec3::UnitZ() * Vec3::UnitZ().transpose();
    }
    for (const auto& [metric0, beta] : {std::pair{layer_metric(m, g, 0.01), 1.3}, {noisy, 1.05}}) {
      std::vector<Mat3> fast = metric0, plain = metric0;
      const GradationResult r = gradate(m, g, fast, {.beta = beta});
      const int sweeps = reference_gradation(m, g, plain, beta);
      EXPECT_TRUE(r.converged);
      EXPECT_EQ(r.sweeps, sweeps);
      for (std::size_t i = 0; i < fast.size(); ++i)
        ASSERT_LE((fast[i] - plain[i]).norm(), 1e-9 * plain[i].norm()) << "node " << i << ", beta " << beta;
    }
  }
}

TEST(Gradation, BoundHoldsAlongEveryEdge) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FeMesh m = test::random_mixed_mesh(25, 25, seed);
    const MeshGraph g = build_graph(m);
    std::vector<Mat3> M = layer_metric(m, g, 0.01);
    const std::vector<Mat3> before = M;
    ASSERT_LT(min_edge_ratio(m, g, M, 1.3), 0.5);  // the raw metric does violate it
    const GradationResult r = gradate(m, g, M, {.beta = 1.3});
    EXPECT_TRUE(r.converged);
    EXPECT_GT(r.n_updates, 0);
    EXPECT_GE(min_edge_ratio(m, g, M, 1.3), 1.0 - 1e-6);
    for (std::size_t i = 0; i < M.size(); ++i) {  // sizes only shrink: M ⪰ M_before
      Eigen::GeneralizedSelfAdjointEigenSolver<Mat3> es(M[i], before[i], Eigen::EigenvaluesOnly);
      EXPECT_GE(es.eigenvalues()[0], 1 - 1e-9) << "node " << i;
    }
    std::cout << "seed " << seed << ": " << r.sweeps << " sweeps, " << r.n_updates << " updates, complexity "
              << complexity(m, g, before) << " -> " << complexity(m, g, M) << "\n";
  }
}

TEST(Gradation, KeepsAnisotropyWhereItCan) {
  // A constant anisotropic metric already satisfies any gradation: untouched.
  const FeMesh m = test::random_mixed_mesh(10, 10, 5);
  const MeshGraph g = build_graph(m);
  // in-plane sizes 0.01 and 0.05 at 23°: sizes grow ~ h₀ + d ln β, so a spot of 0.002
  // reaches 0.05 within d ≈ 0.2 and cannot change anything beyond.
  const Mat3 A =
      metric::from_sizes(Eigen::AngleAxisd(0.4, Vec3::UnitZ()).toRotationMatrix(), Vec3(0.01, 0.05, 1.0));
  std::vector<Mat3> M(m.n_nodes(), A);
  const GradationResult r = gradate(m, g, M, {.beta = 1.1});
  EXPECT_EQ(r.n_updates, 0);
  EXPECT_EQ(r.sweeps, 1);
  for (const Mat3& Mi : M) EXPECT_EQ(Mi, A);
  // One finer isotropic spot in that anisotropic field: the gradation shrinks the metrics
  // around it only; far from it (in metric length) the anisotropic tensors stay untouched.
  const std::size_t spot = 5 * 11 + 5;
  M.assign(m.n_nodes(), A);
  M[spot] = metric::isotropic(0.002);
  const GradationResult r2 = gradate(m, g, M, {.beta = 1.3});
  EXPECT_TRUE(r2.converged);
  int changed = 0, far_changed = 0;
  double far_change = 0.0;
  for (std::size_t i = 0; i < M.size(); ++i) {
    if (i == spot) continue;
    // (simultaneous reduction is not the minimal intersection: far nodes see ≤ 0.5% drift)
    const bool is_changed = (M[i] - A).norm() > 1e-2 * A.norm();
    changed += is_changed;
    if ((m.nodes[i] - m.nodes[spot]).norm() > 0.3) {
      far_changed += is_changed;
      far_change = std::max(far_change, (M[i] - A).norm() / A.norm());
    }
  }
  EXPECT_GT(changed, 4);
  EXPECT_EQ(far_changed, 0) << "largest relative change far from the spot " << far_change;
  EXPECT_EQ(M[spot], metric::isotropic(0.002));
}

TEST(Gradation, SmallerBetaGivesMoreRefinement) {
  const FeMesh m = test::random_mixed_mesh(20, 20, 8);
  const MeshGraph g = build_graph(m);
  const std::vector<Mat3> raw = layer_metric(m, g, 0.02);
  double last = complexity(m, g, raw);
  for (const double beta : {2.0, 1.5, 1.2}) {
    std::vector<Mat3> M = raw;
    gradate(m, g, M, {.beta = beta});
    const double c = complexity(m, g, M);
    EXPECT_GT(c, last) << "beta " << beta;
    last = c;
  }
}

}  // namespace
}  // namespace aniquad::adapt
