#include "fe_bridge/cli/metric_args.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace aniquad::cli {
namespace {

/// The whole string as a finite double, or the reason it is not one.
std::optional<double> finite_number(const std::string& s, std::string& why) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::out_of_range&) {
    why = fmt::format("'{}' is out of the range of a double", s);
    return std::nullopt;
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size()) {
    why = fmt::format("'{}' is not a number", s);
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    why = fmt::format("'{}' is not a finite number", s);
    return std::nullopt;
  }
  return v;
}

}  // namespace

CLI::Validator number_in(double lo, double hi, bool strict_lo, bool or_zero) {
  auto check = [=](std::string& s) -> std::string {
    std::string why;
    const auto v = finite_number(s, why);
    if (!v) return why;
    if (or_zero && *v == 0.0) return {};
    const bool ok = (strict_lo ? *v > lo : *v >= lo) && *v <= hi;
    if (ok) return {};
    std::string range = fmt::format("{} {}", strict_lo ? ">" : ">=", lo);
    if (hi < std::numeric_limits<double>::max()) range += fmt::format(" and <= {}", hi);
    if (or_zero) range = "0 or " + range;
    return fmt::format("must be {} (got '{}')", range, s);
  };
  return CLI::Validator(check, "NUMBER", "number_in");
}

std::map<std::string, double> parse_params(const std::vector<std::string>& kv) {
  std::map<std::string, double> out;
  for (const std::string& s : kv) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--param '" + s + "': expected NAME=VALUE");
    std::string why;
    const auto v = finite_number(s.substr(eq + 1), why);
    if (!v) throw std::invalid_argument("--param '" + s + "': " + why);
    out[s.substr(0, eq)] = *v;
  }
  return out;
}

void MetricArgs::add_to(CLI::App& app, Options which) {
  constexpr double big = std::numeric_limits<double>::max();
  if (which == Options::All) {
    app.add_option("--metric-iso", iso, "isotropic metric of size H")->check(number_in(0.0, big, true));
    app.add_option("--metric-const", constant, "constant metric M3D: xx,yy,zz,xy,yz,xz")
        ->expected(6)
        ->delimiter(',')
        ->check(number_in(-big, big));
    app.add_option("--metric-from", bound.solution,
                   "prior solution (.xdmf/.h5/.msh) for the error estimator");
  }
  field_opt_ =
      app.add_option("--field", bound.fields, "solution field(s) the metric is built from (intersected)");
  complexity_opt_ = app.add_option("--complexity", bound.complexity,
                                   "the number of quads asked, N (the graded metric holds N: see README)")
                        ->check(number_in(0.0, big, true));
  tol_opt_ = app.add_option("--complexity-tol", bound.complexity_tol,
                            "quads obtained off N by more than this fraction: meshed once more in the metric "
                            "scaled by N / quads (0: never; not with --hausd)")
                 ->check(number_in(0.0, big));
  p_opt_ = app.add_option("--p", p, "Lp norm of the error: 1, 2 or inf")
               ->check(CLI::IsMember({"1", "2", "inf", "infinity"}));
  app.add_option("--hmin", bound.h_min, "smallest size (0: automatic)")->check(number_in(0.0, big));
  app.add_option("--hmax", bound.h_max, "largest size (0: automatic)")->check(number_in(0.0, big));
  app.add_option("--max-anisotropy", bound.max_anisotropy, "largest size ratio at a node (default 300)")
      ->check(number_in(1.0, big));
  app.add_option("--gradation", bound.gradation, "size gradation beta (0: none)")
      ->check(number_in(1.0, big, false, true));
  app.add_option("--hausd", bound.hausd,
                 "chord tolerance D: sizes from the geometry's principal curvatures, h = sqrt(8 D / |k|) "
                 "in [--hmin, --hmax] (intersected with any other metric; a CAD file with no metric uses it "
                 "with D = 1e-3 of the model's diagonal)")
      ->check(number_in(0.0, big));
}

MetricSpec MetricArgs::spec(bool from_solution) const {
  MetricSpec m = bound;
  const int given = (iso > 0) + !constant.empty() + !bound.solution.empty();
  if (given > 1) throw std::invalid_argument("give one of --metric-iso, --metric-const, --metric-from");
  if (iso > 0) {
    m.kind = MetricSpec::Kind::Isotropic;
    m.h = iso;
  } else if (!constant.empty()) {
    m.kind = MetricSpec::Kind::Constant;
    for (int i = 0; i < 6; ++i) m.voigt[static_cast<std::size_t>(i)] = constant[static_cast<std::size_t>(i)];
  } else if (!bound.solution.empty()) {
    m.kind = MetricSpec::Kind::FromSolution;
  }
  // Options of the error estimator mean nothing with a metric that does not come from a
  // solution (--metric-iso, --metric-const, a case's, the geometry's): refused, not ignored.
  if (!from_solution && m.kind != MetricSpec::Kind::FromSolution) {
    const std::string metric = m.kind == MetricSpec::Kind::Isotropic ? "; --metric-iso fixes the sizes itself"
                               : m.kind == MetricSpec::Kind::Constant
                                   ? "; --metric-const fixes the sizes itself"
                                   : "";
    for (const auto& [opt, name] : {std::pair{complexity_opt_, "--complexity"},
                                    {tol_opt_, "--complexity-tol"},
                                    {p_opt_, "--p"},
                                    {field_opt_, "--field"}})
      if (opt != nullptr && opt->count() > 0)
        throw std::invalid_argument(fmt::format(
            "{} applies to a metric built from a solution (--metric-from, or adapt){}", name, metric));
  }
  m.p = (p == "inf" || p == "infinity") ? std::numeric_limits<double>::infinity() : std::stod(p);
  if (m.h_min > 0 && m.h_max > 0 && m.h_min > m.h_max)
    throw std::invalid_argument(fmt::format("--hmin {} is larger than --hmax {}", m.h_min, m.h_max));
  return m;
}

}  // namespace aniquad::cli
