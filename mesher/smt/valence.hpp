#pragma once
// Valence clean-up of a quad mesh by edge rotation (beyond the paper's §3.6 patterns; the
// quad "edge swap" of topological improvement procedures): the edge a–b shared by two quads
// is replaced by one of the two other diagonals of their hexagon, when that lowers the sum of
// squared valence deviations of the six nodes. Interior nodes want valence 4; a boundary node
// wants round(θ/90°) + 1 edges (θ its metric boundary angle, at least one quad). Both new
// quads must be strictly convex and keep a smallest metric corner sine of at least
// opt.min_sine; the patch boundary never changes.
//
//   q1d ── q1c        q1d ── q1c
//    |  Q1  |          |    / |
//    a ──── b   ==>    a   /  b      (diagonal q1c–q2c; the other: q1d–q2d)
//    |  Q2  |          |  /   |      inverse: rotation of the new edge the other way
//   q2c ── q2d        q2c ── q2d
#include "mesher/smt/local_ops.hpp"

namespace aniquad::smt {

struct RotateOptions {
  int sweeps = 4;         ///< sweeps over the edges (stops early when one changes nothing)
  double min_sine = 0.3;  ///< smallest metric corner sine allowed in a new quad
};

/// Rotates edges while that helps (edge index order, deterministic). Returns the number done.
int rotate_edges(Ctx& c, const RotateOptions& opt);

}  // namespace aniquad::smt
