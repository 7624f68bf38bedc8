#include "adapt/point_metric_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "adapt/point_cloud_tree.hpp"
#include "mesher/core/metric.hpp"

namespace aniquad::adapt {

struct PointMetricField::Impl {
  std::vector<Vec3> points;
  std::vector<Mat3> metrics, logs;
  std::string name;
  int k = 8;
  PointCloud cloud{nullptr};
  std::unique_ptr<PointTree> tree;
};

PointMetricField::PointMetricField(std::vector<Vec3> points, std::vector<Mat3> metrics, std::string name,
                                   int k)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (points.empty() || points.size() != metrics.size())
    throw std::invalid_argument("point metric field: " + std::to_string(metrics.size()) + " metrics for " +
                                std::to_string(points.size()) + " points");
  m.points = std::move(points);
  m.metrics = std::move(metrics);
  m.name = std::move(name);
  m.k = std::max(1, k);
  m.logs.reserve(m.metrics.size());
  for (std::size_t i = 0; i < m.metrics.size(); ++i) {
    if (!metric::is_spd(m.metrics[i]))
      throw std::invalid_argument("point metric field: metric at point " + std::to_string(i) + " is not SPD");
    m.logs.push_back(metric::log(m.metrics[i]));
  }
  m.cloud.pts = &m.points;
  m.tree = std::make_unique<PointTree>(3, m.cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
}

PointMetricField::~PointMetricField() = default;

Mat3 PointMetricField::at(const Vec3& x) const {
  const Impl& m = *impl_;
  constexpr int kMax = 32;
  const int want = std::min(std::min(m.k, kMax - 1) + 1, static_cast<int>(m.points.size()));
  std::array<std::size_t, kMax> idx{};
  std::array<double, kMax> d2{};
  const std::size_t n = m.tree->knnSearch(x.data(), static_cast<std::size_t>(want), idx.data(), d2.data());
  if (n == 0) return m.metrics.front();
  if (d2[0] == 0.0 || n == 1) return m.metrics[idx[0]];
  // r: the distance of the point just outside the k used (the farthest found when n ≤ k).
  const std::size_t used = n > static_cast<std::size_t>(m.k) ? n - 1 : n;
  const double r = n > static_cast<std::size_t>(m.k) ? std::sqrt(d2[n - 1]) : 2.0 * std::sqrt(d2[n - 1]);
  Mat3 L = Mat3::Zero();
  double sw = 0.0;
  for (std::size_t i = 0; i < used; ++i) {
    const double d = std::sqrt(d2[i]);
    const double w = std::pow(std::max(r - d, 0.0) / (r * d), 2);
    L += w * m.logs[idx[i]];
    sw += w;
  }
  if (!(sw > 0.0)) return m.metrics[idx[0]];  // every used point as far as r: the nearest
  return metric::exp(Mat3(L / sw));
}

std::string PointMetricField::describe() const {
  return "PointMetricField '" + impl_->name + "': " + std::to_string(impl_->points.size()) + " points, " +
         std::to_string(impl_->k) + " nearest, log-Euclidean";
}

}  // namespace aniquad::adapt
