#pragma once
// Internal to the Gmsh adapter: the boundary loops of one surface patch, derived from the
// curves' (u,v) images, since Gmsh's getBoundary signs are not an induced orientation.
#include <map>
#include <memory>
#include <vector>

#include "mesher/core/cad_model.hpp"
#include "mesher/gmsh/gmsh_entities.hpp"

namespace aniquad::gmsh_detail {

/// Chains the boundary curves of `patch` (tag, uv bounds and periodicity already set) into
/// closed loops in (u,v), outer loop first and counter-clockwise, holes clockwise; a seam is
/// used twice, which = 0 on its u_min (v_min) side and 1 on the other. Records on each curve
/// how it lies on the patch (seam side swap, end-point shifts across the period).
/// Curves are joined where their (u,v) ends meet (within 1e-6 of the box), else a whole
/// period apart (the curve is moved by it), else where their 3D ends meet within the model's
/// tolerance `gap3d` (a file's vertex tolerance: the (u,v) end is snapped onto its neighbour's).
/// Throws GmshError naming the source and the surface when the curves do not close.
[[nodiscard]] std::vector<std::vector<CurveUse>> derive_loops(
    const ModelHandle& model, const PatchInfo& patch, const std::map<int, std::shared_ptr<GmshCurve>>& curves,
    double gap3d);

}  // namespace aniquad::gmsh_detail
