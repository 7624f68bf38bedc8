#pragma once
// The PatchMetric of a CAD patch: r(u,v) from its Surface, M(u,v) = Jᵀ M3D(r(u,v)) J with
// J = [r_u r_v] (eq. A3) from the MetricField.
#include <span>
#include <vector>

#include "mesher/core/metric_field.hpp"
#include "mesher/core/patch_metric.hpp"
#include "mesher/core/surface.hpp"

namespace aniquad {

class SurfaceMetric final : public PatchMetric {
 public:
  /// Both references must outlive the object.
  SurfaceMetric(const Surface& surface, const MetricField& field) : surface_(surface), field_(field) {}
  void eval(const Vec2& uv, Vec3* xyz, Mat2* M) const override;
  /// Batched eval (one Surface::evaluate call): xyz and M have uv.size() entries (or are empty).
  void eval_batch(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Mat2> M) const;

 private:
  const Surface& surface_;
  const MetricField& field_;
};

/// Whether (u,v) point q is inside the domain bounded by `loops` (the even-odd rule over all).
[[nodiscard]] bool inside_loops(std::span<const std::vector<Vec2>> loops, const Vec2& q);

/// The complexity ∫ √det M du dv (the expected number of unit quads) of the domain bounded by
/// `loops`: sampled at the centres of the cells of an n × n grid over their bounding box that are
/// inside it, each sample weighing √det M × the cell's area.
struct ComplexitySamples {
  std::vector<Vec2> uv;
  std::vector<double> w;
  double total = 0.0;  ///< the sum of w
};
[[nodiscard]] ComplexitySamples sample_complexity(std::span<const std::vector<Vec2>> loops,
                                                  const SurfaceMetric& sm, int n);

}  // namespace aniquad
