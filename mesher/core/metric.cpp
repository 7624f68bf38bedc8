#include "mesher/core/metric.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

namespace aniquad::metric {
namespace {

[[noreturn]] void fail(const char* what, double value) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "metric::%s (value %.6g)", what, value);
  throw std::domain_error(buf);
}

void check_size(const char* fn, double h) {
  if (!(h > 0.0) || !std::isfinite(h)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "metric::%s: size h = %.6g is not positive and finite", fn, h);
    throw std::invalid_argument(buf);
  }
}

// Closed-form eigenvalues of the symmetric [a b; b c]: mean ∓ radius.
struct Sym2 {
  double a, b, c;
  explicit Sym2(const Mat2& M) : a(M(0, 0)), b(0.5 * (M(0, 1) + M(1, 0))), c(M(1, 1)) {}
  [[nodiscard]] double mean() const { return 0.5 * (a + c); }
  [[nodiscard]] double radius() const {
    const double h = 0.5 * (a - c);
    return std::sqrt(h * h + b * b);
  }
};

Mat2 sym_outer(const Mat2& V, double f0, double f1) {
  // V diag(f) Vᵀ, written out so the result is exactly symmetric.
  Mat2 R;
  R(0, 0) = f0 * V(0, 0) * V(0, 0) + f1 * V(0, 1) * V(0, 1);
  R(1, 1) = f0 * V(1, 0) * V(1, 0) + f1 * V(1, 1) * V(1, 1);
  R(0, 1) = R(1, 0) = f0 * V(0, 0) * V(1, 0) + f1 * V(0, 1) * V(1, 1);
  return R;
}

Mat3 sym_outer(const Mat3& V, const Vec3& f) {
  Mat3 R = V * f.asDiagonal() * V.transpose();
  return 0.5 * (R + R.transpose());
}

template <class F>
Mat2 apply2(const Mat2& M, const char* name, bool need_positive, F&& f) {
  const Eig2 e = eig(M);
  if (need_positive && !(e.values(0) > 0.0)) fail(name, e.values(0));
  return sym_outer(e.vectors, f(e.values(0)), f(e.values(1)));
}

template <class F>
Mat3 apply3(const Mat3& M, const char* name, bool need_positive, F&& f) {
  const Eig3 e = eig(M);
  if (need_positive && !(e.values(0) > 0.0)) fail(name, e.values(0));
  return sym_outer(e.vectors, e.values.unaryExpr(f));
}

// Lexicographic order on the components, so intersect(A, B) and intersect(B, A) run the same
// arithmetic and agree bit for bit.
template <class M>
bool lex_less(const M& A, const M& B) {
  for (int i = 0; i < A.size(); ++i) {
    if (A.data()[i] < B.data()[i]) return true;
    if (B.data()[i] < A.data()[i]) return false;
  }
  return false;
}

}  // namespace

// ---- eigen-decomposition -----------------------------------------------------------------

Eig2 eig(const Mat2& M) {
  const Sym2 s(M);
  const double m = s.mean();
  const double r = s.radius();
  Eig2 e;
  // mean ∓ radius cancels for the eigenvalue of smaller magnitude (an ill-conditioned metric:
  // a surface metric near a pole gives λ₁/λ₂ ~ 1e-14, and m − r came out 0 there). Only the one
  // of larger magnitude is mean ± radius; the other is det / it, with the determinant computed
  // to a few ulps (Kahan's fma form of a·c − b²), so both have full relative accuracy.
  const double bb = s.b * s.b;
  const double det = std::fma(s.a, s.c, -bb) - std::fma(s.b, s.b, -bb);
  if (m >= 0.0) {
    const double big = m + r;
    e.values = Vec2(big > 0.0 ? std::min(det / big, big) : 0.0, big);
  } else {
    const double small = m - r;
    e.values = Vec2(small, std::max(det / small, small));
  }
  // Repeated eigenvalue (to round-off): any basis will do, take the canonical one.
  if (r <= 1e-15 * (std::abs(s.a) + std::abs(s.c))) {
    e.vectors.setIdentity();
    return e;
  }
  // Eigenvector of the larger eigenvalue from the row of (M − λ₂I) that does not cancel:
  // λ₂ − c = (a−c)/2 + r ≥ r when a ≥ c, λ₂ − a = (c−a)/2 + r ≥ r otherwise.
  Vec2 v = s.a >= s.c ? Vec2(m + r - s.c, s.b) : Vec2(s.b, m + r - s.a);
  v.normalize();
  e.vectors.col(0) = Vec2(v.y(), -v.x());  // a rotation: det = +1
  e.vectors.col(1) = v;
  return e;
}

