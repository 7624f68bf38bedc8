#include "adapt/adapt.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "adapt/adapt_error.hpp"
#include "adapt/mesh_metric_field.hpp"
#include "adapt/zz_indicator.hpp"

namespace aniquad::adapt {
namespace {

/// The metric of every component for one target complexity T (the Lp metric's, or the ZZ
/// indicator's, intersected and scaled back to T), before gradation.
struct Stage {
  std::vector<Mat3> M;
  std::vector<std::string> warnings;
};

}  // namespace

AdaptResult build_metric(const FeMesh& mesh, std::span<const NodalField> fields, const AdaptOptions& opt) {
  if (fields.empty()) throw AdaptError("build_metric: no fields");
  check_options(opt.metric);
  const MeshGraph g = build_graph(mesh);
  // The Hessians do not depend on N: recovered once, whatever the calibration below asks.
  std::vector<std::pair<const NodalField*, int>> components;
  std::vector<std::vector<Mat3>> hessians;
  for (const NodalField& f : fields)
    for (int c = 0; c < f.n_components; ++c) {
      check_field(mesh, f, c);
      components.emplace_back(&f, c);
      if (opt.estimator == Estimator::Hessian)
        hessians.push_back(recover_hessian(mesh, g, f, c, opt.hessian));
    }
  auto stage = [&](double target) {
    MetricOptions mo = opt.metric;
    mo.target_complexity = target;
    Stage s;
    for (std::size_t k = 0; k < components.size(); ++k) {
      const auto& [f, c] = components[k];
      const MetricResult one = opt.estimator == Estimator::Hessian
                                   ? lp_metric(mesh, g, hessians[k], mo)
                                   : zz_indicator(mesh, g, *f, c, mo, opt.hessian).metric;
      for (const std::string& w : one.warnings)
        s.warnings.push_back("field '" + f->name + "' component " + std::to_string(c) + ": " + w);
      s.M = k == 0 ? one.M : intersect(s.M, one.M);
    }
    if (components.size() > 1) {  // the intersection exceeds the target: scale it back
      MetricResult scaled = scale_to_complexity(mesh, g, s.M, mo);
      for (const std::string& w : scaled.warnings) s.warnings.push_back("intersection: " + w);
      s.M = std::move(scaled.M);
    }
    return s;
  };
  const double N = opt.metric.target_complexity;
  AdaptResult r;
  Stage s = stage(N);
  r.complexity_before_gradation = complexity(mesh, g, s.M);
  std::vector<Mat3> M = s.M;
  if (opt.gradation_on) r.gradation = gradate(mesh, g, M, opt.gradation);
  r.complexity = complexity(mesh, g, M);
  if (opt.gradation_on && opt.count_after_gradation) {
    // Gradation only shrinks sizes, so the graded metric holds more than N: find the target
    // T ≤ N whose graded metric holds N, by the secant method on log C(log T) (C grows with
    // T; slope 1 to start, kept within [0.25, 4]).
    double t_prev = std::log(N), f_prev = std::log(r.complexity / N);
    double t = t_prev - f_prev, best = std::abs(f_prev);
    for (int it = 0; it < opt.calibration_iterations && std::abs(f_prev) > opt.calibration_tol; ++it) {
      Stage st = stage(std::exp(t));
      std::vector<Mat3> Mt = st.M;
      const GradationResult gr = gradate(mesh, g, Mt, opt.gradation);
      const double C = complexity(mesh, g, Mt);
      const double f = std::log(C / N);
      ++r.calibration_steps;
      if (std::abs(f) < best) {  // keep the nearest so far
        best = std::abs(f);
        r.complexity_before_gradation = complexity(mesh, g, st.M);
        r.complexity = C;
        r.gradation = gr;
        s.warnings = std::move(st.warnings);
        M = std::move(Mt);
      }
      if (std::abs(f) <= opt.calibration_tol) break;
      const double slope = f != f_prev ? std::clamp((f - f_prev) / (t - t_prev), 0.25, 4.0) : 1.0;
      t_prev = t;
      f_prev = f;
      t -= f / slope;
    }
    if (std::abs(r.complexity / N - 1.0) > 0.02)
      r.warnings.push_back("target complexity " + num(N) + " after gradation is not reachable: got " +
                           num(r.complexity));
  }
  r.warnings.insert(r.warnings.begin(), s.warnings.begin(), s.warnings.end());
  r.field = std::make_shared<MeshMetricField>(mesh, M, fields.front().name);
  r.M = std::move(M);
  return r;
}

}  // namespace aniquad::adapt
