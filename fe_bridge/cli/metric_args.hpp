#pragma once
// The metric options shared by mesh, convert and adapt, and the number checks every numeric
// option of the command line goes through (one line naming the option and the value given).
#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <vector>

#include "fe_bridge/api/api.hpp"

namespace aniquad::cli {

/// A number that must be finite and in a range: "must be > 0 (got '0')", "'abc' is not a
/// number", "'inf' is not a finite number". `lo`/`hi` are inclusive unless `strict_lo`.
/// With `or_zero`, 0 is also accepted (an option whose 0 means "off" or "automatic").
[[nodiscard]] CLI::Validator number_in(double lo, double hi, bool strict_lo = false, bool or_zero = false);

/// --param NAME=VALUE pairs into a map; throws std::invalid_argument naming the pair.
[[nodiscard]] std::map<std::string, double> parse_params(const std::vector<std::string>& kv);

/// Metric options shared by mesh, convert and adapt: bound to a MetricSpec (api.hpp, the one
/// metric specification; its defaults are the options' defaults), but for the three that
/// choose its kind and the norm, parsed from their text.
struct MetricArgs {
  double iso = 0.0;              ///< --metric-iso
  std::vector<double> constant;  ///< --metric-const
  std::string p = "2";           ///< --p: 1, 2, inf or infinity
  MetricSpec bound;              ///< every other option, as given

  /// All: the metric options of mesh and convert; EstimatorOnly: those of adapt, whose
  /// metric always comes from its prior solution (no --metric-iso/-const/-from).
  enum class Options { All, EstimatorOnly };
  void add_to(CLI::App& app, Options which);
  /// The MetricSpec the options give. `from_solution`: the command builds the metric from a
  /// solution itself (adapt), so --complexity, --p and --field apply. Throws
  /// std::invalid_argument on a conflict (--complexity with --metric-iso, two metrics).
  [[nodiscard]] MetricSpec spec(bool from_solution = false) const;

 private:
  CLI::Option* complexity_opt_ = nullptr;
  CLI::Option* tol_opt_ = nullptr;
  CLI::Option* p_opt_ = nullptr;
  CLI::Option* field_opt_ = nullptr;
};

}  // namespace aniquad::cli
