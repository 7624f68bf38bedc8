#pragma once
// Curved patches of plain meshes (a user's triangles, an output file) on their CAD surface:
// each node's (u,v) recovered by a closest-point search on the patch's Surface, the patch cut
// open along a periodic seam, so the algorithms work in the same (u,v) space as `aniquad mesh`.
#include <functional>
#include <span>
#include <vector>

#include "fe_bridge/chart/planar.hpp"
#include "mesher/core/cad_model.hpp"

namespace aniquad {

struct UvRecoveryOptions {
  int grid = 24;            ///< samples per direction of the first guesses (a finer grid retries misses)
  double tolerance = 1e-6;  ///< largest distance of a node from its surface, relative to the patch size
  int max_iterations = 30;  ///< Gauss–Newton steps per node
};

/// (u,v) of each point on patch `patch`: the closest point r(u,v), by Gauss–Newton on
/// |r(u,v) − x|² from the nearest sample of a grid over the patch's (u,v) box (u and v kept
/// in the box; a periodic direction wrapped into it). O(n·grid² + n·iterations) evaluations,
/// batched. Throws std::invalid_argument naming the patch, the point and its distance when a
/// point lies farther than the tolerance from the surface.
[[nodiscard]] std::vector<Vec2> recover_uv(const PatchInfo& patch, std::span<const Vec3> points,
                                           const UvRecoveryOptions& opt = {});

/// The 3D metric of a node (global id, coordinates), from which its parametric metric
/// M = Jᵀ M3D J is made with J = [r_u r_v] at its recovered (u,v).
using NodeMetric3 = std::function<Mat3(std::int64_t node, const Vec3& xyz)>;

/// One patch of a plain mesh (faces by global node ids into `nodes`) as a Mesh in its CAD
/// (u,v). On a periodic patch every face takes the copy of each node on its own side of the
/// seam (the node farthest from the seam decides), so a node on the seam appears twice and
/// the seam becomes two boundary curves, as in the background stage; local2global maps both
/// copies to the node. Boundary nodes are classified NodeKind::Curve (tag = patch), faces
/// turned counter-clockwise in (u,v) (flipped says so). Throws std::invalid_argument naming
/// the patch: a node off the surface, with refuse_folds a face folded in (u,v) against the
/// others (for measuring a mesh, folds are inverted elements to count), a non-manifold patch.
[[nodiscard]] ChartedPatch chart_on_cad(const PatchInfo& patch, std::span<const Vec3> nodes,
                                        std::span<const std::vector<std::int64_t>> faces,
                                        const NodeMetric3& metric3, bool refuse_folds,
                                        const UvRecoveryOptions& opt = {});

}  // namespace aniquad
