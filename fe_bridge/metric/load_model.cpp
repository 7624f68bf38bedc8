// load_model(): the geometry (built-in case or file) and the metric of a job.
#include <filesystem>
#include <stdexcept>

#include "adapt/adapt.hpp"
#include "fe_bridge/api/api.hpp"
#include "fe_bridge/metric/geometry_metric.hpp"
#include "fe_bridge/transfer/solution_source.hpp"
#include "mesher/cases/basic_metrics.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/core/metric.hpp"
#include "mesher/gmsh/load_geometry.hpp"

namespace aniquad {

MetricFieldPtr metric_from_solution(const FeMesh& mesh, const std::vector<NodalField>& fields,
                                    const MetricSpec& spec, std::vector<std::string>* warnings) {
  adapt::AdaptOptions opt;
  opt.metric.target_complexity = spec.complexity;
  opt.metric.p = spec.p;
  opt.metric.h_min = spec.h_min;
  opt.metric.h_max = spec.h_max;
  opt.metric.max_anisotropy = spec.max_anisotropy;
  opt.gradation_on = spec.gradation > 0.0;
  if (opt.gradation_on) opt.gradation.beta = spec.gradation;
  adapt::AdaptResult r = adapt::build_metric(mesh, fields, opt);
  if (warnings != nullptr) warnings->insert(warnings->end(), r.warnings.begin(), r.warnings.end());
  return r.field;
}

MetricFieldPtr metric_from_prior(const PriorSolution& prior, const MetricSpec& spec,
                                 std::vector<std::string>* warnings) {
  if (spec.fields.empty())
    throw std::invalid_argument(prior.path + ": give --field NAME (the field the metric follows)");
  std::vector<NodalField> chosen;
  for (const std::string& name : spec.fields) chosen.push_back(prior.field(name));
  return metric_from_solution(prior.mesh, chosen, spec, warnings);
}

MetricFieldPtr make_metric(const MetricSpec& spec, std::vector<std::string>* warnings) {
  switch (spec.kind) {
    case MetricSpec::Kind::Isotropic:
      return std::make_shared<IsotropicMetric>(spec.h);
    case MetricSpec::Kind::Constant: {
      const Mat3 M = metric::from_voigt(spec.voigt);
      return std::make_shared<ConstantMetric>(M);
    }
    case MetricSpec::Kind::FromSolution:
      if (spec.fields.empty())
        return metric_from_prior(PriorSolution{spec.solution, {}, {}, {}}, spec, warnings);
      return metric_from_prior(read_prior_solution(spec.solution), spec, warnings);
    case MetricSpec::Kind::Case:
    case MetricSpec::Kind::Geometry:
      break;
  }
  throw std::invalid_argument("the metric of a built-in case needs the case (--case NAME)");
}

MetricFieldPtr geometry_metric_of(const CadModel& model, const MetricSpec& spec, double max_quads) {
  GeometryMetricOptions go;
  go.hausd = spec.hausd;
  go.h_min = spec.h_min;
  go.h_max = spec.h_max;
  go.gradation = spec.gradation;
  go.max_quads = max_quads;
  return geometry_metric(model, go);
}

ModelAndMetric load_model(const MeshJob& job) {
  ModelAndMetric out;
  if (!job.case_name.empty() && !job.geometry.empty())
    throw std::invalid_argument("give either a case (" + job.case_name + ") or a geometry file (" +
                                job.geometry + "), not both");
  if (!job.case_name.empty()) {
    Case c = make_case(job.case_name, job.params);
    out.model = std::move(c.model);
    out.metric = std::move(c.metric);
    out.params = std::move(c.params);
    out.description = "case " + job.case_name;
  } else if (!job.geometry.empty()) {
    if (!job.params.empty()) throw std::invalid_argument("--param applies to built-in cases only");
    out.model = load_geometry(job.geometry, job.trust_geo);
    out.warnings.insert(out.warnings.end(), out.model.notes.begin(), out.model.notes.end());
    out.description = "geometry " + std::filesystem::path(job.geometry).filename().string();
  } else {
    throw std::invalid_argument("no input: give --case NAME or a geometry file");
  }
  const MetricSpec& spec = job.metric;
  const bool from_geometry =
      spec.kind == MetricSpec::Kind::Geometry || spec.hausd != 0.0 ||
      (spec.kind == MetricSpec::Kind::Case && job.case_name.empty());  // a file with no metric
  MetricFieldPtr geometric;
  if (from_geometry) geometric = geometry_metric_of(out.model, spec, job.pipeline.max_quads);
  if (spec.kind != MetricSpec::Kind::Case && spec.kind != MetricSpec::Kind::Geometry) {
    out.metric = make_metric(spec, &out.warnings);
    if (geometric) out.metric = intersect_fields(out.metric, geometric);
  } else if (geometric) {
    out.metric = spec.kind == MetricSpec::Kind::Case && !job.case_name.empty()
                     ? intersect_fields(out.metric, geometric)
                     : geometric;
  }
  return out;
}

}  // namespace aniquad
