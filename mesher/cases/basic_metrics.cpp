#include "mesher/cases/basic_metrics.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mesher/core/metric.hpp"

namespace aniquad {

ConstantMetric::ConstantMetric(const Mat3& M) : M_(M) {
  if (!M.allFinite() || !metric::is_spd(M)) {
    std::ostringstream s;
    s << "ConstantMetric: the tensor is not symmetric positive definite: [" << M.row(0) << "; " << M.row(1)
      << "; " << M.row(2) << "]";
    throw std::invalid_argument(s.str());
  }
}

std::string ConstantMetric::describe() const {
  std::ostringstream s;
  s.precision(17);
  s << "constant [" << M_(0, 0) << " " << M_(1, 1) << " " << M_(2, 2) << " " << M_(0, 1) << " " << M_(1, 2)
    << " " << M_(0, 2) << "] (xx yy zz xy yz xz)";
  return s.str();
}

IsotropicMetric::IsotropicMetric(double h) : h_(h) {
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("IsotropicMetric: size h = " + std::to_string(h) +
                                " must be positive and finite");
  M_ = Mat3::Identity() / (h * h);
}

std::string IsotropicMetric::describe() const {
  std::ostringstream s;
  s.precision(17);
  s << "isotropic h=" << h_;
  return s.str();
}

ScaledMetric::ScaledMetric(MetricFieldPtr base, double s) : base_(std::move(base)), s_(s) {
  if (!base_) throw std::invalid_argument("ScaledMetric: no field to scale");
  if (!(s > 0.0) || !std::isfinite(s))
    throw std::invalid_argument("ScaledMetric: factor " + std::to_string(s) + " must be positive and finite");
}

std::string ScaledMetric::describe() const {
  std::ostringstream s;
  s.precision(6);
  s << base_->describe() << ", scaled by " << s_;
  return s.str();
}

}  // namespace aniquad
