#pragma once
// Fold repair on the surface (beyond the paper): the SMT's guards work in (u,v), where a quad
// can be convex and still fold on the surface (near a pole, on a face more curved than the
// size). The free nodes of the given faces are moved, by a compass search in the node's
// metric, to raise the smallest corner sine of their star measured on the surface (each corner
// triangle's normal against the surface normal, surface_check.hpp's test; an edge of metric
// length l counts as a corner of sine l / 0.4, so collapsed edges open too), keeping every face
// convex in (u,v) and no edge collapsing (Star::valid_with). Boundary nodes never move.
#include <span>

#include "mesher/core/surface.hpp"
#include "mesher/smt/local_ops.hpp"

namespace aniquad::smt {

/// Works on the faces listed (indices into the mesh) for a few rounds. Returns the number of
/// node moves. O(faces · valence · steps) surface evaluations.
int untangle_on_surface(Ctx& c, const Surface& surface, std::span<const int> faces);

}  // namespace aniquad::smt
