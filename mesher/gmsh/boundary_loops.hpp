#pragma once
// Internal to the Gmsh adapter: the boundary loops of one surface patch, derived from the
// curves' (u,v) images, since Gmsh's getBoundary signs are not an induced orientation.
#include <map>
#include <memory>
#include <vector>

#include "mesher/core/cad_model.hpp"
#include "mesher/gmsh/gmsh_entities.hpp"

namespace aniquad::gmsh_detail {

/// A collapsed side of a patch without a curve in the file (derive_loops): a degenerate curve
/// the loader adds to the model.
struct PoleSide {
  int tag = -1;
  int patch = -1;  ///< the patch whose side it is
  Vec2 a, b;       ///< its (u,v) ends, from t = 0 to t = 1
  Vec3 x;          ///< the one 3D point
};

/// Chains the boundary curves of `patch` (tag, uv bounds and periodicity already set) into
/// closed loops in (u,v), outer loop first and counter-clockwise, holes clockwise; a seam is
/// used twice, which = 0 on its u_min (v_min) side and 1 on the other. Records on each curve
/// how it lies on the patch (seam side swap, end-point shifts across the period).
/// Curves are joined where their (u,v) ends meet (within 1e-6 of the box), else a whole
/// period apart (the curve is moved by it), else where their 3D ends meet within the model's
/// tolerance `gap3d` (a file's vertex tolerance: the (u,v) end is snapped onto its neighbour's).
/// Where no curve continues a loop, a straight (u,v) segment to a curve's end (or the loop's
/// start) along which the surface stays at one 3D point is a collapsed side the file has no
/// curve for: it becomes a degenerate curve of its own, tag `next_tag` (then incremented),
/// appended to `poles` (OCC's Axis_of_bearing.brep read with its faces sewn: a sphere whose
/// loop is its seam alone).
/// Throws GmshError naming the source and the surface when the curves do not close.
[[nodiscard]] std::vector<std::vector<CurveUse>> derive_loops(
    const ModelHandle& model, const PatchInfo& patch, const std::map<int, std::shared_ptr<GmshCurve>>& curves,
    double gap3d, int& next_tag, std::vector<PoleSide>& poles);

}  // namespace aniquad::gmsh_detail
