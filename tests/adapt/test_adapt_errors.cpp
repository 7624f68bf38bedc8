#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "adapt/adapt_error.hpp"
#include "adapt/gradation.hpp"
#include "adapt/hessian.hpp"
#include "adapt/mesh_metric_field.hpp"
#include "adapt/metric_build.hpp"
#include "fe_bridge/solver/grid.hpp"

namespace aniquad::adapt {
namespace {

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const AdaptError& e) {
    return e.what();
  }
  return "(no AdaptError)";
}

NodalField ones(const FeMesh& m, const std::string& name = "u") {
  return {name, 1, std::vector<double>(m.n_nodes(), 1.0)};
}

TEST(AdaptErrors, FieldSizeMismatch) {
  const FeMesh m = fe::quad_grid(31, 31);  // 1024 nodes
  NodalField u = ones(m);
  u.values.resize(1021);
  EXPECT_EQ(message_of([&] { (void)recover_hessian(m, u, 0); }),
            "field 'u' has 1021 values, mesh has 1024 nodes");
  NodalField v{"v", 2, std::vector<double>(2047, 0.0)};
  EXPECT_EQ(message_of([&] { (void)recover_gradient(m, v, 1); }),
            "field 'v' has 2047 values, mesh has 1024 nodes x 2 components");
  EXPECT_EQ(message_of([&] { (void)recover_hessian(m, ones(m), 1); }),
            "field 'u' has 1 components, asked for component 1");
}

TEST(AdaptErrors, NonFiniteValueNamesTheNode) {
  const FeMesh m = fe::quad_grid(4, 4);
  NodalField u = ones(m);
  u.values[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message_of([&] { (void)recover_hessian(m, u, 0); }), "field 'u' is not finite at node 7 (nan)");
  u.values[7] = 1.0;
  u.values[3] = INFINITY;
  EXPECT_EQ(message_of([&] { (void)recover_hessian(m, u, 0); }), "field 'u' is not finite at node 3 (inf)");
  std::vector<Mat3> H(m.n_nodes(), Mat3::Identity());
  H[5](0, 0) = NAN;
  EXPECT_EQ(message_of([&] { (void)lp_metric(m, H, {}); }), "Hessian is not finite at node 5");
  FeMesh bad = m;
  bad.nodes[2].x() = NAN;
  EXPECT_EQ(message_of([&] { (void)build_graph(bad); }), "mesh: node 2 has a non-finite coordinate");
}

TEST(AdaptErrors, DegenerateCellIsNamed) {
  FeMesh m = fe::quad_grid(3, 3);
  m.add_cell({0, 1, 2});  // three collinear nodes on y = 0 (cell 9)
  EXPECT_EQ(message_of([&] { (void)build_graph(m); }), "mesh: cell 9 is degenerate (area 0)");
  FeMesh p = fe::quad_grid(2, 2);
  p.add_cell({0, 1, 99});
  EXPECT_EQ(message_of([&] { (void)build_graph(p); }), "mesh: cell 4 refers to node 99, mesh has 9 nodes");
  FeMesh q = fe::quad_grid(2, 2);
  q.add_cell({0, 1, 4, 3, 2});
  EXPECT_EQ(message_of([&] { (void)build_graph(q); }), "mesh: cell 4 has 5 nodes (triangles and quads only)");
}

TEST(AdaptErrors, ContradictoryOptions) {
  const FeMesh m = fe::quad_grid(4, 4);
  const std::vector<Mat3> H(m.n_nodes(), Mat3::Identity());
  EXPECT_EQ(message_of([&] { (void)lp_metric(m, H, {.h_min = 0.5, .h_max = 0.1}); }),
            "options: h_min 0.5 > h_max 0.1");
  EXPECT_EQ(message_of([&] { (void)lp_metric(m, H, {.target_complexity = 0}); }),
            "options: target complexity N = 0 must be > 0");
  EXPECT_EQ(message_of([&] { (void)lp_metric(m, H, {.target_complexity = -5}); }),
            "options: target complexity N = -5 must be > 0");
  EXPECT_EQ(message_of([&] { (void)lp_metric(m, H, {.p = 3}); }), "options: p = 3 is not 1, 2 or inf");
  EXPECT_EQ(message_of([&] { (void)lp_metric(m, H, {.max_anisotropy = 0.5}); }),
            "options: max_anisotropy 0.5 < 1");
  EXPECT_EQ(message_of([&] { (void)lp_metric(m, H, {.h_min = -1}); }),
            "options: h_min -1 must be >= 0 (0 = automatic)");
  std::vector<Mat3> M(m.n_nodes(), Mat3::Identity());
  EXPECT_EQ(message_of([&] { (void)gradate(m, build_graph(m), M, {.beta = 0.9}); }),
            "options: gradation 0.9 < 1");
  EXPECT_EQ(message_of([&] { (void)lp_metric(m, std::vector<Mat3>(3), {}); }),
            "Hessian has 3 values, mesh has 25 nodes");
  EXPECT_EQ(message_of([&] { (void)intersect(M, std::vector<Mat3>(3)); }),
            "intersect: metric fields have 25 and 3 nodes");
}

TEST(AdaptErrors, MeshMetricFieldInput) {
  const FeMesh m = fe::quad_grid(2, 2);
  EXPECT_EQ(message_of([&] { MeshMetricField f(m, std::vector<Mat3>(4, Mat3::Identity())); }),
            "metric has 4 values, mesh has 9 nodes");
  std::vector<Mat3> M(9, Mat3::Identity());
  M[7](2, 2) = -1.0;
  EXPECT_EQ(message_of([&] { MeshMetricField f(m, M); }), "metric is not SPD at node 7");
}

TEST(AdaptErrors, TooSmallMeshForAQuadraticFit) {
  FeMesh m;
  m.nodes = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  m.add_cell({0, 1, 2, 3});
  EXPECT_EQ(message_of([&] { (void)recover_hessian(m, ones(m), 0); }),
            "node 0: no well-posed quadratic patch within 6 rings (4 points)");
}

}  // namespace
}  // namespace aniquad::adapt
