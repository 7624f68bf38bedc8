// Per-entity quality measures and the Histogram / Stats accumulators (see quality.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "mesher/core/metric.hpp"
#include "mesher/core/quality.hpp"

namespace aniquad {

// ---- Histogram, Stats ---------------------------------------------------------------------

Histogram::Histogram(double lo_, double hi_, int n_bins) : lo(lo_), hi(hi_) {
  if (n_bins < 1 || !(lo_ < hi_)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "Histogram: %d bins on [%.6g, %.6g) is not a binning", n_bins, lo_, hi_);
    throw std::invalid_argument(buf);
  }
  counts.assign(static_cast<std::size_t>(n_bins), 0);
}

void Histogram::add(double x) {
  if (std::isnan(x) || counts.empty()) return;
  if (x < lo) {
    ++underflow;
  } else if (x >= hi) {
    ++overflow;
  } else {
    // Round-off can put x just below hi into bin n; clamp.
    const auto k = std::min(static_cast<std::size_t>((x - lo) / bin_width()), counts.size() - 1);
    ++counts[k];
  }
}

std::int64_t Histogram::total() const {
  std::int64_t t = underflow + overflow;
  for (auto c : counts) t += c;
  return t;
}

void Histogram::merge(const Histogram& other) {
  if (other.counts.empty()) return;
  if (counts.empty()) {
    *this = other;
    return;
  }
  if (lo != other.lo || hi != other.hi || counts.size() != other.counts.size()) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "Histogram::merge: %zu bins on [%.6g, %.6g) vs %zu bins on [%.6g, %.6g)",
                  counts.size(), lo, hi, other.counts.size(), other.lo, other.hi);
    throw std::invalid_argument(buf);
  }
  for (std::size_t k = 0; k < counts.size(); ++k) counts[k] += other.counts[k];
  underflow += other.underflow;
  overflow += other.overflow;
}

void Stats::add(double x) {
  if (std::isnan(x)) return;
  min = std::min(min, x);
  max = std::max(max, x);
  sum += x;
  ++n;
}

void Stats::merge(const Stats& o) {
  min = std::min(min, o.min);
  max = std::max(max, o.max);
  sum += o.sum;
  n += o.n;
}

// ---- per-entity measures ------------------------------------------------------------------

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;

struct Corner {
  Vec2 du, dv;  // to the next node, to the previous node
  const Mat2* M;
};

int corners(const Mesh& m, FaceH f, std::array<Corner, 4>& out) {
  const auto n = m.face_nodes(f);
  const int k = m.face_size(f);
  for (int i = 0; i < k; ++i) {
    const Vec2& p = m.uv(n[i]);
    out[i] = Corner{m.uv(n[(i + 1) % k]) - p, m.uv(n[(i + k - 1) % k]) - p, &m.metric(n[i])};
  }
  return k;
}

// sin of the metric angle: the cross product of M^(1/2)du and M^(1/2)dv is
// det(M^(1/2)) (du × dv) = sqrt(det M) (du × dv); normalised by the metric lengths.
double corner_sine(const Corner& c) {
  const Mat2& M = *c.M;
  const double det = std::max(0.0, M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0));
  const double cross = c.du.x() * c.dv.y() - c.du.y() * c.dv.x();
  const double l = metric::length(c.du, M) * metric::length(c.dv, M);
  return l > 0.0 ? std::sqrt(det) * cross / l : 0.0;  // a zero-length edge is degenerate
}
}  // namespace

double metric_edge_length(const Mesh& m, EdgeH e) {
  const HalfedgeH h = Mesh::halfedge(e, 0);
  const NodeH a = m.from_node(h);
  const NodeH b = m.to_node(h);
  return metric::length(m.uv(a), m.uv(b), m.metric(a), m.metric(b));
}

int metric_corner_angles(const Mesh& m, FaceH f, std::array<double, 4>& deg) {
  std::array<Corner, 4> c;
  const int k = corners(m, f, c);
  for (int i = 0; i < k; ++i) deg[i] = kDeg * metric::angle(*c[i].M, c[i].du, c[i].dv);
  return k;
}

FaceAngles metric_angles(const Mesh& m, FaceH f) {
  std::array<double, 4> deg{};
  const int k = metric_corner_angles(m, f, deg);
  return FaceAngles{*std::min_element(deg.begin(), deg.begin() + k),
                    *std::max_element(deg.begin(), deg.begin() + k)};
}

double scaled_jacobian(const Mesh& m, FaceH f) {
  std::array<Corner, 4> c;
  const int k = corners(m, f, c);
  double s = std::numeric_limits<double>::infinity();
  for (int i = 0; i < k; ++i) s = std::min(s, corner_sine(c[i]));
  // A triangle's best minimum corner sine is sin 60° (equilateral); scale it to 1.
  return k == 3 ? s * (2.0 / std::sqrt(3.0)) : s;
}

std::vector<double> face_scaled_jacobians(const Mesh& m) {
  std::vector<double> out(static_cast<std::size_t>(m.n_faces_allocated()),
                          std::numeric_limits<double>::quiet_NaN());
  m.for_each_face([&](FaceH f) { out[static_cast<std::size_t>(f.idx)] = scaled_jacobian(m, f); });
  return out;
}

TriangleAspect triangle_aspect(const Mesh& m, FaceH f) {
  if (!m.is_triangle(f)) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "triangle_aspect: face %d has %d sides", f.idx, m.face_size(f));
    throw std::invalid_argument(buf);
  }
  const auto n = m.face_nodes(f);
  const std::array<Mat2, 3> Ms{m.metric(n[0]), m.metric(n[1]), m.metric(n[2])};
  const std::array<double, 3> w{1.0, 1.0, 1.0};
  const metric::Eig2 e = metric::eig(metric::interpolate(Ms, w));
  // Eigenvalues ascending: the smaller one is the larger size h = 1/sqrt(λ).
  const Vec2 e_big = e.vectors.col(0);
  const Vec2 e_small = e.vectors.col(1);
  auto extent = [&](const Vec2& d) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (int i = 0; i < 3; ++i) {
      const double t = d.dot(m.uv(n[i]));
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    return hi - lo;
  };
  TriangleAspect a;
  a.ratio = extent(e_big) / extent(e_small);
  a.anisotropy = std::sqrt(e.values(1) / e.values(0));
  return a;
}

}  // namespace aniquad
