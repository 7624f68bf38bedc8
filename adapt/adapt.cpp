#include "adapt/adapt.hpp"

#include <memory>

#include "adapt/adapt_error.hpp"
#include "adapt/mesh_metric_field.hpp"
#include "adapt/zz_indicator.hpp"

namespace aniquad::adapt {

AdaptResult build_metric(const FeMesh& mesh, std::span<const NodalField> fields, const AdaptOptions& opt) {
  if (fields.empty()) throw AdaptError("build_metric: no fields");
  check_options(opt.metric);
  const MeshGraph g = build_graph(mesh);
  AdaptResult r;
  std::vector<Mat3> M;
  int n_metrics = 0;
  for (const NodalField& f : fields)
    for (int c = 0; c < f.n_components; ++c) {
      check_field(mesh, f, c);
      const MetricResult one =
          opt.estimator == Estimator::Hessian
              ? lp_metric(mesh, g, recover_hessian(mesh, g, f, c, opt.hessian), opt.metric)
              : zz_indicator(mesh, g, f, c, opt.metric, opt.hessian).metric;
      for (const std::string& w : one.warnings)
        r.warnings.push_back("field '" + f.name + "' component " + std::to_string(c) + ": " + w);
      M = n_metrics++ == 0 ? one.M : intersect(M, one.M);
    }
  if (n_metrics > 1) {  // the intersection exceeds N: scale it back
    MetricResult scaled = scale_to_complexity(mesh, g, M, opt.metric);
    for (const std::string& w : scaled.warnings) r.warnings.push_back("intersection: " + w);
    M = std::move(scaled.M);
  }
  r.complexity_before_gradation = complexity(mesh, g, M);
  if (opt.gradation_on) r.gradation = gradate(mesh, g, M, opt.gradation);
  r.complexity = complexity(mesh, g, M);
  r.field = std::make_shared<MeshMetricField>(mesh, M, fields.front().name);
  r.M = std::move(M);
  return r;
}

}  // namespace aniquad::adapt
