// Sub-patch decomposition (subpatch.hpp): the pieces tile the patch, each boundary is even,
// the cuts are fixed boundary nodes shared by both sides, and the stitched background is one
// valid mesh with the patch's own boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "mesher/background/subpatch.hpp"
#include "mesher/core/validate.hpp"
#include "tests/support/analytic_models.hpp"

namespace aniquad {
namespace {

double loop_area(const std::vector<BoundaryNode>& l) {
  double a = 0.0;
  for (std::size_t i = 0, j = l.size() - 1; i < l.size(); j = i++)
    a += l[j].uv.x() * l[i].uv.y() - l[i].uv.x() * l[j].uv.y();
  return 0.5 * a;
}

int boundary_edges(const Mesh& m) {
  int n = 0;
  m.for_each_edge([&](EdgeH e) { n += m.is_boundary(e) ? 1 : 0; });
  return n;
}

/// Decomposes patch 0 of `model`, checks the pieces, meshes them and stitches them.
void check_decomposition(const CadModel& model, const MetricField& field, double max_quads, int min_pieces) {
  const int tag = model.patches.at(0).tag;
  const CurveSet curves = discretise_curves(model, field);
  const SubPatches sp = decompose_patch(model, tag, curves, field, max_quads);
  ASSERT_GE(static_cast<int>(sp.pieces.size()), min_pieces);
  ASSERT_EQ(sp.pieces.size(), sp.piece_cost.size());
  const auto whole = patch_boundary(model, tag, curves);
  double whole_area = 0.0;
  for (const auto& l : whole) whole_area += loop_area(l);
  double area = 0.0;
  std::set<std::pair<int, double>> cut_nodes;
  for (std::size_t k = 0; k < sp.pieces.size(); ++k) {
    ASSERT_EQ(sp.pieces[k].size(), 1U) << "piece " << k;
    const auto& loop = sp.pieces[k][0];
    EXPECT_EQ(loop.size() % 2, 0U) << "piece " << k << " has an odd boundary of " << loop.size();
    const double a = loop_area(loop);
    EXPECT_GT(a * whole_area, 0.0) << "piece " << k << " is turned over";
    area += a;
    EXPECT_LE(sp.piece_cost[k], max_quads) << "piece " << k << " was left above the bound";
    for (const BoundaryNode& b : loop)
      if (is_cut_node(b.cls)) cut_nodes.insert({b.cls.tag, b.cls.t});
  }
  EXPECT_NEAR(area, whole_area, 1e-9 * std::abs(whole_area));
  // Every cut node is shared by the two pieces on either side of its cut.
  std::size_t cut_total = 0;
  for (const int n : sp.cut_segments) cut_total += static_cast<std::size_t>(n - 1);
  EXPECT_EQ(cut_nodes.size(), cut_total);

  // The same pieces again (deterministic).
  const SubPatches again = decompose_patch(model, tag, curves, field, max_quads);
  ASSERT_EQ(again.pieces.size(), sp.pieces.size());
  for (std::size_t k = 0; k < sp.pieces.size(); ++k) {
    ASSERT_EQ(again.pieces[k][0].size(), sp.pieces[k][0].size());
    for (std::size_t i = 0; i < sp.pieces[k][0].size(); ++i)
      EXPECT_EQ(again.pieces[k][0][i].uv, sp.pieces[k][0][i].uv);
  }

  // Each piece's background, then one mesh: valid, the patch's boundary, no cut node left.
  std::vector<Mesh> meshes;
  for (const auto& piece : sp.pieces) {
    meshes.push_back(mesh_patch_loops(model, tag, piece, field));
    meshes.back().compact();
    EXPECT_TRUE(validate(meshes.back()).ok()) << validate(meshes.back()).summary();
  }
  std::vector<int> former;
  const Mesh m = stitch_pieces(std::move(meshes), tag, &former);
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  std::size_t whole_segments = 0;
  for (const auto& l : whole) whole_segments += l.size();
  EXPECT_EQ(static_cast<std::size_t>(boundary_edges(m)), whole_segments);
  EXPECT_EQ(former.size(), cut_total);
  for (const int u : former) {
    EXPECT_EQ(m.cls(NodeH(u)).kind, NodeKind::Surface);
    EXPECT_FALSE(m.is_boundary(NodeH(u)));
  }
  m.for_each_face([&](FaceH f) { EXPECT_GT(face_area_uv(m, f), 0.0) << "face " << f.idx; });
}

TEST(SubPatches, SquareIsCutIntoEvenPiecesThatTileIt) {
  const CadModel model = test::unit_square();
  check_decomposition(model, *test::isotropic_metric(0.02), 600.0, 4);
}

TEST(SubPatches, AnisotropicMetricCutsStayEvenAndTile) {
  const CadModel model = test::unit_square();
  check_decomposition(model, *test::rotated_metric(0.01, 0.08, 0.5), 300.0, 4);
}

TEST(SubPatches, SeamCylinderKeepsItsSeamSidesApart) {
  // The seam's two sides are the same CAD nodes at different (u,v): the stitch must not
  // merge them (the stitched mesh keeps the patch's whole boundary, seam twice).
  const CadModel model = test::seam_cylinder(1.0, 2.0);
  check_decomposition(model, *test::isotropic_metric(0.05), 800.0, 2);
}

TEST(SubPatches, NotCutWithAHoleOrBelowTheBound) {
  const auto field = test::isotropic_metric(0.02);
  const CadModel holed = test::rectangle(1.0, 1.0, true);
  const CurveSet c1 = discretise_curves(holed, *field);
  const SubPatches a = decompose_patch(holed, holed.patches[0].tag, c1, *field, 100.0);
  ASSERT_EQ(a.pieces.size(), 1U);
  EXPECT_EQ(a.pieces[0].size(), holed.patches[0].loops.size());
  EXPECT_TRUE(a.cut_segments.empty());
  const CadModel square = test::unit_square();
  const CurveSet c2 = discretise_curves(square, *field);
  EXPECT_EQ(decompose_patch(square, square.patches[0].tag, c2, *field, 0.0).pieces.size(), 1U);
  EXPECT_EQ(decompose_patch(square, square.patches[0].tag, c2, *field, 1e6).pieces.size(), 1U);
}

}  // namespace
}  // namespace aniquad
