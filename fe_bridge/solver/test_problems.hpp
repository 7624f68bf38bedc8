#pragma once
// Analytic Poisson problems −Δu = f with exact u, ∇u: the adaptive loop's test case and a
// smooth one for convergence rates.
#include <cmath>
#include <numbers>

#include "fe_bridge/solver/poisson.hpp"

namespace aniquad::fe {

struct AnalyticProblem {
  ScalarFn u;   ///< exact solution (also the Dirichlet data)
  GradFn grad;  ///< its gradient
  ScalarFn f;   ///< −Δu
};

/// u = tanh((x + y − 1)/δ) on [0,1]²: a layer of width δ along the anti-diagonal.
/// ∂u/∂x = ∂u/∂y = (1 − u²)/δ, Δu = −4u(1 − u²)/δ², so f = 4u(1 − u²)/δ².
[[nodiscard]] inline AnalyticProblem tanh_problem(double delta) {
  auto u = [delta](const Vec3& x) { return std::tanh((x.x() + x.y() - 1.0) / delta); };
  return {u,
          [delta, u](const Vec3& x) {
            const double t = u(x);
            return Vec2((1 - t * t) / delta, (1 - t * t) / delta);
          },
          [delta, u](const Vec3& x) {
            const double t = u(x);
            return 4.0 * t * (1 - t * t) / (delta * delta);
          }};
}

/// u = eˣ sin(πy): smooth, non-zero on the boundary; f = (π² − 1) eˣ sin(πy).
[[nodiscard]] inline AnalyticProblem smooth_problem() {
  constexpr double pi = std::numbers::pi;
  return {[](const Vec3& x) { return std::exp(x.x()) * std::sin(pi * x.y()); },
          [](const Vec3& x) {
            return Vec2(std::exp(x.x()) * std::sin(pi * x.y()), pi * std::exp(x.x()) * std::cos(pi * x.y()));
          },
          [](const Vec3& x) { return (pi * pi - 1.0) * std::exp(x.x()) * std::sin(pi * x.y()); }};
}

}  // namespace aniquad::fe
