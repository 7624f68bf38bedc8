#pragma once
// Eigen-only analytic CAD models for the tests of the meshing stages: straight-edged planar
// patches in the plane z = 0 (uv = xy) and an analytic cylinder with a seam. Tags start at 1.
#include <functional>
#include <memory>

#include "mesher/core/cad_model.hpp"
#include "mesher/core/metric_field.hpp"

namespace aniquad::test {

/// A MetricField from a function of x.
class FunctionMetric final : public MetricField {
 public:
  FunctionMetric(std::function<Mat3(const Vec3&)> f, std::string what)
      : f_(std::move(f)), what_(std::move(what)) {}
  [[nodiscard]] Mat3 at(const Vec3& x) const override { return f_(x); }
  [[nodiscard]] std::string describe() const override { return what_; }

 private:
  std::function<Mat3(const Vec3&)> f_;
  std::string what_;
};

/// Isotropic metric of size h everywhere.
std::shared_ptr<MetricField> isotropic_metric(double h);
/// Constant in-plane metric: size h1 along the direction at angle theta (radians) from x, h2
/// across it, and h1 along z.
std::shared_ptr<MetricField> rotated_metric(double h1, double h2, double theta);

/// The unit square [0,1]² as one patch (tag 1) bounded by 4 Line curves (tags 1..4, CCW from
/// the bottom), points 1..4 at (0,0), (1,0), (1,1), (0,1).
CadModel unit_square();
/// The rectangle [0,w]×[0,h] with 4 curves, optionally a square hole [x0,x1]×[y0,y1] (4 more
/// curves, loop clockwise).
CadModel rectangle(double w, double h, bool with_hole);
/// Two unit squares [0,1]² (patch 1) and [1,2]×[0,1] (patch 2) sharing the curve x = 1.
CadModel two_squares();
/// n unit squares side by side along x (patches 1..n); `ring` joins the last to the first
/// through a shared curve (topologically a ring: the chain's first left side is the same
/// curve as its last right side, geometrically placed twice).
CadModel square_chain(int n, bool ring);
/// Three patches meeting along the curve x = 0, y ∈ [0,1] (tag 1): a "book" of three squares
/// in 3D at angles 0°, 120°, 240° about the y axis.
CadModel three_patch_book();
/// A full cylinder r(u,v) = (R cos u, R sin u, v), u ∈ [0,2π], v ∈ [0,H] as one periodic
/// patch (tag 1): bottom circle (curve 1), top circle (curve 2), seam at u = 0 ≡ 2π (curve 3).
CadModel seam_cylinder(double R, double H);

}  // namespace aniquad::test
