#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "adapt/hessian.hpp"
#include "fe_bridge/solver/grid.hpp"
#include "tests/support/random_mesh.hpp"

namespace aniquad::adapt {
namespace {

NodalField sample(const FeMesh& m, const std::function<double(const Vec3&)>& f,
                  const std::string& name = "u") {
  NodalField u{name, 1, {}};
  for (const Vec3& x : m.nodes) u.values.push_back(f(x));
  return u;
}

int count_cells(const FeMesh& m, int size) {
  int n = 0;
  for (std::size_t c = 0; c < m.n_cells(); ++c) n += m.cell_size(c) == size;
  return n;
}

TEST(HessianQuadraticFit, ExactForQuadraticsOnRandomMixedMeshes) {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(-3.0, 3.0);
    const FeMesh m = test::random_mixed_mesh(6 + static_cast<int>(seed), 9, seed, 0.35);
    ASSERT_GT(count_cells(m, 3), 10);
    ASSERT_GT(count_cells(m, 4), 10);
    const double c[6] = {U(rng), U(rng), U(rng), U(rng), U(rng), U(rng)};
    const NodalField u = sample(m, [&](const Vec3& x) {
      return c[0] + c[1] * x.x() + c[2] * x.y() + c[3] * x.x() * x.x() + c[4] * x.x() * x.y() +
             c[5] * x.y() * x.y();
    });
    Mat3 exact = Mat3::Zero();
    exact.topLeftCorner<2, 2>() << 2 * c[3], c[4], c[4], 2 * c[5];
    const MeshGraph g = build_graph(m);
    const auto H = recover_hessian(m, g, u, 0);
    ASSERT_EQ(H.size(), m.n_nodes());
    int n_boundary = 0;
    for (std::size_t i = 0; i < H.size(); ++i) {
      n_boundary += g.is_boundary[i];
      EXPECT_LT((H[i] - exact).norm(), 1e-9 * exact.norm())
          << "node " << i << (g.is_boundary[i] ? " (boundary)" : "");
    }
    EXPECT_EQ(n_boundary, 2 * (6 + static_cast<int>(seed) + 9));  // boundary nodes were checked too
  }
}

TEST(HessianQuadraticFit, ExactOnTiltedPlaneIn3D) {
  for (std::uint32_t seed = 11; seed <= 13; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Mat3 R = test::random_rotation(seed);
    const FeMesh m = test::transformed(test::random_mixed_mesh(9, 8, seed), R, Vec3(0.3, -1.0, 2.0));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(-2.0, 2.0);
    Mat3 A;
    for (int k = 0; k < 9; ++k) A(k / 3, k % 3) = U(rng);
    A = 0.5 * (A + A.transpose()).eval();
    const Vec3 b(U(rng), U(rng), U(rng));
    const NodalField u = sample(m, [&](const Vec3& x) { return x.dot(A * x) + b.dot(x) + 1.0; });
    const Vec3 n = R.col(2);  // the plane's normal
    const Mat3 P = Mat3::Identity() - n * n.transpose();
    const Mat3 exact = P * (2.0 * A) * P;
    const auto H = recover_hessian(m, u, 0);
    for (std::size_t i = 0; i < H.size(); ++i) {
      EXPECT_LT((H[i] - exact).norm(), 1e-8 * exact.norm()) << "node " << i;
      EXPECT_LT((H[i] * n).norm(), 1e-9 * exact.norm()) << "node " << i;
    }
  }
}

TEST(HessianQuadraticFit, CylinderAxialQuadraticIsExact) {
  // u = z² on a cylinder: the tangential Hessian is 2 e_z e_zᵀ at every node, boundary too.
  const FeMesh m = test::cylinder_grid(12, 8, 2.0, 1.5, 1.0);
  const NodalField u = sample(m, [](const Vec3& x) { return x.z() * x.z(); });
  const auto H = recover_hessian(m, u, 0);
  Mat3 exact = Mat3::Zero();
  exact(2, 2) = 2.0;
  for (std::size_t i = 0; i < H.size(); ++i) EXPECT_LT((H[i] - exact).norm(), 1e-9) << "node " << i;
}

TEST(HessianQuadraticFit, SurfaceHessianIsTangentialAndSymmetric) {
  const FeMesh m = test::sphere_cap(10, 5, 1.0);
  const NodalField u = sample(m, [](const Vec3& x) { return x.x() * x.x() + 3 * x.y() * x.z(); });
  const MeshGraph g = build_graph(m);
  const auto H = recover_hessian(m, g, u, 0);
  for (std::size_t i = 0; i < H.size(); ++i) {
    EXPECT_LT((H[i] - H[i].transpose()).norm(), 1e-12 * (1 + H[i].norm())) << "node " << i;
    EXPECT_LT((H[i] * g.frame[i].n).norm(), 1e-12 * (1 + H[i].norm())) << "node " << i;
    EXPECT_NEAR(g.frame[i].n.dot(m.nodes[i]), 1.0, 0.02) << "node " << i << ": outward unit normal";
  }
}

TEST(HessianMethods, BothConvergeOnSmoothFieldOnRegularMeshes) {
  // u = sin(2x) cos(3y): max error over all nodes, including the boundary ones.
  auto f = [](const Vec3& x) { return std::sin(2 * x.x()) * std::cos(3 * x.y()); };
  auto exact = [](const Vec3& x) {
    Mat3 H = Mat3::Zero();
    H(0, 0) = -4 * std::sin(2 * x.x()) * std::cos(3 * x.y());
    H(1, 1) = -9 * std::sin(2 * x.x()) * std::cos(3 * x.y());
    H(0, 1) = H(1, 0) = -6 * std::cos(2 * x.x()) * std::sin(3 * x.y());
    return H;
  };
  for (const bool quads : {true, false})
    for (const HessianMethod method : {HessianMethod::QuadraticFit, HessianMethod::GradientRecovery}) {
      SCOPED_TRACE(std::string(quads ? "quads" : "triangles") +
                   (method == HessianMethod::QuadraticFit ? ", quadratic fit" : ", gradient recovery"));
      std::vector<double> err;
      for (const int n : {8, 16, 32}) {
        const FeMesh m = quads ? fe::quad_grid(n, n) : fe::tri_grid(n, n);
        const auto H = recover_hessian(m, sample(m, f), 0, {.method = method});
        double e = 0.0, eb = 0.0;
        const MeshGraph g = build_graph(m);
        for (std::size_t i = 0; i < H.size(); ++i)
          (g.is_boundary[i] ? eb : e) =
              std::max(g.is_boundary[i] ? eb : e, (H[i] - exact(m.nodes[i])).norm());
        err.push_back(e);
        std::cout << (quads ? "quads" : "tris") << " method " << static_cast<int>(method) << " n " << n
                  << " interior " << e << " boundary " << eb << "\n";
      }
      EXPECT_GT(err[0] / err[1], 1.6);
      EXPECT_GT(err[1] / err[2], 1.6);
    }
}

TEST(GradientRecovery, ExactForLinearFieldsOnRandomMixedMeshes) {
  for (std::uint32_t seed = 21; seed <= 23; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FeMesh m = test::random_mixed_mesh(7, 9, seed, 0.4);
    const NodalField u = sample(m, [](const Vec3& x) { return 1.0 - 2.0 * x.x() + 0.5 * x.y(); });
    const auto G = recover_gradient(m, u, 0);
    for (std::size_t i = 0; i < G.size(); ++i)
      EXPECT_LT((G[i] - Vec3(-2.0, 0.5, 0.0)).norm(), 1e-11) << "node " << i;
  }
}

TEST(GradientRecovery, SuperconvergentForQuadraticsOnUniformQuads) {
  // Q1 centroid gradients are exact for quadratics on rectangles, so SPR recovers ∇u exactly.
  const FeMesh m = fe::quad_grid(7, 5);
  const NodalField u =
      sample(m, [](const Vec3& x) { return x.x() * x.x() - 3 * x.x() * x.y() + 2 * x.y() * x.y(); });
  const auto G = recover_gradient(m, u, 0);
  for (std::size_t i = 0; i < G.size(); ++i) {
    const Vec3& x = m.nodes[i];
    EXPECT_LT((G[i] - Vec3(2 * x.x() - 3 * x.y(), -3 * x.x() + 4 * x.y(), 0)).norm(), 1e-11) << "node " << i;
  }
}

TEST(HessianQuadraticFit, MultiComponentFieldUsesTheAskedComponent) {
  const FeMesh m = test::random_mixed_mesh(6, 6, 3);
  NodalField v{"v", 2, {}};
  for (const Vec3& x : m.nodes) v.values.insert(v.values.end(), {x.x() * x.x(), x.y() * x.y()});
  const auto H1 = recover_hessian(m, v, 1);
  for (const Mat3& H : H1) {
    EXPECT_NEAR(H(1, 1), 2.0, 1e-9);
    EXPECT_NEAR(H(0, 0), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace aniquad::adapt
