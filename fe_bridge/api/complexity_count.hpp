#pragma once
// --complexity N asks for N quads. The metric holds N (adapt::build_metric counts after the
// gradation); the SMT's quads average 0.9–1.1 metric units of area, so a job off by more than
// a tolerance runs once more in the metric scaled by N / quads (ScaledMetric), and the nearer
// of the two meshes is kept. Used by the mesh and adapt commands (run_mesh) and by the
// adaptive loop of the API.
#include <cmath>

namespace aniquad {

/// The factor the metric is scaled by when `quads` are off `asked` by more than the fraction
/// `tol`; 1 when within (or tol ≤ 0, or no quads).
[[nodiscard]] inline double complexity_correction(double asked, double quads, double tol) {
  if (!(tol > 0.0) || !(quads > 0.0) || !(asked > 0.0)) return 1.0;
  return std::abs(quads / asked - 1.0) > tol ? asked / quads : 1.0;
}

/// Whether the mesh made in the scaled metric replaces the first: nearer N, and complete
/// unless the first was not either.
[[nodiscard]] inline bool keep_scaled(double asked, double first_quads, bool first_done, double second_quads,
                                      bool second_done) {
  return std::abs(second_quads - asked) < std::abs(first_quads - asked) && (second_done || !first_done);
}

}  // namespace aniquad