Eig3 eig(const Mat3& M) {
  const Mat3 S = 0.5 * (M + M.transpose());
  Eigen::SelfAdjointEigenSolver<Mat3> es(S);
  if (es.info() != Eigen::Success) fail("eig: eigen-solver did not converge, |M|", S.norm());
  return Eig3{es.eigenvalues(), es.eigenvectors()};
}

// ---- construction ------------------------------------------------------------------------

Mat2 from_sizes(const Vec2& e1, double h1, double h2) {
  check_size("from_sizes", h1);
  check_size("from_sizes", h2);
  const double n = e1.norm();
  if (!(n > 0.0) || !std::isfinite(n)) fail("from_sizes: direction e1 has zero or non-finite length", n);
  const Vec2 u = e1 / n;
  Mat2 V;
  V.col(0) = u;
  V.col(1) = Vec2(-u.y(), u.x());
  return sym_outer(V, 1.0 / (h1 * h1), 1.0 / (h2 * h2));
}

Mat3 from_sizes(const Mat3& E, const Vec3& h) {
  for (int i = 0; i < 3; ++i) check_size("from_sizes", h(i));
  // Modified Gram–Schmidt in column order: e₁ keeps its direction, e₂ its plane.
  Mat3 Q = E;
  const double scale = E.norm();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < i; ++j) Q.col(i) -= Q.col(j).dot(Q.col(i)) * Q.col(j);
    const double n = Q.col(i).norm();
    if (!(n > 1e-12 * scale)) fail("from_sizes: directions E are linearly dependent, residual", n);
    Q.col(i) /= n;
  }
  return sym_outer(Q, h.cwiseProduct(h).cwiseInverse());
}

Mat3 isotropic(double h) {
  check_size("isotropic", h);
  return Mat3::Identity() / (h * h);
}

bool is_spd(const Mat2& M) {
  if (!M.allFinite()) return false;
  const double scale = M.cwiseAbs().maxCoeff();
  if (std::abs(M(0, 1) - M(1, 0)) > 1e-10 * scale) return false;
  const Sym2 s(M);
  return s.a > 0.0 && s.a * s.c - s.b * s.b > 0.0;
}

bool is_spd(const Mat3& M) {
  if (!M.allFinite()) return false;
  const double scale = M.cwiseAbs().maxCoeff();
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-10 * scale) return false;
  return eig(M).values(0) > 0.0;
}

// ---- matrix functions --------------------------------------------------------------------

Mat2 sqrt(const Mat2& M) {
  return apply2(M, "sqrt: matrix is not SPD, smallest eigenvalue", true,
                [](double x) { return std::sqrt(x); });
}
Mat2 inv_sqrt(const Mat2& M) {
  return apply2(M, "inv_sqrt: matrix is not SPD, smallest eigenvalue", true,
                [](double x) { return 1.0 / std::sqrt(x); });
}
Mat2 log(const Mat2& M) {
  return apply2(M, "log: matrix is not SPD, smallest eigenvalue", true, [](double x) { return std::log(x); });
}
Mat2 exp(const Mat2& S) {
  return apply2(S, "exp", false, [](double x) { return std::exp(x); });
}
Mat3 sqrt(const Mat3& M) {
  return apply3(M, "sqrt: matrix is not SPD, smallest eigenvalue", true,
                [](double x) { return std::sqrt(x); });
}
Mat3 inv_sqrt(const Mat3& M) {
  return apply3(M, "inv_sqrt: matrix is not SPD, smallest eigenvalue", true,
                [](double x) { return 1.0 / std::sqrt(x); });
}
Mat3 log(const Mat3& M) {
  return apply3(M, "log: matrix is not SPD, smallest eigenvalue", true, [](double x) { return std::log(x); });
}
Mat3 exp(const Mat3& S) {
  return apply3(S, "exp", false, [](double x) { return std::exp(x); });
}

