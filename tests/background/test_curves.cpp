#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "mesher/background/background.hpp"
#include "mesher/background/curves.hpp"
#include "mesher/background/surface_metric.hpp"
#include "tests/support/analytic_models.hpp"

namespace aniquad {
namespace {

/// Size along x growing from 0.02 to 0.2: a strongly graded metric along the bottom curve.
std::shared_ptr<MetricField> graded_x() {
  return std::make_shared<test::FunctionMetric>(
      [](const Vec3& x) -> Mat3 {
        const double h = 0.02 + 0.18 * std::clamp(x.x(), 0.0, 2.0);
        return Mat3::Identity() / (h * h);
      },
      "graded along x");
}

TEST(Curves, EqualMetricLengthAndRoundedCount) {
  const CadModel model = test::unit_square();
  const auto field = graded_x();
  const CurveInfo& bottom = model.curve(1);
  const CurveLengthTable tab = curve_length_table(bottom, *field);
  // Exact: ∫0^1 dx / (0.02 + 0.18 x) = ln(10) / 0.18.
  const double L = std::log(10.0) / 0.18;
  EXPECT_NEAR(tab.length(), L, 1e-3 * L);
  const int n = default_segments(bottom, tab.length());
  EXPECT_EQ(n, static_cast<int>(std::lround(L)));
  const std::vector<double> t = equal_length_params(tab, n);
  ASSERT_EQ(static_cast<int>(t.size()), n + 1);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 1.0);
  for (int k = 0; k < n; ++k) {
    const double seg = (std::log(0.02 + 0.18 * t[k + 1]) - std::log(0.02 + 0.18 * t[k])) / 0.18;
    EXPECT_NEAR(seg, L / n, 0.01 * L / n) << "segment " << k;
  }
}

TEST(Curves, DegenerateCurveHasOneSegment) {
  CadModel model = test::unit_square();
  model.curves[1].is_degenerate = true;
  const CurveSet cs = discretise_curves(model, *test::isotropic_metric(0.1));
  EXPECT_EQ(cs.curves[1].n_segments(), 1);
  EXPECT_EQ(cs.curves[1].metric_length, 0.0);
}

TEST(Curves, SharedCurveGivesBothPatchesTheSameNodes) {
  const CadModel model = test::square_chain(3, true);
  const auto field = graded_x();
  const BackgroundResult r = mesh_background(model, *field);
  // Per curve tag: the set of (t, xyz) seen by each patch.
  std::map<int, std::map<int, std::set<std::pair<double, std::array<double, 3>>>>> seen;
  std::map<int, std::set<int>> vertex_seen;
  for (const PatchMesh& pm : r.patches)
    pm.mesh.for_each_node([&](NodeH n) {
      const Classification& c = pm.mesh.cls(n);
      const Vec3& x = pm.mesh.xyz(n);
      if (c.kind == NodeKind::Curve) seen[c.tag][pm.patch].insert({c.t, {x.x(), x.y(), x.z()}});
      if (c.kind == NodeKind::Vertex) vertex_seen[c.tag].insert(pm.patch);
    });
  int n_shared = 0;
  for (const CurveInfo& ci : model.curves) {
    if (ci.patches.size() < 2) continue;
    ++n_shared;
    const auto& per_patch = seen[ci.tag];
    ASSERT_EQ(per_patch.size(), 2U) << "curve " << ci.tag;
    EXPECT_EQ(per_patch.begin()->second, std::next(per_patch.begin())->second) << "curve " << ci.tag;
    const auto& d = *std::find_if(r.curves.curves.begin(), r.curves.curves.end(),
                                  [&](const CurveDiscretisation& cd) { return cd.curve == ci.tag; });
    EXPECT_EQ(static_cast<int>(per_patch.begin()->second.size()), d.n_segments() - 1) << "curve " << ci.tag;
  }
  EXPECT_EQ(n_shared, 3);
  // Every CAD point is a Vertex node of the two patches around it.
  for (const PointInfo& p : model.points) EXPECT_EQ(vertex_seen[p.tag].size(), 2U) << "point " << p.tag;
}

TEST(SurfaceMetricTest, PullsBackTheMetric) {
  const CadModel model = test::seam_cylinder(2.0, 1.0);
  const auto field = test::isotropic_metric(0.5);
  const SurfaceMetric sm(*model.patches[0].surface, *field);
  Vec3 x;
  Mat2 M;
  sm.eval(Vec2(0.3, 0.4), &x, &M);
  EXPECT_NEAR((x - Vec3(2.0 * std::cos(0.3), 2.0 * std::sin(0.3), 0.4)).norm(), 0.0, 1e-14);
  // |r_u|² = R², |r_v|² = 1, r_u ⟂ r_v: M = diag(R², 1) / h².
  EXPECT_NEAR(M(0, 0), 16.0, 1e-12);
  EXPECT_NEAR(M(1, 1), 4.0, 1e-12);
  EXPECT_NEAR(M(0, 1), 0.0, 1e-12);
  std::vector<Vec2> uv{Vec2(0.3, 0.4), Vec2(1.0, 0.2)};
  std::vector<Vec3> xs(2);
  std::vector<Mat2> Ms(2);
  sm.eval_batch(uv, xs, Ms);
  EXPECT_EQ(xs[0], x);
  EXPECT_EQ(Ms[0], M);
}

}  // namespace
}  // namespace aniquad
