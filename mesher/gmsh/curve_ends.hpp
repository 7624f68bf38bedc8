#pragma once
// Which CAD points a curve ends on (the Gmsh adapter's model extraction; no Gmsh call).
#include <string>
#include <utility>
#include <vector>

#include "mesher/core/cad_model.hpp"

namespace aniquad::gmsh_detail {

/// The CAD points at a curve's start r(t_min) = front and end r(t_max) = back: of the points
/// Gmsh gives as its boundary (`down`), the nearest to each end within tol (-1: none, a closed
/// curve without a point). A curve with a point at one end and none at the other has no
/// numbering of its nodes (its last node would take another curve's number): a GmshError
/// naming the curve (`ctx`), the end, and how far the nearest of its points is.
[[nodiscard]] std::pair<int, int> curve_end_points(const std::vector<PointInfo>& points,
                                                   const std::vector<int>& down, const Vec3& front,
                                                   const Vec3& back, double tol, const std::string& ctx);

}  // namespace aniquad::gmsh_detail
