// load_model(): the geometry (built-in case or file) and the metric of a job.
#include <filesystem>
#include <stdexcept>

#include "adapt/gradation.hpp"
#include "adapt/hessian.hpp"
#include "adapt/mesh_metric_field.hpp"
#include "adapt/metric_build.hpp"
#include "fe_bridge/api.hpp"
#include "fe_bridge/solution_source.hpp"
#include "mesher/cases/basic_metrics.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/core/metric.hpp"
#include "mesher/gmsh/load_geometry.hpp"

namespace aniquad {

MetricFieldPtr metric_from_solution(const FeMesh& mesh, const std::vector<NodalField>& fields,
                                    const MetricSpec& spec) {
  if (fields.empty()) throw std::invalid_argument("metric from solution: no field given");
  const adapt::MeshGraph graph = adapt::build_graph(mesh);
  adapt::MetricOptions mo;
  mo.target_complexity = spec.complexity;
  mo.p = spec.p;
  mo.h_min = spec.h_min;
  mo.h_max = spec.h_max;
  mo.max_anisotropy = spec.max_anisotropy;
  adapt::check_options(mo);
  std::vector<Mat3> M;
  for (const NodalField& f : fields) {
    for (int c = 0; c < f.n_components; ++c) {
      const auto H = adapt::recover_hessian(mesh, graph, f, c);
      auto part = adapt::lp_metric(mesh, graph, H, mo).M;
      M = M.empty() ? std::move(part) : adapt::intersect(M, part);
    }
  }
  // Intersection raises the complexity: bring it back to N, then grade (which raises it a
  // little again, by design: sizes only shrink).
  if (fields.size() > 1 || fields.front().n_components > 1) M = adapt::scale_to_complexity(mesh, graph, M, mo).M;
  if (spec.gradation > 0.0) {
    adapt::GradationOptions go;
    go.beta = spec.gradation;
    adapt::gradate(mesh, graph, M, go);
  }
  return std::make_shared<adapt::MeshMetricField>(mesh, std::move(M), "Lp metric from solution");
}

MetricFieldPtr make_metric(const MetricSpec& spec) {
  switch (spec.kind) {
    case MetricSpec::Kind::Isotropic:
      return std::make_shared<IsotropicMetric>(spec.h);
    case MetricSpec::Kind::Constant: {
      const Mat3 M = metric::from_voigt(spec.voigt);
      if (!metric::is_spd(M)) throw std::invalid_argument("constant metric is not symmetric positive definite");
      return std::make_shared<ConstantMetric>(M);
    }
    case MetricSpec::Kind::FromSolution: {
      if (spec.fields.empty()) throw std::invalid_argument(spec.solution + ": no --field given");
      const PriorSolution prior = read_prior_solution(spec.solution);
      std::vector<NodalField> chosen;
      for (const std::string& name : spec.fields) chosen.push_back(prior.field(name));
      return metric_from_solution(prior.mesh, chosen, spec);
    }
    case MetricSpec::Kind::Case:
      break;
  }
  throw std::invalid_argument("the metric of a built-in case needs the case (--case NAME)");
}

ModelAndMetric load_model(const MeshJob& job) {
  ModelAndMetric out;
  if (!job.case_name.empty() && !job.geometry.empty())
    throw std::invalid_argument("give either a case (" + job.case_name + ") or a geometry file (" + job.geometry +
                                "), not both");
  if (!job.case_name.empty()) {
    Case c = make_case(job.case_name, job.params);
    out.model = std::move(c.model);
    out.metric = std::move(c.metric);
    out.params = std::move(c.params);
    out.description = "case " + job.case_name;
  } else if (!job.geometry.empty()) {
    if (!job.params.empty()) throw std::invalid_argument("--param applies to built-in cases only");
    if (job.metric.kind == MetricSpec::Kind::Case)
      throw std::invalid_argument(job.geometry +
                                  ": a geometry file needs a metric (--metric-iso, --metric-const or --metric-from)");
    out.model = load_geometry(job.geometry);
    out.description = "geometry " + std::filesystem::path(job.geometry).filename().string();
  } else {
    throw std::invalid_argument("no input: give --case NAME or a geometry file");
  }
  if (job.metric.kind != MetricSpec::Kind::Case) out.metric = make_metric(job.metric);
  return out;
}

}  // namespace aniquad
