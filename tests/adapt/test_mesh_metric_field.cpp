#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "adapt/mesh_graph.hpp"
#include "adapt/mesh_metric_field.hpp"
#include "fe_bridge/solver/grid.hpp"
#include "mesher/core/metric.hpp"
#include "tests/support/random_mesh.hpp"

namespace aniquad::adapt {
namespace {

std::vector<Mat3> random_metrics(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> h(0.01, 0.5);
  std::vector<Mat3> M;
  for (std::size_t i = 0; i < n; ++i)
    M.push_back(metric::from_sizes(test::random_rotation(seed * 1000 + static_cast<std::uint32_t>(i)),
                                   Vec3(h(rng), h(rng), h(rng))));
  return M;
}

// The point of cell c at reference weights w, and the node metrics of c.
Vec3 point_at(const FeMesh& m, std::size_t c, const std::array<double, 4>& w) {
  Vec3 x = Vec3::Zero();
  for (int k = 0; k < m.cell_size(c); ++k)
    x += w[static_cast<std::size_t>(k)] * m.nodes[static_cast<std::size_t>(cell_node(m, c, k))];
  return x;
}

TEST(MeshMetricField, ReturnsTheStoredMetricAtNodes) {
  const FeMesh m = test::random_mixed_mesh(12, 10, 3);
  const auto M = random_metrics(m.n_nodes(), 3);
  const MeshMetricField field(m, M, "test");
  for (std::size_t i = 0; i < m.n_nodes(); ++i) EXPECT_EQ(field.at(m.nodes[i]), M[i]) << "node " << i;
  EXPECT_NE(field.describe().find("'test'"), std::string::npos);
}

TEST(MeshMetricField, InterpolatesLogEuclideanInsideCells) {
  const FeMesh m = test::random_mixed_mesh(9, 11, 4);
  const auto M = random_metrics(m.n_nodes(), 4);
  const MeshMetricField field(m, M);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(0.05, 0.95);
  for (std::size_t c = 0; c < m.n_cells(); ++c) {
    std::array<double, 4> w{};
    const int s = m.cell_size(c);
    if (s == 3) {
      double a = U(rng), b = U(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      w = {1 - a - b, a, b, 0};
    } else {
      const double a = 2 * U(rng) - 1, b = 2 * U(rng) - 1;  // bilinear weights: the map's own
      w = {(1 - a) * (1 - b) / 4, (1 + a) * (1 - b) / 4, (1 + a) * (1 + b) / 4, (1 - a) * (1 + b) / 4};
    }
    const Vec3 x = point_at(m, c, w);
    const auto loc = field.locate(x);
    ASSERT_EQ(loc.cell, static_cast<int>(c)) << "cell " << c;
    EXPECT_TRUE(loc.inside);
    std::vector<Mat3> Ms;
    for (int k = 0; k < s; ++k) {
      Ms.push_back(M[static_cast<std::size_t>(cell_node(m, c, k))]);
      EXPECT_NEAR(loc.w[static_cast<std::size_t>(k)], w[static_cast<std::size_t>(k)], 1e-10) << "cell " << c;
    }
    const Mat3 expect =
        metric::interpolate(Ms, std::span<const double>(w.data(), static_cast<std::size_t>(s)));
    EXPECT_LT((field.at(x) - expect).norm(), 1e-9 * expect.norm()) << "cell " << c;
  }
}

TEST(MeshMetricField, OutsideTakesTheNearestCell) {
  const FeMesh m = fe::quad_grid(5, 5);
  const auto M = random_metrics(m.n_nodes(), 5);
  const MeshMetricField field(m, M);
  const auto loc = field.locate(Vec3(1.5, 0.37, 0.0));
  EXPECT_FALSE(loc.inside);
  EXPECT_NEAR(loc.distance, 0.5, 1e-12);
  EXPECT_LT((field.at(Vec3(1.5, 0.37, 0.0)) - field.at(Vec3(1.0, 0.37, 0.0))).norm(),
            1e-9 * field.at(Vec3(1, 0.37, 0)).norm());
  // beyond a corner: the corner node's metric, exactly
  EXPECT_EQ(field.at(Vec3(-0.3, -0.2, 0.0)), M[0]);
  // off the plane: the projection's metric
  EXPECT_LT((field.at(Vec3(0.33, 0.61, 0.2)) - field.at(Vec3(0.33, 0.61, 0.0))).norm(),
            1e-9 * field.at(Vec3(0.33, 0.61, 0)).norm());
}

// A prior of long thin quads on the strip [0, 1] × [0, 0.01] (up to 12,500:1), each line of
// interior nodes shifted along x by its own amount: the nodes nearest a point are mostly other
// rows' (straight across, 1e-5 apart), not its cell's corners (up to 0.06 along the row).
FeMesh stretched_sheared_grid(int nx, int ny) {
  FeMesh m;
  const double L = 1.0 / nx, H = 0.01 / ny;
  for (int j = 0; j <= ny; ++j) {
    const double shift = (0.05 + 0.9 * std::fmod(0.6180339887 * j, 1.0)) * L;
    m.nodes.emplace_back(0.0, j * H, 0.0);
    for (int i = 0; i < nx; ++i) m.nodes.emplace_back(i * L + shift, j * H, 0.0);
    m.nodes.emplace_back(1.0, j * H, 0.0);
  }
  const auto id = [&](int i, int j) { return static_cast<std::int64_t>(j * (nx + 2) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i <= nx; ++i) m.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return m;
}

TEST(MeshMetricField, EveryPointInAStretchedPriorGetsItsOwnCell) {
  const FeMesh m = stretched_sheared_grid(8, 1000);
  const MeshMetricField field(m, std::vector<Mat3>(m.n_nodes(), Mat3::Identity()));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-0.95, 0.95);
  std::size_t wrong = 0;
  for (std::size_t c = 0; c < m.n_cells(); ++c)
    for (int t = 0; t < 3; ++t) {
      const double a = U(rng), b = U(rng);
      const std::array<double, 4> w{(1 - a) * (1 - b) / 4, (1 + a) * (1 - b) / 4, (1 + a) * (1 + b) / 4,
                                    (1 - a) * (1 + b) / 4};
      const auto loc = field.locate(point_at(m, c, w));
      if (loc.cell != static_cast<int>(c) || !loc.inside)
        ++wrong;
      else
        for (int k = 0; k < 4; ++k)
          EXPECT_NEAR(loc.w[static_cast<std::size_t>(k)], w[static_cast<std::size_t>(k)], 1e-8);
    }
  EXPECT_EQ(wrong, 0U) << "of " << 3 * m.n_cells() << " points";
  // beyond the strip's end and side: the closest point of the mesh, from outside
  const auto out = field.locate(Vec3(1.2, 0.005, 0.0));
  EXPECT_FALSE(out.inside);
  EXPECT_NEAR(out.distance, 0.2, 1e-12);
  EXPECT_NEAR(field.locate(Vec3(0.5, 0.03, 0.0)).distance, 0.02, 1e-12);
}

TEST(MeshMetricField, ConcurrentQueriesAgreeWithSequentialOnes) {
  const FeMesh m = test::random_mixed_mesh(20, 20, 6);
  const MeshMetricField field(m, random_metrics(m.n_nodes(), 6));
  std::vector<Vec3> pts;
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> U(-0.1, 1.1);
  for (int i = 0; i < 1000; ++i) pts.emplace_back(U(rng), U(rng), 0.0);
  std::vector<Mat3> seq;
  for (const Vec3& x : pts) seq.push_back(field.at(x));
  std::vector<std::vector<Mat3>> par(4, std::vector<Mat3>(pts.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (std::size_t i = 0; i < pts.size(); ++i) par[static_cast<std::size_t>(t)][i] = field.at(pts[i]);
    });
  for (auto& th : threads) th.join();
  for (const auto& r : par) EXPECT_EQ(r, seq);
}

TEST(MeshMetricField, WorksOnSurfaces) {
  const FeMesh m = test::cylinder_grid(16, 6, 1.0, 2.0, 1.0);
  const auto M = random_metrics(m.n_nodes(), 7);
  const MeshMetricField field(m, M);
  for (std::size_t i = 0; i < m.n_nodes(); ++i) EXPECT_EQ(field.at(m.nodes[i]), M[i]) << "node " << i;
  // a point on the true cylinder (slightly off the facets) falls in the facet below it
  const double th = 2.0 * 5.5 / 16, z = 3.5 / 6;
  const auto loc = field.locate(Vec3(std::cos(th), std::sin(th), z));
  EXPECT_TRUE(loc.inside);
  EXPECT_EQ(loc.cell, 3 * 16 + 5);
}

}  // namespace
}  // namespace aniquad::adapt