// ---- intersection ------------------------------------------------------------------------
// Simultaneous reduction. With A = L Lᵀ (Cholesky) and C = L⁻¹ B L⁻ᵀ = Q diag(μ) Qᵀ, the
// columns of P = L⁻ᵀ Q are the eigenvectors of N = A⁻¹B, with pᵢᵀApᵢ = 1 and pᵢᵀBpᵢ = μᵢ.
// Hence M = P⁻ᵀ diag(max(1, μᵢ)) P⁻¹ = L Q diag(max(1, μᵢ)) Qᵀ Lᵀ. Only symmetric
// eigenproblems are solved, so A ≈ B (μ ≈ 1) and repeated μ (any orthonormal Q gives the
// same M, because max(1, μ) is then repeated too) are harmless.

Mat2 intersect(const Mat2& A_in, const Mat2& B_in) {
  const bool swap = lex_less(B_in, A_in);
  const Sym2 A(swap ? B_in : A_in);
  const Mat2& B = swap ? A_in : B_in;
  if (!(A.a > 0.0)) fail("intersect: first metric is not SPD, M(0,0)", A.a);
  const double l11 = std::sqrt(A.a);
  const double l21 = A.b / l11;
  const double p22 = A.c - l21 * l21;
  if (!(p22 > 0.0)) fail("intersect: first metric is not SPD, Schur complement", p22);
  const double l22 = std::sqrt(p22);
  // C = L⁻¹ B L⁻ᵀ with L⁻¹ = [1/l11 0; −l21/(l11 l22) 1/l22].
  Mat2 Li;
  Li << 1.0 / l11, 0.0, -l21 / (l11 * l22), 1.0 / l22;
  const Sym2 Bs(B);
  Mat2 Bsym;
  Bsym << Bs.a, Bs.b, Bs.b, Bs.c;
  const Eig2 e = eig(Mat2(Li * Bsym * Li.transpose()));
  if (!(e.values(0) > 0.0)) fail("intersect: second metric is not SPD, eigenvalue", e.values(0));
  Mat2 L;
  L << l11, 0.0, l21, l22;
  const Mat2 LQ = L * e.vectors;
  return sym_outer(LQ, std::max(1.0, e.values(0)), std::max(1.0, e.values(1)));
}

Mat3 intersect(const Mat3& A_in, const Mat3& B_in) {
  const bool swap = lex_less(B_in, A_in);
  const Mat3 A = 0.5 * ((swap ? B_in : A_in) + (swap ? B_in : A_in).transpose());
  const Mat3 B = 0.5 * ((swap ? A_in : B_in) + (swap ? A_in : B_in).transpose());
  Eigen::LLT<Mat3> llt(A);
  if (llt.info() != Eigen::Success) fail("intersect: first metric is not SPD, M(0,0)", A(0, 0));
  const Mat3 L = llt.matrixL();
  const Mat3 Li = L.triangularView<Eigen::Lower>().solve(Mat3::Identity());
  const Eig3 e = eig(Mat3(Li * B * Li.transpose()));
  if (!(e.values(0) > 0.0)) fail("intersect: second metric is not SPD, eigenvalue", e.values(0));
  return sym_outer(Mat3(L * e.vectors), e.values.cwiseMax(1.0));
}

// ---- interpolation -----------------------------------------------------------------------

namespace {
template <class M>
M interpolate_impl(std::span<const M> Ms, std::span<const double> w) {
  if (Ms.empty() || Ms.size() != w.size()) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "metric::interpolate: %zu metrics and %zu weights", Ms.size(), w.size());
    throw std::invalid_argument(buf);
  }
  double sw = 0.0;
  for (double x : w) sw += x;
  if (!(sw > 0.0) || !std::isfinite(sw)) fail("interpolate: sum of weights is not positive", sw);
  // Equal metrics interpolate to themselves exactly; skip the log/exp round trip.
  if (std::all_of(Ms.begin(), Ms.end(), [&](const M& X) { return X == Ms[0]; })) return Ms[0];
  M S = M::Zero();
  for (std::size_t i = 0; i < Ms.size(); ++i)
    if (w[i] != 0.0) S += (w[i] / sw) * log(Ms[i]);
  return exp(S);
}
}  // namespace

