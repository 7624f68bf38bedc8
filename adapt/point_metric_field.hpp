#pragma once
// A metric field known at scattered points: at(x) is the log-Euclidean average of the k
// nearest points' metrics with modified Shepard weights ((r − dᵢ) / (r dᵢ))², r the distance to
// the (k+1)-th nearest point, so a point entering the neighbourhood enters with weight 0 and
// the field is continuous everywhere (no jumps where the nearest cell of a mesh would switch:
// a curve's metric length integrates to tolerance). Exactly the stored metric at a point.
// Queries are const and thread-safe.
#include <memory>
#include <string>
#include <vector>

#include "mesher/core/metric_field.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::adapt {

class PointMetricField final : public MetricField {
 public:
  /// One SPD metric per point; k ≥ 1 neighbours. Throws std::invalid_argument on a size
  /// mismatch, no point, or a metric that is not SPD ("metric at point 7 is not SPD").
  PointMetricField(std::vector<Vec3> points, std::vector<Mat3> metrics, std::string name, int k = 8);
  ~PointMetricField() override;
  PointMetricField(const PointMetricField&) = delete;
  PointMetricField& operator=(const PointMetricField&) = delete;

  [[nodiscard]] Mat3 at(const Vec3& x) const override;  ///< O(log n + k)
  [[nodiscard]] std::string describe() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aniquad::adapt
