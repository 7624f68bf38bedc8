#pragma once
// Second-order (9-node) quads on the CAD surface: a node in the middle of every edge and one at
// the centre of every quad, placed on the surface.
//
//   curve edge   the point halfway along its CAD curve (arc length): one node per curve edge,
//                numbered globally, so both patches of a shared curve (and both sides of a seam)
//                use the same node;
//   inner edge   the point of the patch surface halfway (in 3D arc length) along the edge's
//                straight line in (u,v); at a pole the pole's collapsed coordinate is the other
//                end's, so the edge runs along a meridian;
//   centre       the surface point at the (u,v) of the Coons patch of the four edge middles,
//                (sum of edge middles)/2 − (sum of corners)/4.
//
// Each curved quad is then checked on the surface: the Jacobian of its biquadratic map, at the
// 3×3 Gauss points, against the surface normal there must be positive. A quad that fails gets
// its inner edges straightened (their middles on the chords, its centre the Coons point of its
// edges); one still failing is reported (CurvedDefect) and makes the run partial.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "mesher/core/cad_model.hpp"
#include "mesher/core/mesh.hpp"

namespace aniquad {

/// A quad whose curved geometry is folded on the surface (or was, until straightened).
struct CurvedDefect {
  int patch = -1;
  std::int64_t quad = -1;     ///< the patch's face index (its quads, face order: a full-quad patch's faces)
  Vec3 at = Vec3::Zero();     ///< the Gauss point with the smallest Jacobian
  double jacobian = 0.0;      ///< that Jacobian, relative to the quad's size (< 0: folded)
  bool straightened = false;  ///< folded as placed, valid once its inner edges were straightened
  // (patch −1: an entry counting one straightened curve edge)
};

/// The defects of an elevation done twice (the second with `n_curve_edges` curve edges
/// straightened): every quad folded as first placed, marked straightened unless the second pass
/// still finds it folded, plus one entry (patch −1) per straightened curve edge.
[[nodiscard]] std::vector<CurvedDefect> merge_passes(const std::vector<CurvedDefect>& first,
                                                     const std::vector<CurvedDefect>& second,
                                                     std::size_t n_curve_edges);

/// The area of a 9-node quad (VTK order) by 4×4 Gauss quadrature of |x_s × x_t|.
[[nodiscard]] double quad9_area(const std::array<Vec3, 9>& x);

/// The point halfway along a curve between parameters t0 and t1, by arc length.
[[nodiscard]] Vec3 curve_midpoint(const CurveGeometry& c, double t0, double t1);

/// The inner edges (two faces) with a quad on at least one side, in index order: the edges
/// that get a patch's own middle node.
[[nodiscard]] std::vector<EdgeH> order2_inner_edges(const Mesh& m);

/// The curve edges' middle nodes, shared by every patch: ids first_id + k for edge k of the
/// numbering's edges() (a, b: its global end nodes).
struct CurveEdgeMiddles {
  std::int64_t first_id = 0;
  std::vector<std::array<std::int64_t, 2>> ends;
  std::vector<int> curve;
  std::vector<Vec3> xyz;
  std::vector<std::size_t> straight;  ///< edges whose middle is on the chord (second pass), ascending
};

/// One patch's second-order nodes. `gid`: global id of every mesh node (by index). New nodes
/// get ids from `first_id` on (the middles of order2_inner_edges, then one centre per quad in
/// face order); their coordinates are appended to `xyz`. Returns, per quad in face order, the
/// ids of its edge middles (edge i from face node i to i+1) and of its centre. The curve edges
/// of the quads still folded once their inner edges are straight go to `want_straight` (indices
/// into curve_middles): the caller straightens them on every patch and elevates again.
[[nodiscard]] std::vector<std::array<std::int64_t, 5>> elevate_patch(
    const Mesh& m, const PatchInfo& patch, std::span<const std::int64_t> gid,
    const CurveEdgeMiddles& curve_middles, std::int64_t first_id,
    std::int64_t first_quad,  // added to CurvedDefect::quad
    std::vector<Vec3>& xyz, std::vector<CurvedDefect>* defects, std::vector<std::size_t>* want_straight);

}  // namespace aniquad
