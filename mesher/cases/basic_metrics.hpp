#pragma once
// Simple metric fields for users and tests.
#include <string>
#include <utility>

#include "mesher/core/metric_field.hpp"

namespace aniquad {

/// The same SPD tensor everywhere. Throws std::invalid_argument if M is not SPD.
class ConstantMetric final : public MetricField {
 public:
  explicit ConstantMetric(const Mat3& M);
  [[nodiscard]] Mat3 at(const Vec3&) const override { return M_; }
  [[nodiscard]] std::string describe() const override;

 private:
  Mat3 M_;
};

/// The isotropic metric I/h² everywhere. Throws std::invalid_argument if h ≤ 0 or not finite.
class IsotropicMetric final : public MetricField {
 public:
  explicit IsotropicMetric(double h);
  [[nodiscard]] Mat3 at(const Vec3&) const override { return M_; }
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] double size() const { return h_; }

 private:
  double h_;
  Mat3 M_;
};

/// Another field times a factor s > 0: sizes divided by √s, the number of quads it holds
/// (∫ √det M over a surface) times s. What the complexity's correction meshes in.
/// Throws std::invalid_argument if s is not positive and finite or the field is null.
class ScaledMetric final : public MetricField {
 public:
  ScaledMetric(MetricFieldPtr base, double s);
  [[nodiscard]] Mat3 at(const Vec3& x) const override { return s_ * base_->at(x); }
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] double factor() const { return s_; }

 private:
  MetricFieldPtr base_;
  double s_;
};

}  // namespace aniquad
