#pragma once
// Worst-element repair of a mixed or all-quad mesh (beyond the paper's §3.6): the free nodes of
// the faces whose score — the smallest of their metric corner sines (quality.hpp's scaled
// Jacobian) and of their edges' metric lengths / 0.4 — is below a target are moved to maximise
// the smallest score of their star, by a compass search in the node's metric space (the length
// term keeps an edge from collapsing, which the corner sines alone do not see). The objective never
// decreases, so the mesh's worst element never gets worse; each step keeps every face strictly convex.
// Boundary nodes never move.
#include "mesher/smt/local_ops.hpp"

namespace aniquad::smt {

struct UntangleOptions {
  double target = 0.5;  ///< faces with a smallest corner sine below this are worked on
  int rounds = 4;       ///< sweeps over the bad faces (each re-collects them)
  int max_steps = 40;   ///< compass steps per node and round
  double cap = 1.0;     ///< a node stops once its star's smallest sine reaches this
};

struct UntangleResult {
  int moves = 0;            ///< nodes moved
  double min_before = 1.0;  ///< smallest corner sine over all faces, before and after
  double min_after = 1.0;
};

/// The smallest metric corner sine of n's star with n at p (each corner in its node's metric;
/// n keeps its current metric).
[[nodiscard]] double star_min_sine(const Mesh& m, NodeH n, const Vec2& p);

/// Moves n to raise its star's smallest corner sine (compass search, at most max_steps steps).
/// True when it moved.
bool maximise_min_sine(Ctx& c, NodeH n, int max_steps, double cap);

/// Repairs the faces below opt.target. O(number of bad faces · valence · max_steps) per round.
UntangleResult untangle(Ctx& c, const UntangleOptions& opt);

}  // namespace aniquad::smt
