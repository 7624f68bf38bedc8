#pragma once
// The rank-local work on one patch: background triangles, then SMT + post-processing.
#include <span>

#include "fe_bridge/api/api.hpp"
#include "mesher/background/subpatch.hpp"
#include "mesher/core/mesh.hpp"
#include "mesher/core/surface_check.hpp"

namespace aniquad {

struct PatchWork {
  int patch = -1;
  Mesh mesh;           ///< compacted
  PatchReport report;  ///< without quality (filled where the patch is written)
  /// A patch stitched from sub-patches (stitch_patch), on the rank that stitched it: per face
  /// of mesh, 1 when it is in the band round the former cuts (for the seam's quality figures).
  std::vector<char> seam;
  int piece = -1;  ///< a sub-patch: its index among the patch's pieces (−1: the whole patch)
  /// Per face of mesh (for_each_face order): its scaled Jacobian on the surface as the report
  /// measured it (finish_patch_report), for the file's /Mesh/quality; empty: not measured.
  std::vector<double> face_sj;
  /// A piece: its far side measured (measure_piece_far_side): report.quality and face_sj are
  /// that side's, seam the piece's own band.
  bool far_side_measured = false;
  /// A stitched patch: its report's quality and face_sj joined from its pieces' far sides and
  /// its own near side (else measured as a whole).
  bool quality_from_sides = false;
};

/// Stage 1 on one patch whose curves are discretised in `curves`: its background triangles
/// (not compacted yet: the SMT sees them as the background stage left them). Throws on bad
/// input.
[[nodiscard]] PatchWork background_patch(const CadModel& model, int patch_tag, const CurveSet& curves,
                                         const MetricField& metric, const BackgroundOptions& opt);

/// Stage 1 on piece k of a patch cut into sub-patches (decompose_patch): its background
/// triangles from the piece's boundary loops.
[[nodiscard]] PatchWork background_piece(const CadModel& model, const SubPatches& sub, std::size_t k,
                                         const MetricField& metric, const BackgroundOptions& opt);

/// A piece after stage 2: its band of `seam_rings` rings round its cut nodes (as stitch_patch
/// finds it in the stitched patch) in w.seam, and the far side of its quality
/// (patch_quality_side: the faces, nodes and edges away from the band and the CAD, which the
/// stitch leaves as they are) in w.report.quality and w.face_sj, so that the stitching rank
/// measures the near side only; w.far_side_measured tells (not for a planar piece).
void measure_piece_far_side(PatchWork& w, const MetricField& metric, int seam_rings = 4);

/// The pieces of one patch after stage 2 (each compacted, in piece order) as one patch
/// (stitch_pieces): when every piece is all quads, the band of `seam_rings` rings of faces
/// round the former cut nodes post-processed once more as its own mesh (its outer nodes fixed:
/// opt.smt.post_options, moves on the surface), kept when the patch is then valid on the
/// surface; the whole patch checked on the surface. The report: the pieces' counts and seconds
/// summed (SMT status Partial when one piece's is), sub_patches, seconds_seam, seam and
/// off_seam; when every piece has its far side measured (measure_piece_far_side) on the band
/// the stitched patch has, its quality joined from those and its own near side (face_sj too,
/// quality_from_sides set), else left to finish_patch_report.
[[nodiscard]] PatchWork stitch_patch(std::vector<PatchWork>& pieces, const CadModel& model,
                                     const MetricField& metric, const PipelineOptions& opt,
                                     int seam_rings = 4);

/// A conversion checked on the surface (surface_check.hpp), compacted.
struct CheckedConversion {
  Mesh mesh;
  SmtResult smt;
  SurfaceCheck surface;
  int repairs = 0;      ///< conversions re-run because the one before failed the check
  CompactionMaps maps;  ///< background node → mesh node of the kept conversion
};

/// convert_to_quads on a copy of `background`, checked on the surface; when the check fails,
/// again with other front options (the other side-edge weight alone, no transition seams, the
/// other base selection), each on a fresh copy, until one is valid; the valid one, else the one
/// with the fewest bad faces (and no more triangles), is kept. `ids`: check_on_surface's node
/// ids, per background node (empty: from the classification). Cost: one background copy more.
[[nodiscard]] CheckedConversion convert_checked(const Mesh& background, const SmtOptions& opt,
                                                const PatchMetric* pm, const Surface* surface,
                                                std::span<const std::int64_t> ids);

/// Stage 2 on a patch after background_patch: SMT + post-processing when opt.stage is Quads,
/// then compaction. Never throws for a patch that could not be finished (status Partial in
/// report.smt). ANIQUAD_TEST_FAIL_PATCH=TAG (a test hook) makes patch TAG throw; with
/// ANIQUAD_TEST_FAIL_PIECE=K[,K2…] only those pieces (sub-patches, on the ranks that take them).
void quads_patch(PatchWork& w, const CadModel& model, const MetricField& metric, const PipelineOptions& opt);

/// Stage 2 on a background that is at hand (quads_patch's, and convert_triangles' charted
/// triangles): convert_checked, its mesh (compacted) into w.mesh and its SMT result, surface
/// check, repairs and seconds into w.report. Returns its compaction maps (background node →
/// mesh node).
CompactionMaps quads_on_background(PatchWork& w, const SmtOptions& opt, const PatchMetric* pm,
                                   const Surface* surface, std::span<const std::int64_t> ids);

/// The expected number of quads of a patch: the metric's complexity ∫ √det M du dv over the
/// patch's (u,v) domain (bounded by its discretised curves), sampled on a grid. Used only to
/// balance the ranks' work, never to decide the result.
[[nodiscard]] double expected_quads(const CadModel& model, int patch_tag, const CurveSet& curves,
                                    const MetricField& metric);

/// What a job would make, estimated from the metric alone before anything is allocated:
/// the curves' segments (metric length on 32 chords each) and the quads (each patch's
/// complexity on a 24 × 24 grid inside its CAD loops). Cheap: O(curves + patches) metric
/// evaluations, whatever the sizes.
struct JobSize {
  double curve_segments = 0.0;
  double quads = 0.0;
};
[[nodiscard]] JobSize estimate_job_size(const CadModel& model, const MetricField& metric);

}  // namespace aniquad
