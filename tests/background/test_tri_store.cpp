#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "mesher/background/initial_tri.hpp"
#include "mesher/background/tri_store.hpp"

namespace aniquad::bg {
namespace {

/// Adjacency reciprocity, shared vertex pairs across links, positive (u,v) orientation,
/// vtri pointing at a live triangle that uses the vertex.
void expect_consistent(const TriStore& s) {
  for (int t = 0; t < static_cast<int>(s.tv.size()); ++t) {
    if (s.tdead[t]) continue;
    const auto& v = s.tv[t];
    ASSERT_GT(orient(s.p[v[0]], s.p[v[1]], s.p[v[2]]), 0.0) << "triangle " << t;
    for (int k = 0; k < 3; ++k) {
      const int h = s.tn[t][k];
      if (h < 0) continue;
      ASSERT_FALSE(s.tdead[h / 3]) << "triangle " << t << " links to a dead one";
      ASSERT_EQ(s.tn[h / 3][h % 3], 3 * t + k) << "triangle " << t << " edge " << k;
      ASSERT_EQ(s.tv[h / 3][nx3(h % 3)], v[pv3(k)]);
      ASSERT_EQ(s.tv[h / 3][pv3(h % 3)], v[nx3(k)]);
    }
  }
  for (int v = 0; v < static_cast<int>(s.p.size()); ++v) {
    if (s.vdead[v]) continue;
    ASSERT_GE(s.vtri[v], 0) << "vertex " << v;
    ASSERT_FALSE(s.tdead[s.vtri[v]]) << "vertex " << v;
    ASSERT_GE(s.local(s.vtri[v], v), 0) << "vertex " << v;
  }
}

double total_area(const TriStore& s) {
  double a = 0;
  for (int t = 0; t < static_cast<int>(s.tv.size()); ++t)
    if (!s.tdead[t]) a += 0.5 * orient(s.p[s.tv[t][0]], s.p[s.tv[t][1]], s.p[s.tv[t][2]]);
  return a;
}

TEST(TriStore, RandomEditsKeepTheTriangulationValid) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    TriStore s;
    // A square with 8 nodes per side (the loop CCW), boundary only.
    std::vector<int> loop;
    const Vec2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int side = 0; side < 4; ++side)
      for (int k = 0; k < 8; ++k) {
        const Vec2 p = corners[side] + (corners[(side + 1) % 4] - corners[side]) * (k / 8.0);
        loop.push_back(
            s.add_vertex(p, Mat2::Identity() * 100.0, Vec3::Zero(), {NodeKind::Curve, 1, 0.0}, true));
      }
    triangulate_loops(s, {loop}, "test square");
    expect_consistent(s);
    EXPECT_NEAR(total_area(s), 1.0, 1e-12);
    int n_split = 0, n_swap = 0, n_collapse = 0;
    for (int step = 0; step < 400; ++step) {
      const int t = static_cast<int>(rng() % s.tv.size());
      const int k = static_cast<int>(rng() % 3);
      if (s.tdead[t] || s.tn[t][k] < 0) continue;
      const int op = static_cast<int>(rng() % 3);
      if (op == 0) {
        const Vec2 a = s.p[s.tv[t][nx3(k)]], b = s.p[s.tv[t][pv3(k)]];
        const double w = 0.3 + 0.4 * U(rng);
        const int m = s.add_vertex(a + w * (b - a), Mat2::Identity() * 100.0, Vec3::Zero(), {}, false);
        s.split(t, k, m);
        ++n_split;
      } else if (op == 1) {
        if (!s.can_swap(t, k)) continue;
        s.swap(t, k);
        ++n_swap;
      } else {
        const int rm = s.tv[t][rng() % 2 == 0 ? nx3(k) : pv3(k)];
        n_collapse += s.collapse(t, k, rm, 1e9) ? 1 : 0;
      }
      expect_consistent(s);
      if (HasFatalFailure()) return;
    }
    EXPECT_NEAR(total_area(s), 1.0, 1e-12);
    EXPECT_GT(n_split, 20);
    EXPECT_GT(n_swap, 20);
    EXPECT_GT(n_collapse, 5);
    s.renumber();
    expect_consistent(s);
    EXPECT_NEAR(total_area(s), 1.0, 1e-12);
  }
}

TEST(TriStore, BoundaryRecoveryOnAThinConcavePolygon) {
  // A comb: long thin teeth force many boundary segments missing from the Delaunay mesh.
  TriStore s;
  std::vector<Vec2> pts{{0, 0}, {10, 0}, {10, 1}};
  for (int k = 9; k >= 1; --k) {
    pts.push_back({k + 0.6, 1});
    pts.push_back({k + 0.6, 0.05});
    pts.push_back({k + 0.4, 0.05});
    pts.push_back({k + 0.4, 1});
  }
  pts.push_back({0, 1});
  std::vector<int> loop;
  for (const Vec2& p : pts)
    loop.push_back(s.add_vertex(p, Mat2::Identity(), Vec3::Zero(), {NodeKind::Curve, 1, 0.0}, true));
  triangulate_loops(s, {loop}, "comb");
  expect_consistent(s);
  EXPECT_NEAR(total_area(s), 10.0 - 9 * 0.2 * 0.95, 1e-9);
  EXPECT_EQ(s.n_live_tris, static_cast<int>(pts.size()) - 2);  // a polygon: n − 2 triangles
}

TEST(TriStore, OpenLoopIsAnErrorNamingThePatch) {
  TriStore s;
  std::vector<int> loop;
  for (const Vec2& p : {Vec2(0, 0), Vec2(0, 1), Vec2(1, 0)})  // clockwise: no region on its left
    loop.push_back(s.add_vertex(p, Mat2::Identity(), Vec3::Zero(), {NodeKind::Curve, 1, 0.0}, true));
  try {
    triangulate_loops(s, {loop}, "patch 9");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("patch 9"), std::string::npos) << e.what();
  }
}

// A boundary on which the insertion's walk circles among flat triangles (data/walk_cycle_loop.txt:
// the (u,v) boundary nodes of the unit square an adaptive cycle at N = 32,000 made from a metric
// intersected over two cycles, δ = 0.001; it stopped with "point location did not terminate"):
// the walk's fallback finds the triangle, and the loop is triangulated.
TEST(TriStore, ABoundaryWhoseWalkCirclesIsTriangulated) {
  std::ifstream in(ANIQUAD_BACKGROUND_TEST_DATA "/walk_cycle_loop.txt");
  ASSERT_TRUE(in) << "walk_cycle_loop.txt missing";
  int n = 0;
  in >> n;
  ASSERT_GT(n, 3);
  TriStore s;
  std::vector<int> loop;
  double area = 0.0;
  std::vector<Vec2> pts;
  for (int i = 0; i < n; ++i) {
    double x = 0, y = 0;
    in >> x >> y;
    pts.emplace_back(x, y);
    loop.push_back(s.add_vertex(pts.back(), Mat2::Identity(), Vec3::Zero(), {NodeKind::Curve, 1, 0.0}, true));
  }
  ASSERT_TRUE(in);
  for (int i = 0, j = n - 1; i < n; j = i++)
    area += 0.5 * (pts[j].x() * pts[i].y() - pts[i].x() * pts[j].y());
  triangulate_loops(s, {loop}, "walk cycle");
  expect_consistent(s);
  EXPECT_NEAR(total_area(s), area, 1e-12);
  int live = 0;
  for (std::size_t t = 0; t < s.tv.size(); ++t) live += s.tdead[t] ? 0 : 1;
  EXPECT_EQ(live, n - 2);
}

}  // namespace
}  // namespace aniquad::bg
