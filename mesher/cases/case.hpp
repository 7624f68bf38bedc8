#pragma once
// The built-in reference cases (the paper's examples; README "What it gives today"): geometry + analytic
// metric.
#include <map>
#include <string>
#include <vector>

#include "mesher/core/cad_model.hpp"
#include "mesher/core/metric_field.hpp"

namespace aniquad {

struct Case {
  std::string name;
  CadModel model;
  MetricFieldPtr metric;
  std::map<std::string, double> params;  ///< every parameter's effective value (defaults + overrides)
};

/// The names make_case accepts, sorted: cylinder, nozzle, plate, wing.
[[nodiscard]] std::vector<std::string> case_names();

/// The default parameters of case `name` (every one overridable; all have `scale`, which
/// multiplies every size). Throws std::invalid_argument for an unknown name, listing the
/// valid ones.
[[nodiscard]] std::map<std::string, double> case_parameters(const std::string& name);

/// Builds case `name` with `overrides` applied to its defaults. Throws std::invalid_argument
/// for an unknown case or parameter (listing the valid ones) or a non-positive / non-finite
/// value; GmshError if the geometry cannot be built. Needs Gmsh (holds its own session).
[[nodiscard]] Case make_case(const std::string& name, const std::map<std::string, double>& overrides = {});

}  // namespace aniquad
