#pragma once
// Guarded local optimisation of node positions in the metric (beyond the paper's §3.6, whose
// global smoothing is not specified): a node is moved to the best of a few candidate targets
// (area-weighted centroid, metric unit-length springs, isoparametric quad target, and half
// steps towards them) by a local energy of its star measured in the node metrics:
//   E = Σ corners (cos θ − cos θ*)²  +  w_len · Σ edges at the node (log l)²,
// θ* = 90° at quad corners, 60° at triangle corners (eqs. A4, A5 for l and θ). A move must keep
// every face strictly convex and may not lower the smallest corner sine of the star below
// min(its current value, opt floor): the mesh's worst element never gets worse.
#include "mesher/smt/local_ops.hpp"

namespace aniquad::smt {

struct StarEval {
  double energy = 0.0;
  double min_sine = 1.0;  ///< smallest metric corner sine over the star's faces
};

/// E and the smallest corner sine of n's star with n at p (each corner in its node's metric;
/// n keeps its current metric).
[[nodiscard]] StarEval star_eval(const Mesh& m, NodeH n, const Vec2& p, double w_len);

struct OptimizeOptions {
  double w_len = 2.0;       ///< weight of the length term of E
  double sine_floor = 0.5;  ///< a move may lower the star's min sine to this, never below
};

/// Moves n to the best candidate when it lowers E under the guard. True when it moved.
bool optimize_node(Ctx& c, NodeH n, const OptimizeOptions& o);

}  // namespace aniquad::smt
