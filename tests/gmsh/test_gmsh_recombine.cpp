#include <gmsh.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "mesher/gmsh/gmsh_recombine.hpp"
#include "mesher/gmsh/session.hpp"
#include "mesher/gmsh/triangulate_uv.hpp"

namespace aniquad {
namespace {

std::vector<Vec2> square(int n) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) p.emplace_back(static_cast<double>(i) / n, 0.0);
  for (int i = 0; i < n; ++i) p.emplace_back(1.0, static_cast<double>(i) / n);
  for (int i = 0; i < n; ++i) p.emplace_back(1.0 - static_cast<double>(i) / n, 1.0);
  for (int i = 0; i < n; ++i) p.emplace_back(0.0, 1.0 - static_cast<double>(i) / n);
  return p;
}

template <std::size_t N>
double area(const std::vector<Vec2>& p, const std::array<int, N>& c) {
  double a = 0.0;
  for (std::size_t j = 0; j < N; ++j) {
    const Vec2& u = p[static_cast<std::size_t>(c[j])];
    const Vec2& v = p[static_cast<std::size_t>(c[(j + 1) % N])];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

class GmshRecombine : public ::testing::TestWithParam<int> {};

TEST_P(GmshRecombine, ValidQuadsSameDomain) {
  GmshSession session;
  const int algorithm = GetParam();
  const UvTriangulation bg = triangulate_uv({square(20)}, [](const Vec2& p) { return 0.03 + 0.05 * p.x(); });
  const GmshRecombineResult r = gmsh_recombine(bg.points, bg.triangles, algorithm);
  EXPECT_EQ(r.algorithm, algorithm);
  EXPECT_GE(r.seconds, 0.0);
  ASSERT_GE(r.points.size(), bg.points.size());
  for (int i = 0; i < bg.n_boundary; ++i)  // the boundary stays where it was
    EXPECT_LT((r.points[static_cast<std::size_t>(i)] - bg.points[static_cast<std::size_t>(i)]).norm(), 1e-12)
        << "node " << i;
  double total = 0.0;
  for (const auto& q : r.quads) {
    const double a = area(r.points, q);
    EXPECT_GT(a, 0.0) << "inverted quad";
    total += a;
  }
  for (const auto& t : r.triangles) total += area(r.points, t);
  EXPECT_NEAR(total, 1.0, 1e-9);
  // Conformity: every directed edge at most once, interior edges twice (once each way).
  std::map<std::pair<int, int>, int> use;
  auto add = [&](const auto& c) {
    for (std::size_t j = 0; j < c.size(); ++j) ++use[{c[j], c[(j + 1) % c.size()]}];
  };
  for (const auto& q : r.quads) add(q);
  for (const auto& t : r.triangles) add(t);
  int n_boundary_edges = 0;
  for (const auto& [e, n] : use) {
    EXPECT_EQ(n, 1);
    n_boundary_edges += use.count({e.second, e.first}) == 0;
  }
  EXPECT_EQ(n_boundary_edges, bg.n_boundary * (algorithm >= 2 ? 2 : 1));
  if (algorithm >= 2) {
    EXPECT_TRUE(r.triangles.empty()) << r.triangles.size() << " triangles left by a full-quad variant";
  } else {
    EXPECT_EQ(r.points.size(), bg.points.size());  // no node added
    EXPECT_GT(r.quads.size(), bg.triangles.size() / 2 * 8 / 10) << "most triangles pair up";
  }
  RecordProperty("NT", static_cast<int>(bg.triangles.size()));
  RecordProperty("NQ", static_cast<int>(r.quads.size()));
  RecordProperty("NT_left", static_cast<int>(r.triangles.size()));
}

INSTANTIATE_TEST_SUITE_P(Algorithms, GmshRecombine, ::testing::Values(0, 1, 2, 3));

// Mesh.RecombineOptimizeTopology: 0 turns Gmsh's clean-up off for the call only; a clockwise
// input comes back counter-clockwise as a whole.
TEST(GmshRecombine, TopologyPassesAreScopedAndOrientationIsGlobal) {
  GmshSession session;
  double before = -1.0;
  gmsh::option::getNumber("Mesh.RecombineOptimizeTopology", before);
  UvTriangulation bg = triangulate_uv({square(16)}, [](const Vec2& p) { return 0.04 + 0.04 * p.y(); });
  const GmshRecombineResult plain = gmsh_recombine(bg.points, bg.triangles, 1, 0);
  double after = -1.0;
  gmsh::option::getNumber("Mesh.RecombineOptimizeTopology", after);
  EXPECT_EQ(after, before);
  EXPECT_FALSE(plain.quads.empty());
  for (auto& t : bg.triangles) std::swap(t[1], t[2]);  // the same triangles, clockwise
  const GmshRecombineResult flipped = gmsh_recombine(bg.points, bg.triangles, 3);
  ASSERT_FALSE(flipped.quads.empty());
  for (const auto& q : flipped.quads) EXPECT_GT(area(flipped.points, q), 0.0);
}

TEST(GmshRecombineErrors, BadAlgorithm) {
  GmshSession session;
  EXPECT_THROW((void)gmsh_recombine({{0, 0}, {1, 0}, {0, 1}}, {{0, 1, 2}}, 4), std::invalid_argument);
  EXPECT_THROW((void)gmsh_recombine({{0, 0}, {1, 0}, {0, 1}}, {{0, 1, 3}}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace aniquad
