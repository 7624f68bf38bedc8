#include <gmsh.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "mesher/gmsh/gmsh_error.hpp"
#include "mesher/gmsh/session.hpp"
#include "mesher/gmsh/triangulate_uv.hpp"

namespace aniquad {
namespace {

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

std::vector<Vec2> rectangle(double w, double h, int nx, int ny) {
  std::vector<Vec2> p;
  for (int i = 0; i < nx; ++i) p.emplace_back(w * i / nx, 0.0);
  for (int i = 0; i < ny; ++i) p.emplace_back(w, h * i / ny);
  for (int i = 0; i < nx; ++i) p.emplace_back(w - w * i / nx, h);
  for (int i = 0; i < ny; ++i) p.emplace_back(0.0, h - h * i / ny);
  return p;
}

std::vector<Vec2> circle_cw(const Vec2& c, double r, int n) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = -2.0 * std::numbers::pi * i / n;
    p.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  return p;
}

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

/// Checks the triangulation: boundary points kept bit for bit, every triangle CCW, its
/// boundary edges are exactly the input segments (so no extra boundary node, holes empty),
/// interior edges shared by exactly two triangles, and the area adds up.
void expect_valid(const UvTriangulation& t, const std::vector<std::vector<Vec2>>& loops) {
  std::size_t k = 0;
  std::map<std::pair<int, int>, int> segments;  // directed boundary segment -> 0
  for (const auto& loop : loops) {
    const int first = static_cast<int>(k);
    for (std::size_t i = 0; i < loop.size(); ++i, ++k) {
      ASSERT_EQ(t.points[k].x(), loop[i].x());
      ASSERT_EQ(t.points[k].y(), loop[i].y());
      const int next = i + 1 < loop.size() ? static_cast<int>(k) + 1 : first;
      segments[{static_cast<int>(k), next}] = 0;
    }
  }
  ASSERT_EQ(t.n_boundary, static_cast<int>(k));
  std::map<std::pair<int, int>, int> edge_use;
  double area = 0.0;
  for (const auto& tri : t.triangles) {
    const Vec2& a = t.points[static_cast<std::size_t>(tri[0])];
    const Vec2& b = t.points[static_cast<std::size_t>(tri[1])];
    const Vec2& c = t.points[static_cast<std::size_t>(tri[2])];
    const double a2 = cross(b - a, c - a);
    ASSERT_GT(a2, 0.0) << "triangle " << tri[0] << " " << tri[1] << " " << tri[2] << " is not CCW";
    area += 0.5 * a2;
    for (int j = 0; j < 3; ++j)
      ++edge_use[{tri[static_cast<std::size_t>(j)], tri[static_cast<std::size_t>((j + 1) % 3)]}];
  }
  double expected = 0.0;
  for (const auto& loop : loops) expected += polygon_area(loop);
  EXPECT_NEAR(area, expected, 1e-9 * std::abs(expected));
  for (const auto& [e, n] : edge_use) {
    ASSERT_EQ(n, 1) << "directed edge " << e.first << "->" << e.second << " used twice";
    const bool reverse = edge_use.count({e.second, e.first}) > 0;
    const bool on_boundary = segments.count(e) > 0;
    EXPECT_NE(reverse, on_boundary) << "edge " << e.first << "->" << e.second;
  }
  for (const auto& [s, unused] : segments)
    EXPECT_EQ(edge_use.count(s), 1u) << "segment " << s.first << "->" << s.second << " missing";
}

TEST(TriangulateUv, SquareUniformSize) {
  GmshSession session;
  const std::vector<std::vector<Vec2>> loops{rectangle(1.0, 1.0, 10, 10)};
  const UvTriangulation t = triangulate_uv(loops, [](const Vec2&) { return 0.1; });
  expect_valid(t, loops);
  EXPECT_EQ(t.algorithm, 6);
  EXPECT_GT(t.points.size(), 100u);
  EXPECT_LT(t.points.size(), 200u);
}

TEST(TriangulateUv, RectangleWithHoleStronglyGraded) {
  GmshSession session;
  const std::vector<std::vector<Vec2>> loops{rectangle(4.0, 2.0, 40, 20), circle_cw(Vec2(2.0, 1.0), 0.5, 48)};
  // 0.01 at the left edge, 0.3 at the right edge: a 30:1 gradation.
  const auto size = [](const Vec2& p) { return 0.01 + 0.29 * p.x() / 4.0; };
  const UvTriangulation t = triangulate_uv(loops, size);
  expect_valid(t, loops);
  for (std::size_t i = static_cast<std::size_t>(t.n_boundary); i < t.points.size(); ++i)
    EXPECT_GT((t.points[i] - Vec2(2.0, 1.0)).norm(), 0.5 - 1e-9) << "interior node in the hole";
  // Sizes follow the callback: edges near x = 0 are much shorter than near x = 4.
  double left = 0.0, right = 0.0;
  int n_left = 0, n_right = 0;
  for (const auto& tri : t.triangles)
    for (int j = 0; j < 3; ++j) {
      const Vec2& a = t.points[static_cast<std::size_t>(tri[static_cast<std::size_t>(j)])];
      const Vec2& b = t.points[static_cast<std::size_t>(tri[static_cast<std::size_t>((j + 1) % 3)])];
      const double x = 0.5 * (a.x() + b.x());
      if (x < 0.5) left += (a - b).norm(), ++n_left;
      if (x > 3.5) right += (a - b).norm(), ++n_right;
    }
  ASSERT_GT(n_left, 0);
  ASSERT_GT(n_right, 0);
  EXPECT_LT(left / n_left * 5.0, right / n_right);
}

TEST(TriangulateUv, CoarseBoundaryFineSizeFallsBackToDelaunay) {
  GmshSession session;
  // Boundary spacing 0.125, target size 0.025: Gmsh 4.8's Frontal-Delaunay stops after a few
  // hundred triangles; the result must still follow the size (about 2/(0.433 h²) ≈ 3700).
  const std::vector<std::vector<Vec2>> loops{rectangle(1.0, 1.0, 8, 8)};
  const UvTriangulation t = triangulate_uv(loops, [](const Vec2&) { return 0.025; });
  expect_valid(t, loops);
  EXPECT_GT(t.triangles.size(), 2500u);
  EXPECT_LT(t.triangles.size(), 6000u);
  RecordProperty("algorithm", t.algorithm);  // 5 with Gmsh 4.8.4: the fallback was needed
}

TEST(TriangulateUv, LeavesNoModelBehind) {
  GmshSession session;
  gmsh::model::add("user_model");
  std::vector<std::string> before;
  gmsh::model::list(before);
  (void)triangulate_uv({rectangle(1.0, 1.0, 4, 4)}, [](const Vec2&) { return 0.3; });
  std::vector<std::string> after;
  gmsh::model::list(after);
  EXPECT_EQ(before, after);
  std::string current;
  gmsh::model::getCurrent(current);
  EXPECT_EQ(current, "user_model");
  gmsh::model::remove();
}

TEST(TriangulateUv, RestoresOptions) {
  GmshSession session;
  gmsh::option::setNumber("Mesh.Algorithm", 5);
  (void)triangulate_uv({rectangle(1.0, 1.0, 4, 4)}, [](const Vec2&) { return 0.3; });
  double algo = 0;
  gmsh::option::getNumber("Mesh.Algorithm", algo);
  EXPECT_EQ(algo, 5.0);
}

TEST(TriangulateUv, RejectsBadInput) {
  GmshSession session;
  auto cw = rectangle(1.0, 1.0, 4, 4);
  std::reverse(cw.begin(), cw.end());
  try {
    (void)triangulate_uv({cw}, [](const Vec2&) { return 0.3; });
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("loop 0 (outer) must be counter-clockwise"), std::string::npos)
        << e.what();
  }
  try {
    (void)triangulate_uv({rectangle(1.0, 1.0, 4, 4)}, [](const Vec2& p) { return p.x() - 0.5; });
    FAIL() << "no throw";
  } catch (const GmshError& e) {
    EXPECT_NE(std::string(e.what()).find("size callback failed: size("), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aniquad
