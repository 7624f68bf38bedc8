#pragma once
// A metric from the geometry itself (no prior solution): sizes from the surface's principal
// curvatures under a chord tolerance. Along a principal direction of curvature κ the chord of
// length h deviates from the surface by about h²κ/8, so h = √(8 D / |κ|) keeps it within D
// (`--hausd D`, Mmg's name for the same control), bounded to [h_min, h_max]; flat directions
// get h_max. The normal direction gets h_max too (the surface metric Jᵀ M3D J does not see it).
#include "mesher/core/surface.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::adapt {

struct CurvatureMetricOptions {
  double hausd = 0.0;  ///< chord tolerance D (> 0)
  double h_min = 0.0;  ///< smallest size (> 0)
  double h_max = 0.0;  ///< largest size (≥ h_min)
};

/// Principal curvatures and unit directions at a point of a surface: |k1| ≥ |k2|, d1 ⟂ d2 ⟂ n.
struct Curvature {
  double k1 = 0.0, k2 = 0.0;
  Vec3 d1 = Vec3::UnitX(), d2 = Vec3::UnitY(), n = Vec3::UnitZ();
};

/// From the first and second fundamental forms at uv, the second derivatives by central
/// differences of r_u, r_v (one-sided at the edges of the box [uv_min, uv_max]). Where the
/// chart is singular (a pole: r_u × r_v = 0) the point is moved 1e-3 of the box towards its
/// centre first.
[[nodiscard]] Curvature principal_curvatures(const Surface& s, Vec2 uv, const Vec2& uv_min,
                                             const Vec2& uv_max);

/// M3D = d1 d1ᵀ / h1² + d2 d2ᵀ / h2² + n nᵀ / h_max², hᵢ = clamp(√(8 D / |κᵢ|), h_min, h_max).
/// Throws std::invalid_argument naming an option that is not finite and positive.
[[nodiscard]] Mat3 curvature_metric(const Curvature& c, const CurvatureMetricOptions& opt);

}  // namespace aniquad::adapt
