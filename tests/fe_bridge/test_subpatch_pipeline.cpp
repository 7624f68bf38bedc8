// The pipeline with sub-patches (PipelineOptions::subpatch_quads): a large patch cut into
// pieces, converted piece by piece and stitched, is one valid all-quad patch whose seam band
// is as good as the rest, the same every time. (P = 1, 2, 4 identical: mpi_identical.sh.)
#include <gtest/gtest.h>

#include "fe_bridge/api/api.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {

TEST(SubPatchPipeline, CylinderCutIntoPiecesIsOneValidPatchWithAnInvisibleSeam) {
  GmshSession session;
  const Case c = make_case("cylinder", {{"c", 0.04}});
  PipelineOptions whole_opt;
  whole_opt.subpatch_quads = 0.0;
  const QuadMesh whole = mesh_quads(c.model, *c.metric, whole_opt);
  ASSERT_EQ(whole.report.patches.size(), 1U);
  EXPECT_EQ(whole.report.patches[0].sub_patches, 1);
  EXPECT_TRUE(whole.report.patches[0].pieces.empty());

  PipelineOptions opt;
  opt.subpatch_quads = 5000.0;
  const QuadMesh cut = mesh_quads(c.model, *c.metric, opt);
  const PatchReport& p = cut.report.patches.at(0);
  EXPECT_EQ(cut.report.status, MeshStatus::Done) << cut.report.message;
  EXPECT_GE(p.sub_patches, 8);
  EXPECT_EQ(p.pieces.size(), static_cast<std::size_t>(p.sub_patches));
  EXPECT_TRUE(p.surface.ok()) << p.surface.summary();
  EXPECT_EQ(cut.report.quality.n_triangles, 0);
  EXPECT_EQ(cut.report.quality.n_inverted, 0);
  EXPECT_GT(cut.report.quality.n_quads, 0);
  // About the same mesh as the whole patch's: quads within 10 %, quality no worse than a few points.
  const double ratio =
      static_cast<double>(cut.report.quality.n_quads) / static_cast<double>(whole.report.quality.n_quads);
  EXPECT_NEAR(ratio, 1.0, 0.10);
  EXPECT_GT(cut.report.quality.fraction_length_in_sqrt2(),
            whole.report.quality.fraction_length_in_sqrt2() - 0.03);
  EXPECT_GT(cut.report.quality.fraction_quads_45_135(), whole.report.quality.fraction_quads_45_135() - 0.03);
  EXPECT_GT(cut.report.quality.min_scaled_jacobian(), 0.2);
  // The seam band: quads there, its figures within a few points of the rest's.
  EXPECT_GT(p.seam.quads, 0);
  EXPECT_GT(p.off_seam.quads, p.seam.quads);
  EXPECT_EQ(p.seam.quads + p.off_seam.quads, cut.report.quality.n_quads);
  EXPECT_GT(p.seam.unit_edges, p.off_seam.unit_edges - 0.03);
  EXPECT_GT(p.seam.a45, p.off_seam.a45 - 0.03);
  EXPECT_GT(p.seam.mean_sj, p.off_seam.mean_sj - 0.03);
  EXPECT_GT(p.seam.min_sj, 0.2);

  // Deterministic.
  const QuadMesh again = mesh_quads(c.model, *c.metric, opt);
  EXPECT_EQ(again.mesh.nodes, cut.mesh.nodes);
  EXPECT_EQ(again.mesh.quads, cut.mesh.quads);
}

}  // namespace
}  // namespace aniquad
