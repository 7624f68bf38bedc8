#include "tests/support/random_mesh.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace aniquad::test {

FeMesh random_mixed_mesh(int nx, int ny, std::uint32_t seed, double jitter, double tri_fraction) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.0, 1.0);
  FeMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      double x = static_cast<double>(i) / nx, y = static_cast<double>(j) / ny;
      const double dx = jitter * U(rng) / nx, dy = jitter * U(rng) / ny;
      if (i > 0 && i < nx) x += dx;
      if (j > 0 && j < ny) y += dy;
      m.nodes.emplace_back(x, y, 0.0);
    }
  const std::int64_t w = nx + 1;
  for (std::int64_t j = 0; j < ny; ++j)
    for (std::int64_t i = 0; i < nx; ++i) {
      const std::int64_t a = j * w + i, b = a + 1, c = (j + 1) * w + i + 1, d = (j + 1) * w + i;
      const bool split = P(rng) < tri_fraction;
      const bool diag02 = P(rng) < 0.5;
      if (!split)
        m.add_cell({a, b, c, d});
      else if (diag02)
        m.add_cell({a, b, c}), m.add_cell({a, c, d});
      else
        m.add_cell({a, b, d}), m.add_cell({b, c, d});
    }
  return m;
}

FeMesh transformed(const FeMesh& m, const Mat3& R, const Vec3& t) {
  FeMesh out = m;
  for (Vec3& x : out.nodes) x = R * x + t;
  return out;
}

FeMesh cylinder_grid(int nt, int nz, double r, double span, double height) {
  FeMesh m;
  for (int j = 0; j <= nz; ++j)
    for (int i = 0; i <= nt; ++i) {
      const double th = span * i / nt;
      m.nodes.emplace_back(r * std::cos(th), r * std::sin(th), height * j / nz);
    }
  const std::int64_t w = nt + 1;
  for (std::int64_t j = 0; j < nz; ++j)
    for (std::int64_t i = 0; i < nt; ++i)
      m.add_cell({j * w + i, j * w + i + 1, (j + 1) * w + i + 1, (j + 1) * w + i});
  return m;
}

FeMesh sphere_cap(int n, std::uint32_t seed, double r) {
  FeMesh m = random_mixed_mesh(n, n, seed);
  for (Vec3& x : m.nodes) {
    const double th = 1.5 - 1.2 * x.y(), ph = 1.4 * x.x();  // polar angle (decreasing: outward), azimuth
    x = r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  }
  return m;
}

Mat3 random_rotation(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Quaterniond q(N(rng), N(rng), N(rng), N(rng));
  return q.normalized().toRotationMatrix();
}

}  // namespace aniquad::test
