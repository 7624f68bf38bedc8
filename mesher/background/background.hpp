#pragma once
// The background triangulation of every patch, conforming to the metric (README "Architecture"):
// curves discretised once from the metric, a global parity solve so that every patch boundary
// has an even number of segments, then per patch an initial triangulation of the boundary
// nodes in (u,v) remeshed by aniquad's own metric-driven remesher (remesh.hpp).
#include <map>
#include <span>
#include <string>
#include <vector>

#include "mesher/background/curves.hpp"
#include "mesher/background/parity.hpp"
#include "mesher/background/remesh.hpp"
#include "mesher/core/cad_model.hpp"
#include "mesher/core/mesh.hpp"
#include "mesher/core/metric_field.hpp"

namespace aniquad {

struct BackgroundOptions {
  CurveOptions curves;
  ParityOptions parity;
  bg::RemeshOptions remesh;
  bool solve_parity = true;  ///< false: leave odd patches odd (for comparisons only)
  /// Curve tag → at least this many segments before the parity solve (the surface repair's,
  /// for faces smaller than the size, whose curves the metric alone gives one segment each).
  std::map<int, int> min_segments;
};

struct PatchMesh {
  int patch = -1;
  Mesh mesh;
};

/// CPU seconds of the calling thread per stage (robust to a loaded machine), and the wall time.
struct BackgroundSeconds {
  double curves = 0.0;  ///< metric lengths and node placement (parity excluded)
  double parity = 0.0;
  double initial = 0.0;  ///< boundary-only triangulations
  double refine = 0.0;   ///< remesher: split phase
  double improve = 0.0;  ///< remesher: collapse / swap / smooth phase
  double to_mesh = 0.0;  ///< conversion to aniquad::Mesh
  double total = 0.0;    ///< CPU, all stages
  double wall = 0.0;     ///< wall-clock seconds of mesh_background
};

struct CurveSet {
  std::vector<CurveDiscretisation> curves;  ///< in the model's curve order
  std::vector<int> parity_added;            ///< tags of the curves that got one more segment
  bool parity_exact = true;
  int parity_null_dim = 0;
  std::vector<std::string> warnings;
};

struct BackgroundResult {
  std::vector<PatchMesh> patches;  ///< in the model's patch order
  CurveSet curves;
  long n_triangles = 0;
  long n_nodes = 0;        ///< summed over patches (shared curve nodes counted per patch)
  bg::RemeshStats remesh;  ///< summed over patches
  BackgroundSeconds seconds;
  std::vector<std::string> warnings;
};

/// One boundary node of a patch, before it enters the remesher's store.
struct BoundaryNode {
  Vec2 uv;
  Vec3 xyz;
  Classification cls;
  int pole_free = -1;  ///< a pole: the (u,v) coordinate along which its degenerate curve runs
};

/// Discretises every curve of the model from the metric and solves the global parity.
/// Throws std::runtime_error naming the patch when one cannot be made even.
/// `seconds` (optional) receives the curve and parity times.
[[nodiscard]] CurveSet discretise_curves(const CadModel& model, const MetricField& field,
                                         const BackgroundOptions& opt = {},
                                         BackgroundSeconds* seconds = nullptr);

/// The metric-conforming triangulation of one patch whose curves are discretised in `curves`.
/// Boundary nodes: NodeKind::Vertex (point tag) at curve ends, NodeKind::Curve (tag, t)
/// elsewhere, uv from CurveGeometry::uv_on (seam side from the loop's `which`).
/// Degenerate curves (a cone apex, a sphere pole: a side of the (u,v) rectangle at one 3D
/// point) give ONE node, a pole: NodeKind::Vertex on the curve's point, at the middle of the
/// curve's pcurve in (u,v), xyz the point, metric the mean of its neighbours' (the pull-back
/// is singular there). The neighbouring boundary segments join the pole directly, so the
/// degenerate curve adds no boundary segment (and takes no part in the parity solve), no
/// triangle has two nodes at the apex, and the assembled mesh has one node there. Near the
/// pole the remesher measures lengths and shapes from the pole "seen from" the other end
/// (TriStore::seen_from) and a last pass swaps away triangles folded on the surface.
/// Throws std::runtime_error naming the patch on a broken boundary.
[[nodiscard]] Mesh mesh_patch(const CadModel& model, int patch_tag, const CurveSet& curves,
                              const MetricField& field, const BackgroundOptions& opt = {},
                              bg::RemeshStats* stats = nullptr, BackgroundSeconds* seconds = nullptr);

/// The boundary nodes of a patch whose curves are discretised in `curves`, loop by loop in the
/// model's loop order (mesh_patch's; poles as described there). Throws std::runtime_error
/// naming the patch on a broken boundary.
[[nodiscard]] std::vector<std::vector<BoundaryNode>> patch_boundary(const CadModel& model, int patch_tag,
                                                                    const CurveSet& curves);

/// mesh_patch on boundary loops at hand (patch_boundary's, or a sub-patch's: subpatch.hpp),
/// the surface and (u,v) chart of patch `patch_tag`.
[[nodiscard]] Mesh mesh_patch_loops(const CadModel& model, int patch_tag,
                                    std::span<const std::vector<BoundaryNode>> loops,
                                    const MetricField& field, const BackgroundOptions& opt = {},
                                    bg::RemeshStats* stats = nullptr, BackgroundSeconds* seconds = nullptr);

/// Everything: curves, parity, every patch.
[[nodiscard]] BackgroundResult mesh_background(const CadModel& model, const MetricField& field,
                                               const BackgroundOptions& opt = {});

}  // namespace aniquad