Mat2 interpolate(std::span<const Mat2> Ms, std::span<const double> w) {
  return interpolate_impl(Ms, w);
}
Mat3 interpolate(std::span<const Mat3> Ms, std::span<const double> w) {
  return interpolate_impl(Ms, w);
}

// ---- lengths, angles ---------------------------------------------------------------------

namespace {

// eq. A5's sine and cosine, unnormalised: in the transformed space ξ = M^(1/2) x the cross
// product is det(M^(1/2)) (du × dv) = sqrt(det M) (du × dv), the dot product duᵀ M dv.
struct AngleTerms {
  double sin, cos;
};
AngleTerms angle_terms(const Mat2& M, const Vec2& du, const Vec2& dv) {
  const Sym2 s(M);
  const double det = std::max(0.0, s.a * s.c - s.b * s.b);
  const double cross = du.x() * dv.y() - du.y() * dv.x();
  const double dot = du.x() * (s.a * dv.x() + s.b * dv.y()) + du.y() * (s.b * dv.x() + s.c * dv.y());
  return {std::sqrt(det) * cross, dot};
}

double angle_of(const AngleTerms& a) {
  double t = std::atan2(a.sin, a.cos);
  if (t < 0.0) t += 2.0 * std::numbers::pi;
  return t + 0.0;  // turns −0 into +0
}

}  // namespace

double angle(const Mat2& M, const Vec2& du, const Vec2& dv) {
  // eq. A5 written as atan2(sin, cos): same value as acos(cos) / 2π − acos(cos), without
  // acos' loss of accuracy near 0 and π.
  return angle_of(angle_terms(M, du, dv));
}

bool angle_exceeds(const Mat2& M, const Vec2& du, const Vec2& dv, double t) {
  const AngleTerms a = angle_terms(M, du, dv);
  // atan2 of a non-negative sine and cosine is at most π/2 + rounding < 1.6.
  if (t >= 1.6 && a.cos >= 0.0 && !(a.sin < 0.0)) return false;
  return angle_of(a) > t;
}

// ---- surface metric, H-value, Voigt ------------------------------------------------------

Mat2 surface_metric(const Mat3& M3, const Vec3& ru, const Vec3& rv) {
  const Mat3 S = 0.5 * (M3 + M3.transpose());
  const Vec3 Su = S * ru;
  const Vec3 Sv = S * rv;
  Mat2 M;
  M(0, 0) = ru.dot(Su);
  M(1, 1) = rv.dot(Sv);
  M(0, 1) = M(1, 0) = 0.5 * (ru.dot(Sv) + rv.dot(Su));
  return M;
}

double h_value(const Mat2& MA, const Mat2& MB) {
  const Sym2 a(MA);
  const Sym2 b(MB);
  const double la = a.mean() + a.radius();
  const double lb = b.mean() + b.radius();
  if (!(la > 0.0)) fail("h_value: metric at A has no positive eigenvalue", la);
  if (!(lb > 0.0)) fail("h_value: metric at B has no positive eigenvalue", lb);
  return 0.5 * (1.0 / la + 1.0 / lb);
}

std::array<double, 6> to_voigt(const Mat3& M) {
  return {M(0, 0),
          M(1, 1),
          M(2, 2),
          0.5 * (M(0, 1) + M(1, 0)),
          0.5 * (M(1, 2) + M(2, 1)),
          0.5 * (M(0, 2) + M(2, 0))};
}

Mat3 from_voigt(const std::array<double, 6>& c) {
  Mat3 M;
  M << c[0], c[3], c[5], c[3], c[1], c[4], c[5], c[4], c[2];
  return M;
}

}  // namespace aniquad::metric
