#include "mesher/cases/case.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "mesher/cases/case_geometry.hpp"
#include "mesher/cases/case_metrics.hpp"

namespace aniquad {
namespace {

using Params = std::map<std::string, double>;

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

Params defaults(const std::string& name) {
  if (name == "plate") {
    const cases::PlateParams p;
    return {{"h_max", p.h_max}, {"h0", p.h0}, {"s", p.s}, {"scale", p.scale}};
  }
  if (name == "wing") {
    const cases::WingParams p;
    return {{"h", p.h}, {"h0", p.h0}, {"delta", p.delta}, {"scale", p.scale}};
  }
  if (name == "nozzle") return {{"scale", cases::NozzleParams{}.scale}};
  if (name == "cylinder") {
    const cases::CylinderParams p;
    return {{"c", p.c}, {"scale", p.scale}};
  }
  throw std::invalid_argument("unknown case '" + name + "' (valid: " + join(case_names()) + ")");
}

Params merged(const std::string& name, const Params& overrides) {
  Params p = defaults(name);
  for (const auto& [key, value] : overrides) {
    const auto it = p.find(key);
    if (it == p.end()) {
      std::vector<std::string> keys;
      for (const auto& kv : p) keys.push_back(kv.first);
      throw std::invalid_argument("case '" + name + "': unknown parameter '" + key +
                                  "' (valid: " + join(keys) + ")");
    }
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument("case '" + name + "': parameter '" + key + "' = " + std::to_string(value) +
                                  " must be positive and finite");
    it->second = value;
  }
  return p;
}

}  // namespace

std::vector<std::string> case_names() {
  return {"cylinder", "nozzle", "plate", "wing"};
}

std::map<std::string, double> case_parameters(const std::string& name) {
  return defaults(name);
}

Case make_case(const std::string& name, const std::map<std::string, double>& overrides) {
  Case c;
  c.name = name;
  c.params = merged(name, overrides);
  const Params& p = c.params;
  if (name == "plate") {
    if (p.at("h0") >= p.at("h_max"))
      throw std::invalid_argument("case 'plate': h0 = " + std::to_string(p.at("h0")) +
                                  " must be below h_max = " + std::to_string(p.at("h_max")));
    c.model = cases::plate_geometry();
    c.metric = std::make_shared<cases::PlateMetric>(
        cases::PlateParams{p.at("h_max"), p.at("h0"), p.at("s"), p.at("scale")});
  } else if (name == "wing") {
    if (p.at("h0") >= p.at("h"))
      throw std::invalid_argument("case 'wing': h0 = " + std::to_string(p.at("h0")) +
                                  " must be below h = " + std::to_string(p.at("h")));
    c.model = cases::wing_geometry();
    c.metric = std::make_shared<cases::WingMetric>(
        cases::WingParams{p.at("h"), p.at("h0"), p.at("delta"), p.at("scale")});
  } else if (name == "nozzle") {
    c.model = cases::nozzle_geometry();
    c.metric = std::make_shared<cases::NozzleMetric>(cases::NozzleParams{p.at("scale")});
  } else {  // cylinder (merged() rejected every other name)
    c.model = cases::cylinder_geometry();
    cases::CylinderParams cp;
    cp.c = p.at("c");
    cp.scale = p.at("scale");
    c.metric = std::make_shared<cases::CylinderMetric>(cp);
  }
  c.model.source = "case " + name;
  return c;
}

}  // namespace aniquad
