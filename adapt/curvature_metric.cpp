#include "adapt/curvature_metric.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aniquad::adapt {
namespace {

void derivatives(const Surface& s, const Vec2& uv, Vec3& ru, Vec3& rv) {
  s.evaluate({&uv, 1}, {}, {&ru, 1}, {&rv, 1});
}

/// (f(x + e) − f(x − e)) / 2e along coordinate k, one-sided where x ± e leaves the box.
template <class F>
Vec3 difference(F&& f, const Vec2& uv, int k, double e, const Vec2& lo, const Vec2& hi) {
  Vec2 a = uv, b = uv;
  a[k] = std::max(lo[k], uv[k] - e);
  b[k] = std::min(hi[k], uv[k] + e);
  return (f(b) - f(a)) / std::max(b[k] - a[k], 1e-300);
}

}  // namespace

Curvature principal_curvatures(const Surface& s, Vec2 uv, const Vec2& uv_min, const Vec2& uv_max) {
  const Vec2 extent = (uv_max - uv_min).cwiseMax(Vec2(1e-12, 1e-12));
  Vec3 ru, rv;
  derivatives(s, uv, ru, rv);
  if (!(ru.cross(rv).norm() > 1e-10 * ru.norm() * rv.norm() + 1e-300)) {  // a pole
    uv += 1e-3 * (0.5 * (uv_min + uv_max) - uv);
    derivatives(s, uv, ru, rv);
  }
  Curvature c;
  if (!(ru.cross(rv).norm() > 0.0) || !ru.allFinite() || !rv.allFinite()) return c;  // still singular: flat
  c.n = ru.cross(rv).normalized();
  auto r_u = [&](const Vec2& q) {
    Vec3 a, b;
    derivatives(s, q, a, b);
    return a;
  };
  auto r_v = [&](const Vec2& q) {
    Vec3 a, b;
    derivatives(s, q, a, b);
    return b;
  };
  const double eu = 1e-5 * extent.x(), ev = 1e-5 * extent.y();
  const Vec3 ruu = difference(r_u, uv, 0, eu, uv_min, uv_max);
  const Vec3 rvv = difference(r_v, uv, 1, ev, uv_min, uv_max);
  const Vec3 ruv =
      0.5 * (difference(r_u, uv, 1, ev, uv_min, uv_max) + difference(r_v, uv, 0, eu, uv_min, uv_max));
  Mat2 I, II;
  I << ru.dot(ru), ru.dot(rv), ru.dot(rv), rv.dot(rv);
  II << ruu.dot(c.n), ruv.dot(c.n), ruv.dot(c.n), rvv.dot(c.n);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat2> es(II, I);
  if (es.info() != Eigen::Success || !es.eigenvalues().allFinite()) return c;  // flat to the solver's eyes
  const int big = std::abs(es.eigenvalues()(1)) >= std::abs(es.eigenvalues()(0)) ? 1 : 0;
  c.k1 = es.eigenvalues()(big);
  c.k2 = es.eigenvalues()(1 - big);
  const Vec2 v = es.eigenvectors().col(big);
  Vec3 d = ru * v.x() + rv * v.y();
  d -= d.dot(c.n) * c.n;
  if (!(d.norm() > 0.0)) d = ru - ru.dot(c.n) * c.n;
  c.d1 = d.normalized();
  c.d2 = c.n.cross(c.d1);
  if (!c.d1.allFinite() || !c.d2.allFinite()) return Curvature{};
  return c;
}

Mat3 curvature_metric(const Curvature& c, const CurvatureMetricOptions& opt) {
  auto check = [](const char* name, double v) {
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument(std::string("geometry metric: ") + name +
                                  " must be finite and > 0 (value " + std::to_string(v) + ")");
  };
  check("--hausd", opt.hausd);
  check("--hmin", opt.h_min);
  check("--hmax", opt.h_max);
  if (opt.h_max < opt.h_min)
    throw std::invalid_argument("geometry metric: --hmax " + std::to_string(opt.h_max) + " is below --hmin " +
                                std::to_string(opt.h_min));
  auto size = [&](double k) {
    const double h = std::abs(k) > 0.0 ? std::sqrt(8.0 * opt.hausd / std::abs(k)) : opt.h_max;
    return std::clamp(h, opt.h_min, opt.h_max);
  };
  const double h1 = size(c.k1), h2 = size(c.k2);
  const Mat3 M = c.d1 * c.d1.transpose() / (h1 * h1) + c.d2 * c.d2.transpose() / (h2 * h2) +
                 c.n * c.n.transpose() / (opt.h_max * opt.h_max);
  return M.allFinite() ? M : Mat3(Mat3::Identity() / (opt.h_max * opt.h_max));
}

}  // namespace aniquad::adapt
