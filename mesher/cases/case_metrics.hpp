#pragma once
// The analytic metric fields of the built-in cases (the paper's examples; README "What it gives today"). A
// metric is M = Σ eᵢeᵢᵀ/hᵢ²; for the planar cases the z size is irrelevant (Jᵀ M3D J drops it) and is set to
// the largest in-plane size so M3D stays well conditioned.
#include <string>

#include "mesher/core/metric_field.hpp"

namespace aniquad::cases {

/// plate (paper §4.1): Mₖ has size h_max along diagonal k of [0,1]² and
/// h_max − (h_max − h0)·exp(−dₖ/s) across it (dₖ the distance to the diagonal); M = M₁ ∩ M₂.
struct PlateParams {
  double h_max = 0.2;
  double h0 = 0.005;
  double s = 0.64;
  double scale = 1.0;  ///< multiplies every size
};
class PlateMetric final : public MetricField {
 public:
  explicit PlateMetric(const PlateParams& p);
  [[nodiscard]] Mat3 at(const Vec3& x) const override;
  [[nodiscard]] std::string describe() const override;

 private:
  PlateParams p_;
};

/// wing (paper §4.2): near the leading edge (0,0)–(0.5,2) and the trailing edge (1,0)–(0.9,2)
/// size h along the edge and h − (h − h0)·exp(−d/delta) across it (d the distance to the edge
/// segment); M = M_le ∩ M_te ∩ I/h².
struct WingParams {
  double h = 0.1;
  double h0 = 0.005;
  double delta = 0.1;
  double scale = 1.0;
};
class WingMetric final : public MetricField {
 public:
  explicit WingMetric(const WingParams& p);
  [[nodiscard]] Mat3 at(const Vec3& x) const override;
  [[nodiscard]] std::string describe() const override;

 private:
  WingParams p_;
};

/// nozzle (paper §4.3): with d = z, h₁ = 7.5 − 7.3·exp(−0.05d) along e_z and
/// h₂ = h₃ = min(75 − 73·exp(−0.05d), 10) across.
struct NozzleParams {
  double scale = 1.0;
};
class NozzleMetric final : public MetricField {
 public:
  explicit NozzleMetric(const NozzleParams& p);
  [[nodiscard]] Mat3 at(const Vec3& x) const override;
  [[nodiscard]] std::string describe() const override;

 private:
  NozzleParams p_;
};

/// cylinder (paper §4.4): with θ = atan2(y, x) and d = R·θ, h_θ = c·(0.25 − 0.2375·exp(−d/0.25))
/// along e_θ, h_z = 0.25·c along e_z and along the normal e_r.
struct CylinderParams {
  double c = 1.0;
  double R = 1.0;  ///< the radius of the case geometry (not a user parameter)
  double scale = 1.0;
};
class CylinderMetric final : public MetricField {
 public:
  explicit CylinderMetric(const CylinderParams& p);
  [[nodiscard]] Mat3 at(const Vec3& x) const override;
  [[nodiscard]] std::string describe() const override;

 private:
  CylinderParams p_;
};

}  // namespace aniquad::cases
