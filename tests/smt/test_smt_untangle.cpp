// The worst-element repair of the global post-processing (untangle.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "mesher/background/background.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/core/quality.hpp"
#include "mesher/core/validate.hpp"
#include "mesher/smt/local_ops.hpp"
#include "mesher/smt/smt.hpp"
#include "mesher/smt/untangle.hpp"
#include "tests/smt/smt_test_util.hpp"
#include "tests/support/random_trimesh_gmsh.hpp"

namespace aniquad {
namespace {

// Random family case `seed` converted to all quads without the global post-processing.
bool quads_before_post(std::uint64_t seed, Mesh& m) {
  m = test::random_trimesh(seed, test::random_tri_family(seed));
  SmtOptions o;
  o.post = false;
  return convert_to_quads(m, o).status == SmtStatus::Done;
}

// The smallest metric length of an edge off the boundary.
double min_interior_length(const Mesh& m) {
  double l = 1e300;
  m.for_each_edge([&](EdgeH e) {
    if (m.is_boundary(e)) return;
    const HalfedgeH h = Mesh::halfedge(e, 0);
    l = std::min(l, smt::mlen(m, m.from_node(h), m.to_node(h)));
  });
  return l;
}

double min_sj(const Mesh& m, bool interior_only = false) {
  double s = 1.0;
  m.for_each_face([&](FaceH f) {
    const auto ns = m.face_nodes(f);
    bool touches = false;
    for (int i = 0; i < m.face_size(f); ++i) touches = touches || m.is_boundary(ns[i]);
    if (!interior_only || !touches) s = std::min(s, scaled_jacobian(m, f));
  });
  return s;
}

TEST(SmtUntangle, NearlyFlatQuadIsRepaired) {
  // Node 5 pushed almost onto the diagonal 1–4: the quad (0, 1, 5, 4) is a sliver (~178°).
  const double h = 0.1;
  Mesh m = test::metric_grid(h, Vec2(-0.048, -0.2), 5);
  const double before = min_sj(m);
  ASSERT_GT(before, 0.0);
  ASSERT_LT(before, 0.1);
  const auto bsig = test::boundary_signature(m);
  SmtOptions so;
  SmtCounts cnt;
  smt::Ctx c{m, &so, nullptr, cnt, {}, {}, {}, 0.5, {}};
  const smt::UntangleResult r = smt::untangle(c, smt::UntangleOptions{});
  EXPECT_NEAR(r.min_before, before, 1e-12);
  EXPECT_NEAR(r.min_after, min_sj(m), 1e-12);
  EXPECT_GT(r.min_after, 0.5);  // the target
  EXPECT_GT(r.moves, 0);
  EXPECT_TRUE(validate(m).ok());
  EXPECT_EQ(test::boundary_signature(m), bsig);
}

TEST(SmtUntangle, StarMinSineNeverFalls) {
  Mesh m = test::metric_grid(0.1, Vec2(0.05, -0.3), 5);
  SmtOptions so;
  SmtCounts cnt;
  smt::Ctx c{m, &so, nullptr, cnt, {}, {}, {}, 0.5, {}};
  for (int it = 0; it < 3; ++it)
    for (int n : {5, 6, 9, 10}) {
      const double s0 = smt::star_min_sine(m, NodeH(n), m.uv(NodeH(n)));
      smt::maximise_min_sine(c, NodeH(n), 40, 1.0);
      EXPECT_GE(smt::star_min_sine(m, NodeH(n), m.uv(NodeH(n))), s0) << "node " << n << " iteration " << it;
    }
  EXPECT_FALSE(smt::maximise_min_sine(c, NodeH(0), 40, 1.0)) << "boundary nodes are fixed";
}

// The seeded random family (anisotropy up to 50:1): the post-processing's repair never lowers
// the worst element and reports it exactly. (No absolute bound here: the family's boundary
// corners, fixed, reach metric angles of 1°; the cases below carry the bound.)
TEST(SmtUntangle, RandomFamilyNeverWorse) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Mesh m;
    ASSERT_TRUE(quads_before_post(seed, m));
    const double shortest = min_interior_length(m);
    const PostResult pr = post_process(m, PostOptions{});
    EXPECT_GE(pr.min_sine_after_untangle, pr.min_sine_before_untangle);
    // The repair's score is the smaller of the corner sines and the edge lengths / 0.4.
    EXPECT_LE(pr.min_sine_after_untangle, min_sj(m) + 1e-12);
    EXPECT_GE(min_interior_length(m), std::min(shortest, kMinEdgeMetricLength)) << "an edge collapsed";
    EXPECT_TRUE(validate(m).ok());
  }
}

// The global smoothing revisits a node only while it or a neighbour moved more than
// settle_length: with a huge one each free node is visited once (the first pass), with 0 every
// pass visits nodes again; the mesh stays valid either way.
TEST(SmtPost, SmoothingRevisitsOnlyMovingStars) {
  for (std::uint64_t seed = 3; seed <= 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Mesh base;
    ASSERT_TRUE(quads_before_post(seed, base));
    PostOptions po;
    po.remove_doublets = po.collapse_diamonds = po.rotate_edges = po.untangle = false;
    po.smoothing_passes = 5;
    int free_nodes = 0;
    base.for_each_node([&](NodeH n) { free_nodes += smt::is_fixed(base, n) || base.is_isolated(n) ? 0 : 1; });
    ASSERT_GT(free_nodes, 0);
    Mesh once = base, all = base;
    po.settle_length = 1e300;
    const PostResult r1 = post_process(once, po);
    EXPECT_EQ(r1.moves + r1.rejected_moves, free_nodes);
    po.settle_length = 0.0;
    const PostResult r0 = post_process(all, po);
    EXPECT_GT(r0.moves + r0.rejected_moves, free_nodes);
    EXPECT_LE(r0.moves + r0.rejected_moves, 5 * free_nodes);
    EXPECT_TRUE(validate(once).ok());
    EXPECT_TRUE(validate(all).ok());
  }
}

// The built-in plate and nozzle cases through the real background mesher and surface metric:
// the worst quad's metric scaled Jacobian stays above 0.45 (it was 0.056 and 0.113 before the
// edge rotations and the repair), with no triangle left and the other figures kept.
TEST(SmtUntangle, CasesWorstQuadBound) {
  for (const char* name : {"plate", "nozzle"}) {
    SCOPED_TRACE(name);
    const Case cs = make_case(name, {});
    const BackgroundResult bg = mesh_background(cs.model, *cs.metric);
    QualityReport total;
    QualityOptions qo;
    qo.keep_values = false;
    for (const PatchMesh& pm : bg.patches) {
      const PatchInfo* info = nullptr;
      for (const PatchInfo& p : cs.model.patches)
        if (p.tag == pm.patch) info = &p;
      ASSERT_NE(info, nullptr);
      const SurfaceMetric sm(*info->surface, *cs.metric);
      Mesh m = pm.mesh;
      const SmtResult r = convert_to_quads(m, {}, &sm);
      EXPECT_EQ(r.status, SmtStatus::Done) << r.message;
      EXPECT_TRUE(validate(m).ok());
      combine(total, measure_quality(m, qo));
    }
    EXPECT_EQ(total.n_triangles, 0);
    EXPECT_EQ(total.n_inverted, 0);
    EXPECT_GT(total.min_scaled_jacobian(), 0.45);
    EXPECT_GT(total.fraction_length_in_sqrt2(), 0.83);
    EXPECT_GT(total.fraction_quads_45_135(), 0.85);
  }
}

}  // namespace
}  // namespace aniquad
