#include "mesher/cases/case_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mesher/core/metric.hpp"

namespace aniquad::cases {
namespace {

/// e e_ᵀ/h_along² + n nᵀ/h_across² + e_z e_zᵀ/h_z², e and n unit vectors in the xy plane.
Mat3 planar_metric(const Vec2& e, double h_along, double h_across, double h_z) {
  Mat3 E;
  E.col(0) = Vec3(e.x(), e.y(), 0.0);
  E.col(1) = Vec3(-e.y(), e.x(), 0.0);
  E.col(2) = Vec3::UnitZ();
  return metric::from_sizes(E, Vec3(h_along, h_across, h_z));
}

double segment_distance(const Vec2& x, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (x - (a + t * ab)).norm();
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

PlateMetric::PlateMetric(const PlateParams& p) : p_(p) {}

Mat3 PlateMetric::at(const Vec3& x) const {
  const double sq = std::sqrt(0.5);
  const Vec2 e1(sq, sq), e2(-sq, sq);                    // diagonals (0,0)–(1,1) and (1,0)–(0,1)
  const double d1 = std::abs(x.x() - x.y()) * sq;        // distance to diagonal 1
  const double d2 = std::abs(x.x() + x.y() - 1.0) * sq;  // distance to diagonal 2
  const double h1 = p_.h_max - (p_.h_max - p_.h0) * std::exp(-d1 / p_.s);
  const double h2 = p_.h_max - (p_.h_max - p_.h0) * std::exp(-d2 / p_.s);
  const double k = p_.scale;
  const Mat3 M1 = planar_metric(e1, k * p_.h_max, k * h1, k * p_.h_max);
  const Mat3 M2 = planar_metric(e2, k * p_.h_max, k * h2, k * p_.h_max);
  return metric::intersect(M1, M2);
}

std::string PlateMetric::describe() const {
  return "plate: M1 ∩ M2, h_max=" + fmt(p_.h_max) + " h0=" + fmt(p_.h0) + " s=" + fmt(p_.s) +
         " scale=" + fmt(p_.scale);
}

WingMetric::WingMetric(const WingParams& p) : p_(p) {}

Mat3 WingMetric::at(const Vec3& x) const {
  const Vec2 xy = x.head<2>();
  const double k = p_.scale;
  Mat3 M = metric::isotropic(k * p_.h);
  const Vec2 edges[2][2] = {{Vec2(0, 0), Vec2(0.5, 2)}, {Vec2(1, 0), Vec2(0.9, 2)}};  // leading, trailing
  for (const auto& edge : edges) {
    const double d = segment_distance(xy, edge[0], edge[1]);
    const double across = p_.h - (p_.h - p_.h0) * std::exp(-d / p_.delta);
    M = metric::intersect(M, planar_metric((edge[1] - edge[0]).normalized(), k * p_.h, k * across, k * p_.h));
  }
  return M;
}

std::string WingMetric::describe() const {
  return "wing: M_le ∩ M_te ∩ iso, h=" + fmt(p_.h) + " h0=" + fmt(p_.h0) + " delta=" + fmt(p_.delta) +
         " scale=" + fmt(p_.scale);
}

NozzleMetric::NozzleMetric(const NozzleParams& p) : p_(p) {}

Mat3 NozzleMetric::at(const Vec3& x) const {
  const double d = x.z();
  const double h1 = p_.scale * (7.5 - 7.3 * std::exp(-0.05 * d));
  const double h2 = p_.scale * std::min(75.0 - 73.0 * std::exp(-0.05 * d), 10.0);
  return Vec3(1.0 / (h2 * h2), 1.0 / (h2 * h2), 1.0 / (h1 * h1)).asDiagonal();
}

std::string NozzleMetric::describe() const {
  return "nozzle: h1 along z, h2=h3 across, d=z, scale=" + fmt(p_.scale);
}

CylinderMetric::CylinderMetric(const CylinderParams& p) : p_(p) {}

Mat3 CylinderMetric::at(const Vec3& x) const {
  const double theta = std::atan2(x.y(), x.x());
  const double d = p_.R * std::max(theta, 0.0);  // θ may round to -1e-17 on the edge θ = 0
  const double k = p_.scale * p_.c;
  const double h_theta = k * (0.25 - 0.2375 * std::exp(-d / 0.25));
  const double h_z = k * 0.25;
  Mat3 E;
  E.col(0) = Vec3(-std::sin(theta), std::cos(theta), 0.0);  // e_θ
  E.col(1) = Vec3::UnitZ();
  E.col(2) = Vec3(std::cos(theta), std::sin(theta), 0.0);  // e_r, the normal
  return metric::from_sizes(E, Vec3(h_theta, h_z, h_z));
}

std::string CylinderMetric::describe() const {
  return "cylinder: h_theta, h_z, d=R*theta, c=" + fmt(p_.c) + " R=" + fmt(p_.R) + " scale=" + fmt(p_.scale);
}

}  // namespace aniquad::cases
