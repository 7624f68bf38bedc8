// The fallback's path splitting (fallback.hpp): two triangles joined by a dual path of quads
// become quads with edge midpoints and centres only.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "mesher/core/validate.hpp"
#include "mesher/smt/fallback.hpp"
#include "tests/smt/smt_test_util.hpp"

namespace aniquad {
namespace {

struct Built {
  Mesh m;
  std::vector<FaceH> path;  // in face order: t, q1 … qk, t'
};

Built build(const std::vector<Vec2>& p, const std::vector<std::vector<int>>& f,
            const std::vector<int>& interior, const Mat2& M) {
  Built b{test::mesh_from(p, f, interior, M), {}};
  for (std::size_t i = 0; i < f.size(); ++i) b.path.emplace_back(static_cast<int>(i));
  return b;
}

// A straight strip of n unit quads (aspect `a` in (u,v): width 1, height a) between two
// triangles with apexes at distance `apex` from the ends.
Built strip(int n, double a, double apex) {
  std::vector<Vec2> p;
  for (int i = 0; i <= n; ++i) p.emplace_back(i, 0.0);
  for (int i = 0; i <= n; ++i) p.emplace_back(i, a);
  const int L = static_cast<int>(p.size()), R = L + 1;
  p.emplace_back(-apex, 0.5 * a);
  p.emplace_back(n + apex, 0.5 * a);
  const int top = n + 1;
  std::vector<std::vector<int>> f{{L, 0, top}};
  for (int i = 0; i < n; ++i) f.push_back({i, i + 1, top + i + 1, top + i});
  f.push_back({n, R, top + n});
  return build(p, f, {}, (Mat2() << 1.0, 0.0, 0.0, 1.0 / (a * a)).finished());
}

double min_edge(const Mesh& m) {
  double e = 1e300;
  m.for_each_face([&](FaceH f) {
    const auto ns = m.face_nodes(f);
    const int k = m.face_size(f);
    for (int i = 0; i < k; ++i) e = std::min(e, (m.uv(ns[i]) - m.uv(ns[(i + 1) % k])).norm());
  });
  return e;
}

void expect_all_quads_valid(const Mesh& m) {
  EXPECT_EQ(m.n_triangles(), 0);
  int bad = 0, isolated = 0;
  m.for_each_face([&](FaceH f) { bad += is_face_valid_uv(m, f) ? 0 : 1; });
  m.for_each_node([&](NodeH n) { isolated += m.is_isolated(n) ? 1 : 0; });
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(isolated, 0);
  const auto rep = validate(m);
  EXPECT_TRUE(rep.ok()) << rep.summary();
}

TEST(SmtFallbackPath, LongStripBecomesQuadsWithMidpointsOnly) {
  for (const double a : {1.0, 1e-3}) {  // isotropic, and 1000:1 slivers (the metric follows)
    SCOPED_TRACE(a);
    Built b = strip(12, a, 0.5);
    const auto bnd = test::boundary_signature(b.m);
    const double e0 = min_edge(b.m);
    const int nodes0 = b.m.n_nodes();
    test::SmtRun run(b.m);
    ASSERT_TRUE(smt::split_path(run.c, b.path));
    expect_all_quads_valid(b.m);
    EXPECT_EQ(test::boundary_signature(b.m), bnd);
    EXPECT_EQ(run.cnt.fallback_paths, 1);
    // 11 midpoints, plus at most one node per hexagon: no ring of tiny nodes on a straight strip
    EXPECT_GE(b.m.n_nodes(), nodes0 + 11);
    EXPECT_LE(b.m.n_nodes(), nodes0 + 11 + 12);
    // the smallest edge at least a third of the input's: no creeping towards the edges
    EXPECT_GE(min_edge(b.m), e0 / 3.0);
    // the midpoints sit on the middle of the strip's cross edges
    int on_mid = 0;
    b.m.for_each_node([&](NodeH n) { on_mid += std::abs(b.m.uv(n).y() - 0.5 * a) < 1e-12 * a ? 1 : 0; });
    EXPECT_GE(on_mid, 11 + 2);  // the two apexes too
  }
}

TEST(SmtFallbackPath, OneQuadBetweenTwoTriangles) {
  Built b = strip(1, 1.0, 0.5);
  test::SmtRun run(b.m);
  const int nodes0 = b.m.n_nodes();
  ASSERT_TRUE(smt::split_path(run.c, b.path));
  expect_all_quads_valid(b.m);
  EXPECT_EQ(b.m.n_nodes(), nodes0);  // the hexagon t ∪ q ∪ t' splits by a diagonal
  EXPECT_EQ(b.m.n_quads(), 2);
}

// A path that turns: the middle quad is entered and left through adjacent edges, which the
// hexagon's diagonal cannot split (both midpoints are flat corners): three quads round a centre.
TEST(SmtFallbackPath, TurningPathUsesACentre) {
  // 2×2 unit quads q00, q10, q11 on the path; t left of q00, t' above q11
  std::vector<Vec2> p{{0, 0}, {1, 0}, {2, 0}, {0, 1},      {1, 1},
                      {2, 1}, {1, 2}, {2, 2}, {-0.5, 0.5}, {1.5, 2.5}};
  std::vector<std::vector<int>> f{{8, 0, 3}, {0, 1, 4, 3}, {1, 2, 5, 4}, {4, 5, 7, 6}, {6, 7, 9}};
  Built b = build(p, f, {}, Mat2::Identity());
  const auto bnd = test::boundary_signature(b.m);
  test::SmtRun run(b.m);
  const int nodes0 = b.m.n_nodes();
  ASSERT_TRUE(smt::split_path(run.c, b.path));
  expect_all_quads_valid(b.m);
  EXPECT_EQ(test::boundary_signature(b.m), bnd);
  // two midpoints and the middle quad's centre; the end hexagons split by diagonals
  EXPECT_EQ(b.m.n_nodes(), nodes0 + 3);
  EXPECT_EQ(b.m.n_quads(), 2 + 3 + 2);
  EXPECT_EQ(b.m.n_faces(), 7);
}

TEST(SmtFallbackPath, NotAPathIsRefusedUntouched) {
  Built b = strip(3, 1.0, 0.5);
  const auto sig = test::mesh_signature(b.m);
  test::SmtRun run(b.m);
  const std::vector<FaceH> broken{b.path[0], b.path[1], b.path[3], b.path[4]};  // q2 missing
  EXPECT_FALSE(smt::split_path(run.c, broken));
  EXPECT_EQ(test::mesh_signature(b.m), sig);
  EXPECT_EQ(run.cnt.fallback_paths, 0);
}

}  // namespace
}  // namespace aniquad
