#pragma once
// The initial triangulation of a patch's (u,v) domain from its boundary nodes only:
// incremental Delaunay (Lawson flips) inside a super-triangle, boundary recovery by edge
// swaps (Sloan 1993), then removal of the triangles outside the loops.
#include <vector>

#include "mesher/background/tri_store.hpp"

namespace aniquad::bg {

/// The store holds exactly the boundary vertices (fixed) and no triangle. loops[k] lists
/// vertex ids around loop k, the domain on the left (outer loop CCW, holes CW). On return the
/// store triangulates the domain, using only those vertices; boundary edges have no neighbour.
/// Throws std::runtime_error naming `what` (the patch) when two boundary nodes coincide, a
/// boundary segment passes through a node, recovery fails, or the loops enclose no region.
void triangulate_loops(TriStore& s, const std::vector<std::vector<int>>& loops, const std::string& what);

}  // namespace aniquad::bg
