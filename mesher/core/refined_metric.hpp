#pragma once
// A metric field made finer near given points: the pipeline's last repair on the surface. Where
// a patch cannot be made valid at the sizes asked (a curvature finer than the size, a strip
// narrower than it), the job is meshed again with the sizes divided near the bad faces.
#include <string>
#include <vector>

#include "mesher/core/metric_field.hpp"

namespace aniquad {

/// base's metric scaled by s(x)² (sizes divided by s): s = the largest over the spots of a
/// plateau of `factor` within `radius` of the spot's centre, falling linearly to 1 at twice
/// the radius (graded, so the background meshes it smoothly); 1 away from every spot. Holds a
/// reference to `base`, which must outlive it.
class RefinedNear final : public MetricField {
 public:
  struct Spot {
    Vec3 centre;
    double radius;  ///< > 0
    double factor;  ///< ≥ 1
  };
  RefinedNear(const MetricField& base, std::vector<Spot> spots);
  [[nodiscard]] Mat3 at(const Vec3& x) const override;
  [[nodiscard]] std::string describe() const override;
  /// The scale s(x) (1 away from every spot).
  [[nodiscard]] double scale(const Vec3& x) const;
  [[nodiscard]] const std::vector<Spot>& spots() const { return spots_; }
  /// The largest factor of the spots (1 without any).
  [[nodiscard]] double max_factor() const;
  [[nodiscard]] const MetricField& base() const { return base_; }

 private:
  const MetricField& base_;
  std::vector<Spot> spots_;
};

/// The smallest size the metric M asks for: 1/√λmax.
[[nodiscard]] double smallest_size(const Mat3& M);

}  // namespace aniquad
