// The background triangulation of the built-in reference cases (needs Gmsh through
// aniquad::cases): the figures the issue asks for, on small sizes.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <map>
#include <set>

#include "mesher/background/background.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/core/quality.hpp"
#include "mesher/core/validate.hpp"

namespace aniquad {
namespace {

QualityReport quality_of(const BackgroundResult& r) {
  QualityReport total;
  for (const PatchMesh& pm : r.patches) {
    EXPECT_TRUE(validate(pm.mesh).ok()) << "patch " << pm.patch << ": " << validate(pm.mesh).summary();
    combine(total, measure_quality(pm.mesh));
  }
  return total;
}

TEST(BackgroundCases, PlateNearThePapersCount) {
  const Case c = make_case("plate");
  const BackgroundResult r = mesh_background(c.model, *c.metric);
  const QualityReport q = quality_of(r);
  EXPECT_GE(r.n_triangles, 1460 * 0.8);  // the paper: 779 nodes / 1460 triangles
  EXPECT_LE(r.n_triangles, 1460 * 1.2);
  EXPECT_GE(q.fraction_length_in_sqrt2(), 0.9);
  EXPECT_EQ(q.n_inverted, 0);
}

TEST(BackgroundCases, WingKeepsBothRegions) {
  const Case c = make_case("wing");
  const BackgroundResult r = mesh_background(c.model, *c.metric);
  const QualityReport q = quality_of(r);
  EXPECT_GE(q.fraction_length_in_sqrt2(), 0.9);
  EXPECT_EQ(q.n_inverted, 0);
  // Anisotropic triangles along the edges, isotropic ones in the middle.
  EXPECT_GT(q.tri_aspect.max, 8.0);
  EXPECT_LT(q.tri_aspect.min, 1.5);
}

TEST(BackgroundCases, NozzlePatchesShareTheirCircles) {
  const Case c = make_case("nozzle");
  const BackgroundResult r = mesh_background(c.model, *c.metric);
  const QualityReport q = quality_of(r);
  EXPECT_GE(q.fraction_length_in_sqrt2(), 0.9);
  EXPECT_EQ(q.n_inverted, 0);
  // Per curve shared by two patches: the (t, xyz) of its nodes, seen from each patch.
  using Key = std::pair<double, std::array<double, 3>>;
  std::map<int, std::map<int, std::set<Key>>> seen;
  for (const PatchMesh& pm : r.patches)
    pm.mesh.for_each_node([&](NodeH n) {
      const Classification& cl = pm.mesh.cls(n);
      const Vec3& x = pm.mesh.xyz(n);
      if (cl.kind == NodeKind::Curve) seen[cl.tag][pm.patch].insert({cl.t, {x.x(), x.y(), x.z()}});
    });
  int n_shared = 0;
  for (const CurveInfo& ci : c.model.curves) {
    if (ci.patches.size() != 2) continue;
    ++n_shared;
    const auto& per = seen[ci.tag];
    ASSERT_EQ(per.size(), 2U) << "curve " << ci.tag;
    EXPECT_EQ(per.begin()->second, std::next(per.begin())->second) << "curve " << ci.tag;
    EXPECT_GE(per.begin()->second.size(), 4U);  // R 10 circle: 2π·10 / 10 ≈ 6 segments
  }
  EXPECT_EQ(n_shared, 2);  // the two circles
}

TEST(BackgroundCases, CylinderAspectNearTheEdge) {
  const Case c = make_case("cylinder", {{"c", 0.5}});
  const BackgroundResult r = mesh_background(c.model, *c.metric);
  const QualityReport q = quality_of(r);
  EXPECT_GE(q.fraction_length_in_sqrt2(), 0.9);
  double sum = 0;
  int n = 0;
  for (const PatchMesh& pm : r.patches)
    pm.mesh.for_each_face([&](FaceH f) {
      for (NodeH v : pm.mesh.face_nodes(f))
        if (v.is_valid() && std::abs(std::atan2(pm.mesh.xyz(v).y(), pm.mesh.xyz(v).x())) < 1e-9) {
          sum += triangle_aspect(pm.mesh, f).ratio;
          ++n;
          return;
        }
    });
  ASSERT_GT(n, 20);
  EXPECT_NEAR(sum / n, 20.0, 0.25 * 20.0);  // the metric is 20:1 at θ = 0
}

}  // namespace
}  // namespace aniquad
