#pragma once
// The fold rule of every mesh operation (the core's and the SMT's): a face is kept only when
// it is strictly convex in (u,v), by a margin that rounding cannot fake.
#include "mesher/core/mesh.hpp"

namespace aniquad {

/// Corners flatter than this (sine of the turn) count as not convex.
inline constexpr double kMinTurnSine = 1e-9;

/// No edge of a face shorter than this fraction of its nodes' largest (u,v) coordinate
/// magnitude: the floating-point floor of the turn test (turns are then exact to ~1e-7). 1e-7
/// was too coarse: on the cylinder at 1.3M quads, where the (u,v) coordinates are large
/// against the elements, it blocked the fallback (18 triangles left).
inline constexpr double kMinEdgeRel = 1e-9;

/// Strictly convex polygon of k (3 or 4) positions: every corner turns left, by more than
/// kMinTurnSine, and no edge is shorter than kMinEdgeRel of the largest coordinate magnitude.
[[nodiscard]] bool is_convex(const Vec2* p, int k);

}  // namespace aniquad
