// The pipeline with sub-patches (PipelineOptions::subpatch_quads): a large patch cut into
// pieces, converted piece by piece and stitched, is one valid all-quad patch whose seam band
// is as good as the rest, the same every time. (P = 1, 2, 4 identical: mpi_identical.sh.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "fe_bridge/api/api.hpp"
#include "fe_bridge/driver/pipeline.hpp"
#include "fe_bridge/quality/output_quality.hpp"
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

// The stitched patch's quality is joined from the pieces' far sides (measured on their own
// ranks) and the stitch's near side round the band: the same report as the whole patch's
// measure (counts, histograms, extremes exactly; means to round-off) and the same per-face
// scaled Jacobians (the file's /Mesh/quality), exactly.
/// Stages 1 and 2 of a built-in case's one patch, cut at `subpatch_quads`, on one rank.
StagesResult cut_case(const Case& c, double subpatch_quads) {
  PipelineOptions opt;
  opt.subpatch_quads = subpatch_quads;
  StagesResult s = run_stages(c.model, *c.metric, opt, SerialTeam{});
  EXPECT_EQ(s.mine.size(), 1U);
  return s;
}

TEST(SubPatchPipeline, StitchedQualityFromThePiecesEqualsTheWholePatchsMeasure) {
  GmshSession session;
  const Case c = make_case("cylinder", {{"c", 0.04}});
  const StagesResult s = cut_case(c, 5000.0);
  ASSERT_FALSE(s.mine.empty());
  const PatchWork& w = s.mine[0];
  ASSERT_GE(w.report.sub_patches, 8);
  EXPECT_TRUE(w.quality_from_sides);
  const QualityReport whole = patch_quality_on_surface(w.mesh, w.patch, *c.metric, {}, true);
  const QualityReport& q = w.report.quality;
  EXPECT_EQ(q.n_nodes, whole.n_nodes);
  EXPECT_EQ(q.n_quads, whole.n_quads);
  EXPECT_EQ(q.n_triangles, whole.n_triangles);
  EXPECT_EQ(q.n_inverted, whole.n_inverted);
  EXPECT_EQ(q.n_interior_nodes, whole.n_interior_nodes);
  EXPECT_EQ(q.n_irregular_interior, whole.n_irregular_interior);
  EXPECT_EQ(q.n_edges, whole.n_edges);
  EXPECT_EQ(q.n_length_in_sqrt2, whole.n_length_in_sqrt2);
  EXPECT_EQ(q.n_length_in_2, whole.n_length_in_2);
  EXPECT_EQ(q.n_quads_45_135, whole.n_quads_45_135);
  EXPECT_EQ(q.n_quads_60_120, whole.n_quads_60_120);
  EXPECT_EQ(q.length_hist.counts, whole.length_hist.counts);
  EXPECT_EQ(q.min_angle_hist.counts, whole.min_angle_hist.counts);
  EXPECT_EQ(q.max_angle_hist.counts, whole.max_angle_hist.counts);
  EXPECT_EQ(q.length.min, whole.length.min);
  EXPECT_EQ(q.length.max, whole.length.max);
  EXPECT_EQ(q.min_scaled_jacobian(), whole.min_scaled_jacobian());
  EXPECT_NEAR(q.length.mean(), whole.length.mean(), 1e-12);
  EXPECT_NEAR(q.mean_scaled_jacobian(), whole.mean_scaled_jacobian(), 1e-12);
  EXPECT_NEAR(q.angle.mean(), whole.angle.mean(), 1e-9);
  EXPECT_EQ(w.face_sj, whole.face_scaled_jacobian);
}

// The band round the cuts is post-processed as its own mesh and the patch rebuilt without the
// stitched mesh kept beside it (peak memory); when the result fails the check on the surface the
// band is put back as it was stitched (ANIQUAD_TEST_REJECT_BAND forces that branch): the
// pieces' quads unchanged, valid on the surface, the band flags and the far sides' quality in
// step with the rebuilt numbering.
TEST(SubPatchPipeline, ABandThatFailsItsCheckIsPutBackAsStitched) {
  GmshSession session;
  const Case c = make_case("cylinder", {{"c", 0.04}});
  ASSERT_EQ(::setenv("ANIQUAD_TEST_REJECT_BAND", "1", 1), 0);
  const StagesResult s = cut_case(c, 5000.0);
  ASSERT_EQ(::unsetenv("ANIQUAD_TEST_REJECT_BAND"), 0);
  ASSERT_FALSE(s.mine.empty());
  const PatchWork& w = s.mine[0];
  ASSERT_GE(w.report.sub_patches, 8);
  long pieces_quads = 0;
  for (const auto& p : w.report.pieces) pieces_quads += p.quads;
  EXPECT_EQ(w.mesh.n_quads(), pieces_quads);
  EXPECT_EQ(w.mesh.n_triangles(), 0);
  EXPECT_TRUE(w.report.surface.ok()) << w.report.surface.summary();
  ASSERT_EQ(w.seam.size(), static_cast<std::size_t>(w.mesh.n_faces()));
  const auto in_band = static_cast<long>(std::count(w.seam.begin(), w.seam.end(), 1));
  EXPECT_GT(in_band, 0);
  EXPECT_EQ(w.report.seam.quads, in_band);
  EXPECT_TRUE(w.quality_from_sides);
  const QualityReport whole = patch_quality_on_surface(w.mesh, w.patch, *c.metric, {}, true);
  EXPECT_EQ(w.report.quality.n_quads, whole.n_quads);
  EXPECT_EQ(w.face_sj, whole.face_scaled_jacobian);
  // The band post-processed (no hook) changes the band and keeps the rest of the patch.
  const StagesResult t = cut_case(c, 5000.0);
  ASSERT_FALSE(t.mine.empty());
  EXPECT_TRUE(t.mine[0].report.surface.ok());
  EXPECT_EQ(t.mine[0].report.off_seam.quads, w.report.off_seam.quads);
  EXPECT_NE(t.mine[0].face_sj, w.face_sj);  // so the hook did keep the band as stitched
}

// A planar patch is measured in its best-fit plane as a whole, cut or not (its pieces, smaller,
// could read as curved against their own extent): the report is the whole patch's measure.
TEST(SubPatchPipeline, APlanarCutPatchIsMeasuredWhole) {
  GmshSession session;
  const Case c = make_case("plate", {});
  const StagesResult s = cut_case(c, 150.0);
  ASSERT_FALSE(s.mine.empty());
  const PatchWork& w = s.mine[0];
  ASSERT_GE(w.report.sub_patches, 2);
  EXPECT_FALSE(w.quality_from_sides);
  const QualityReport whole = patch_quality_on_surface(w.mesh, w.patch, *c.metric, {}, true);
  EXPECT_EQ(w.report.quality.n_quads, whole.n_quads);
  EXPECT_EQ(w.report.quality.n_edges, whole.n_edges);
  EXPECT_EQ(w.report.quality.length.sum, whole.length.sum);
  EXPECT_EQ(w.report.quality.sj_quads.sum, whole.sj_quads.sum);
  EXPECT_EQ(w.face_sj, whole.face_scaled_jacobian);
}

}  // namespace
}  // namespace aniquad
