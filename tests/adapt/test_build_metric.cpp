#include <gtest/gtest.h>

#include "adapt/adapt.hpp"
#include "adapt/adapt_error.hpp"
#include "fe_bridge/solver/grid.hpp"
#include "fe_bridge/solver/poisson.hpp"
#include "fe_bridge/solver/test_problems.hpp"
#include "tests/support/random_mesh.hpp"

namespace aniquad::adapt {
namespace {

/// The Poisson solution (Q1) of the tanh layer of width delta on the grid m.
NodalField layer_solution(const FeMesh& m, double delta) {
  const auto prob = fe::tanh_problem(delta);
  return {"u", 1, fe::solve_poisson(m, prob.f, prob.u).u};
}

TEST(BuildMetric, FromAPoissonSolutionToAGradedMetricField) {
  // The first half of the adaptive loop: solve on a uniform grid, build the metric.
  const FeMesh m = fe::quad_grid(32, 32);
  const NodalField u = layer_solution(m, 0.05);
  AdaptOptions opt;
  opt.metric = {.target_complexity = 1500, .h_min = 1e-3, .h_max = 0.25};
  const AdaptResult r = build_metric(m, {&u, 1}, opt);
  EXPECT_TRUE(r.warnings.empty());
  // N counts the graded metric: the Lp target was lowered until gradation gives N back.
  EXPECT_NEAR(r.complexity, 1500, 0.005 * 1500 + 1e-9);
  EXPECT_GT(r.calibration_steps, 0);
  EXPECT_LT(r.complexity_before_gradation, 0.98 * r.complexity);
  EXPECT_TRUE(r.gradation.converged);
  const MeshGraph g = build_graph(m);
  for (const auto& [a, b] : g.edges) {
    const auto p = static_cast<std::size_t>(a), q = static_cast<std::size_t>(b);
    EXPECT_GE(gradation_ratio(m.nodes[p], m.nodes[q], r.M[p], r.M[q], 1.3), 1 - 1e-6);
  }
  ASSERT_TRUE(r.field);
  EXPECT_EQ(r.field->at(m.nodes[100]), r.M[100]);
  // on the layer the metric is stretched along x + y = 1: the small size is across it
  const Mat3 M = r.field->at(Vec3(0.5, 0.5, 0.0));
  const Vec3 across = Vec3(1, 1, 0).normalized(), along = Vec3(1, -1, 0).normalized();
  EXPECT_GT(across.dot(M * across), 4.0 * along.dot(M * along));
}

TEST(BuildMetric, CountingBeforeGradationIsTheLpComplexity) {
  const FeMesh m = fe::quad_grid(32, 32);
  const NodalField u = layer_solution(m, 0.02);
  AdaptOptions opt;
  opt.metric = {.target_complexity = 1200, .h_min = 1e-3, .h_max = 0.25};
  opt.count_after_gradation = false;
  const AdaptResult before = build_metric(m, {&u, 1}, opt);
  EXPECT_NEAR(before.complexity_before_gradation, 1200, 0.005 * 1200);
  EXPECT_GT(before.complexity, 1.05 * 1200);  // a thin layer: gradation adds much
  EXPECT_EQ(before.calibration_steps, 0);
  opt.count_after_gradation = true;
  const AdaptResult after = build_metric(m, {&u, 1}, opt);
  EXPECT_NEAR(after.complexity, 1200, 0.005 * 1200);
  EXPECT_LT(after.complexity_before_gradation, before.complexity_before_gradation);
  // Deterministic: the same call, the same metric.
  const AdaptResult again = build_metric(m, {&u, 1}, opt);
  ASSERT_EQ(again.M.size(), after.M.size());
  for (std::size_t i = 0; i < after.M.size(); ++i) ASSERT_EQ(again.M[i], after.M[i]) << "node " << i;
  // Without gradation there is nothing to count after.
  opt.gradation_on = false;
  const AdaptResult flat = build_metric(m, {&u, 1}, opt);
  EXPECT_NEAR(flat.complexity, 1200, 0.005 * 1200);
  EXPECT_EQ(flat.calibration_steps, 0);
}

TEST(BuildMetric, SeveralFieldsAreIntersectedAndRenormalised) {
  const FeMesh m = test::random_mixed_mesh(20, 20, 3);
  NodalField v{"v", 2, {}};
  for (const Vec3& x : m.nodes)
    v.values.insert(v.values.end(), {std::tanh((x.x() - 0.5) / 0.05), std::tanh((x.y() - 0.5) / 0.05)});
  AdaptOptions opt;
  opt.metric = {.target_complexity = 800, .h_min = 1e-3, .h_max = 0.3};
  opt.gradation_on = false;
  const AdaptResult r = build_metric(m, {&v, 1}, opt);
  EXPECT_NEAR(r.complexity, 800, 0.05 * 800);
  EXPECT_EQ(r.gradation.sweeps, 0);
  // both layers refined across (near, not at, their inflection lines x = 0.5 and y = 0.5)
  const Mat3 Mx = r.field->at(Vec3(0.533, 0.2, 0)), My = r.field->at(Vec3(0.2, 0.533, 0));
  EXPECT_GT(Mx(0, 0), 4 * Mx(1, 1));
  EXPECT_GT(My(1, 1), 4 * My(0, 0));
  opt.estimator = Estimator::Zz;
  const AdaptResult zz = build_metric(m, {&v, 1}, opt);
  EXPECT_NEAR(zz.complexity_before_gradation, 800, 0.05 * 800);
}

TEST(BuildMetric, NoFieldsIsAnError) {
  const FeMesh m = fe::quad_grid(3, 3);
  try {
    (void)build_metric(m, {});
    FAIL() << "no exception";
  } catch (const AdaptError& e) {
    EXPECT_STREQ(e.what(), "build_metric: no fields");
  }
}

}  // namespace
}  // namespace aniquad::adapt
