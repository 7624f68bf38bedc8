// The worst-quality repair of the checked conversion (SmtOptions::refill_below): on a valid
// patch, the stars and cavities of the quads below 0.3 are re-filled when that raises the
// patch's smallest scaled Jacobians, and the patch stays valid on the surface and all quads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fe_bridge/driver/patch_work.hpp"
#include "mesher/background/background.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/core/quality.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {

std::vector<double> sorted_sj(const Mesh& m) {
  std::vector<double> v;
  for (const double x : face_scaled_jacobians(m))
    if (!std::isnan(x)) v.push_back(x);
  std::sort(v.begin(), v.end());
  return v;
}

// The cylinder at c = 0.08884…, scale 0.99368… (one of the distribution bench's parameter
// sets): the conversion leaves a cluster of near-flat quads (corners of 3° and 176°, min SJ
// 0.059) round three valence-6 nodes.
TEST(RefillWorst, SliverQuadsOfAPerturbedCylinderAreRefilled) {
  GmshSession session;
  const Case c = make_case("cylinder", {{"c", 0.08884062731595332}, {"scale", 0.9936842105263158}});
  const BackgroundOptions bo;
  const CurveSet curves = discretise_curves(c.model, *c.metric, bo);
  const PatchInfo& p = c.model.patches.front();
  Mesh bg = mesh_patch(c.model, p.tag, curves, *c.metric, bo);
  bg.compact();
  const SurfaceMetric sm(*p.surface, *c.metric);
  SmtOptions off;
  off.refill_below = 0.0;
  const CheckedConversion plain = convert_checked(bg, off, &sm, p.surface.get(), {});
  const CheckedConversion refilled = convert_checked(bg, SmtOptions{}, &sm, p.surface.get(), {});
  ASSERT_TRUE(plain.surface.ok());
  ASSERT_TRUE(refilled.surface.ok());
  EXPECT_EQ(refilled.mesh.n_triangles(), 0);
  EXPECT_EQ(refilled.smt.n_quads, refilled.mesh.n_quads());
  const std::vector<double> a = sorted_sj(plain.mesh), b = sorted_sj(refilled.mesh);
  EXPECT_LT(a.front(), 0.07);
  EXPECT_GT(b.front(), 0.15);
  EXPECT_TRUE(std::lexicographical_compare(a.begin(), a.begin() + 16, b.begin(), b.begin() + 16));
  // the rest of the patch is the same mesh: quads within a few of each other
  EXPECT_NEAR(static_cast<double>(refilled.mesh.n_quads()), static_cast<double>(plain.mesh.n_quads()), 60.0);
  // the compaction map still takes every background node that survives to a node of the mesh
  for (const std::int32_t k : refilled.maps.node_old2new) EXPECT_LT(k, refilled.mesh.n_nodes());
  // deterministic
  const CheckedConversion again = convert_checked(bg, SmtOptions{}, &sm, p.surface.get(), {});
  ASSERT_EQ(again.mesh.n_nodes(), refilled.mesh.n_nodes());
  for (int i = 0; i < again.mesh.n_nodes(); ++i)
    ASSERT_EQ(again.mesh.uv(NodeH(i)), refilled.mesh.uv(NodeH(i))) << "node " << i;
}

}  // namespace
}  // namespace aniquad
