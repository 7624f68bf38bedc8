#pragma once
// The metric field interface: a 3×3 SPD tensor M3D = Σ eᵢeᵢᵀ/hᵢ² at any 3D point.
#include <memory>
#include <string>

#include "mesher/core/types.hpp"

namespace aniquad {

class MetricField {
 public:
  virtual ~MetricField() = default;
  /// The 3D metric at point x. Must be symmetric positive definite.
  [[nodiscard]] virtual Mat3 at(const Vec3& x) const = 0;
  /// A short human-readable description (for provenance attributes).
  [[nodiscard]] virtual std::string describe() const = 0;
};

using MetricFieldPtr = std::shared_ptr<const MetricField>;

}  // namespace aniquad
