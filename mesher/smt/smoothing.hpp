#pragma once
// The local smoothing schemes of §3.5.2: floating node (eqs. 2–5), row node (eqs. 6–9),
// anisotropic area-weighted (eq. 10), applied in the paper's order (i)–(iv).
#include <vector>

#include "mesher/smt/local_ops.hpp"

namespace aniquad::smt {

/// Floating node NI of quad (NI, NJ, NK, NL) (CCW from NI): the target position of eq. 5,
/// measured in the metric at NI (the vectors are mapped by M^(1/2), as in eq. 7).
[[nodiscard]] Vec2 floating_target(const Mesh& m, NodeH ni, FaceH quad, double omega);

/// Row node NI whose two quads share the edge NI–NJ: the target P_I + (Δl + ΔC)/2 (eqs. 6–9;
/// the paper's "averaging the two adjustments").
[[nodiscard]] Vec2 row_target(const Mesh& m, NodeH ni, NodeH nj, FaceH q1, FaceH q2);

/// Eq. 10 with metric areas A_i·sqrt(det M̄_i) (M̄_i the mean metric of element i).
[[nodiscard]] Vec2 area_target(const Mesh& m, NodeH n);

enum class NodeRole : std::uint8_t { Fixed, Floating, Row, Other };
struct RoleInfo {
  NodeRole role = NodeRole::Other;
  FaceH q1, q2;
  NodeH j;  ///< row node: the far end of the shared edge
};
[[nodiscard]] RoleInfo node_role(const Mesh& m, NodeH n);

/// The smallest corner sine of n's star with n at p, every corner measured in the metric at n
/// (the guard of smooth_node when SmtOptions::guarded_smoothing).
[[nodiscard]] double star_quality(const Mesh& m, NodeH n, const Vec2& p);

/// Smooths one node by its role; a move that would invert an element is undone and redone
/// area-weighted; if that inverts too the node stays. Returns true when it moved.
bool smooth_node(Ctx& c, NodeH n, NodeRole as);

/// The paper's order (i)–(iv) around a new quad, opt.smoothing_passes times. Appends every
/// node that moved to `moved`.
void local_smoothing(Ctx& c, FaceH quad, std::vector<NodeH>& moved);

}  // namespace aniquad::smt
