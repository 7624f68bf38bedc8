#pragma once
// Metric algebra: SPD tensors M = Σ eᵢeᵢᵀ/hᵢ², lengths and angles measured in them
// (the paper's Appendix A), intersection, interpolation, the surface metric and the H-value.
#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "mesher/core/types.hpp"

namespace aniquad::metric {

/// Eigen-decomposition of a symmetric matrix: values ascending, vectors as columns.
struct Eig2 {
  Vec2 values;
  Mat2 vectors;
};
struct Eig3 {
  Vec3 values;
  Mat3 vectors;
};
[[nodiscard]] Eig2 eig(const Mat2& M);
[[nodiscard]] Eig3 eig(const Mat3& M);

/// M = e₁e₁ᵀ/h₁² + e₂e₂ᵀ/h₂² with e₂ ⟂ e₁ (e1 need not be unit). Throws if h ≤ 0.
[[nodiscard]] Mat2 from_sizes(const Vec2& e1, double h1, double h2);
/// M = Σ eᵢeᵢᵀ/hᵢ², eᵢ the (orthonormalised) columns of E. Throws if any h ≤ 0.
[[nodiscard]] Mat3 from_sizes(const Mat3& E, const Vec3& h);
/// Isotropic metric I/h².
[[nodiscard]] Mat3 isotropic(double h);

[[nodiscard]] bool is_spd(const Mat2& M);
[[nodiscard]] bool is_spd(const Mat3& M);

/// Matrix functions of an SPD matrix through its eigen-decomposition.
[[nodiscard]] Mat2 sqrt(const Mat2& M);      ///< M^(1/2)  (eq. 7)
[[nodiscard]] Mat2 inv_sqrt(const Mat2& M);  ///< M^(-1/2) (eq. 8b)
[[nodiscard]] Mat2 log(const Mat2& M);
[[nodiscard]] Mat2 exp(const Mat2& S);  ///< S symmetric
[[nodiscard]] Mat3 sqrt(const Mat3& M);
[[nodiscard]] Mat3 inv_sqrt(const Mat3& M);
[[nodiscard]] Mat3 log(const Mat3& M);
[[nodiscard]] Mat3 exp(const Mat3& S);

/// Intersection by simultaneous reduction: the largest metric (smallest sizes) contained in
/// both unit balls' intersection, exact along the common eigenbasis.
[[nodiscard]] Mat2 intersect(const Mat2& A, const Mat2& B);
[[nodiscard]] Mat3 intersect(const Mat3& A, const Mat3& B);

/// Log-Euclidean interpolation exp(Σ wᵢ log Mᵢ) / Σ wᵢ normalisation of the weights.
[[nodiscard]] Mat2 interpolate(std::span<const Mat2> Ms, std::span<const double> w);
[[nodiscard]] Mat3 interpolate(std::span<const Mat3> Ms, std::span<const double> w);

/// Metric length of the vector d in the constant metric M: sqrt(dᵀ M d) (eq. A4).
[[nodiscard]] inline double length(const Vec2& d, const Mat2& M) {
  const double q = d.x() * d.x() * M(0, 0) + d.x() * d.y() * (M(0, 1) + M(1, 0)) + d.y() * d.y() * M(1, 1);
  return std::sqrt(std::max(0.0, q));
}
/// Metric length of the segment a→b with metrics Ma, Mb at its ends. Rule: the mean of the
/// lengths measured in the two end metrics, (sqrt(dᵀMa d) + sqrt(dᵀMb d)) / 2 — exact for a
/// constant metric, symmetric, and cheap enough for the inner loops.
[[nodiscard]] inline double length(const Vec2& a, const Vec2& b, const Mat2& Ma, const Mat2& Mb) {
  const Vec2 d = b - a;
  return 0.5 * (length(d, Ma) + length(d, Mb));
}

/// The angle from du to dv measured in M (eq. A5), in [0, 2π): acos of the metric cosine
/// when du × dv > 0, 2π minus it otherwise.
[[nodiscard]] double angle(const Mat2& M, const Vec2& du, const Vec2& dv);
/// angle(M, du, dv) > t, without the arc tangent where the corner is plainly at most a right
/// angle (metric dot product ≥ 0, sine ≥ 0) and t is well above one (t ≥ 1.6).
[[nodiscard]] bool angle_exceeds(const Mat2& M, const Vec2& du, const Vec2& dv, double t);

/// The parametric metric M = Jᵀ M3D J with J = [ru rv] (eq. A3).
[[nodiscard]] Mat2 surface_metric(const Mat3& M3, const Vec3& ru, const Vec3& rv);

/// H-value of a front segment AB (eq. 1): ½ (1/max(λᴬ₁,λᴬ₂) + 1/max(λᴮ₁,λᴮ₂)).
[[nodiscard]] double h_value(const Mat2& MA, const Mat2& MB);

/// The 6 independent components (xx, yy, zz, xy, yz, xz) of a symmetric 3×3 tensor, the
/// order io/ writes them in.
[[nodiscard]] std::array<double, 6> to_voigt(const Mat3& M);
[[nodiscard]] Mat3 from_voigt(const std::array<double, 6>& c);

}  // namespace aniquad::metric
