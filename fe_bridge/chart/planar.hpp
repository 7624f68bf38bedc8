#pragma once
// Planar patches of plain meshes (a user's triangles, an output file): a best-fit plane chart
// gives them the (u,v) space and the parametric metric M = Jᵀ M3D J the algorithms work in.
#include <map>
#include <span>
#include <vector>

#include "mesher/core/mesh.hpp"
#include "mesher/core/metric_field.hpp"
#include "mesher/core/output_mesh.hpp"
#include "mesher/core/patch_metric.hpp"
#include "mesher/core/quality.hpp"

namespace aniquad {

struct PlanarChart {
  Vec3 origin = Vec3::Zero();
  Vec3 e1 = Vec3::UnitX(), e2 = Vec3::UnitY(), normal = Vec3::UnitZ();
  double max_deviation = 0.0;  ///< largest distance of a fitted point from the plane
  double extent = 0.0;         ///< largest distance of a fitted point from the origin
  [[nodiscard]] Vec2 to_uv(const Vec3& x) const { return {(x - origin).dot(e1), (x - origin).dot(e2)}; }
  [[nodiscard]] Vec3 to_xyz(const Vec2& uv) const { return origin + uv.x() * e1 + uv.y() * e2; }
  [[nodiscard]] bool is_planar(double rel_tol = 1e-6) const {
    return max_deviation <= rel_tol * std::max(extent, 1e-300);
  }
};

/// Least-squares plane through the points (principal axes); e1 × e2 = normal. When
/// `normal_hint` is non-zero the normal is turned to agree with it.
[[nodiscard]] PlanarChart fit_plane(std::span<const Vec3> pts, const Vec3& normal_hint = Vec3::Zero());

/// The PatchMetric of a planar chart: xyz = chart point, M = Jᵀ M3D J with J = [e1 e2].
class PlanarMetric final : public PatchMetric {
 public:
  PlanarMetric(const PlanarChart& chart, const MetricField& field) : chart_(chart), field_(field) {}
  void eval(const Vec2& uv, Vec3* xyz, Mat2* M) const override;

 private:
  PlanarChart chart_;
  const MetricField& field_;
};

/// One patch of a plain mesh (triangles and/or quads given by global node ids) as a Mesh in
/// the chart's (u,v): nodes on the patch boundary are classified NodeKind::Curve (tag = the
/// patch, t = the node's given id), faces turned counter-clockwise in (u,v). local2global maps the Mesh's nodes to
/// the given ids. Throws std::invalid_argument naming the patch on a non-manifold patch.
struct ChartedPatch {
  Mesh mesh;
  std::vector<std::int64_t> local2global;
  bool flipped = false;  ///< faces were reversed to be CCW in (u,v)
};
[[nodiscard]] ChartedPatch chart_patch(int patch, std::span<const Vec3> nodes,
                                       std::span<const std::vector<std::int64_t>> faces,
                                       const PlanarChart& chart, const PatchMetric& metric);

/// The common tail of chart_patch / chart_on_cad: faces (local node ids into `nodes`) turned
/// counter-clockwise in (u,v) when their total signed area is negative, the Mesh built, its
/// boundary nodes classified NodeKind::Curve (tag = patch, t = local2global's id). With refuse_folds a face whose
/// (u,v) area has the other sign throws std::invalid_argument naming the patch and the face;
/// a non-manifold patch throws naming the patch.
[[nodiscard]] ChartedPatch make_charted_patch(int patch, std::vector<NodeData> nodes,
                                              std::vector<std::vector<NodeH>> faces,
                                              std::vector<std::int64_t> local2global, bool refuse_folds);

/// The faces of an output mesh (quads, then triangles) by patch tag, ascending.
[[nodiscard]] std::map<int, std::vector<std::vector<std::int64_t>>> faces_by_patch(const OutputMesh& m);

}  // namespace aniquad
