#include "mesher/core/refined_metric.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "mesher/core/metric.hpp"

namespace aniquad {

RefinedNear::RefinedNear(const MetricField& base, std::vector<Spot> spots)
    : base_(base), spots_(std::move(spots)) {
  for (const Spot& s : spots_)
    if (!(s.radius > 0.0) || !(s.factor >= 1.0) || !s.centre.allFinite())
      throw std::invalid_argument(
          "refined metric: a spot needs a finite centre, radius > 0 and factor >= 1 (radius " +
          std::to_string(s.radius) + ", factor " + std::to_string(s.factor) + ")");
}

double RefinedNear::scale(const Vec3& x) const {
  double s = 1.0;
  for (const Spot& p : spots_) {
    const double d2 = (x - p.centre).squaredNorm();
    if (d2 >= 4.0 * p.radius * p.radius) continue;
    const double w = std::clamp(2.0 - std::sqrt(d2) / p.radius, 0.0, 1.0);
    s = std::max(s, 1.0 + (p.factor - 1.0) * w);
  }
  return s;
}

Mat3 RefinedNear::at(const Vec3& x) const {
  const double s = scale(x);
  return s == 1.0 ? base_.at(x) : Mat3(base_.at(x) * (s * s));
}

double RefinedNear::max_factor() const {
  double f = 1.0;
  for (const Spot& p : spots_) f = std::max(f, p.factor);
  return f;
}

std::string RefinedNear::describe() const {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", max_factor());
  return base_.describe() + ", sizes divided by up to " + buf + " near " + std::to_string(spots_.size()) +
         " point" + (spots_.size() == 1 ? "" : "s") + " (surface repair)";
}

double smallest_size(const Mat3& M) {
  return 1.0 / std::sqrt(std::max(metric::eig(M).values.maxCoeff(), 1e-300));
}

}  // namespace aniquad
