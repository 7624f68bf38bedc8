#include <gtest/gtest.h>

#include <cmath>

#include "fe_bridge/solver/grid.hpp"
#include "fe_bridge/solver/poisson.hpp"
#include "fe_bridge/solver/test_problems.hpp"
#include "tests/support/random_mesh.hpp"

namespace aniquad::fe {
namespace {

double max_nodal_error(const FeMesh& m, const std::vector<double>& uh, const ScalarFn& u) {
  double e = 0.0;
  for (std::size_t i = 0; i < m.n_nodes(); ++i) e = std::max(e, std::abs(uh[i] - u(m.nodes[i])));
  return e;
}

TEST(Grid, ConnectivityIsCounterClockwiseRowByRow) {
  const FeMesh q = quad_grid(3, 2);
  ASSERT_EQ(q.n_nodes(), 12u);
  ASSERT_EQ(q.n_cells(), 6u);
  EXPECT_EQ(std::vector<std::int64_t>(q.cell_nodes.begin(), q.cell_nodes.begin() + 4),
            (std::vector<std::int64_t>{0, 1, 5, 4}));
  EXPECT_EQ(q.nodes[5], Vec3(1.0 / 3, 0.5, 0.0));
  const FeMesh t = tri_grid(3, 2);
  ASSERT_EQ(t.n_cells(), 12u);
  EXPECT_EQ(std::vector<std::int64_t>(t.cell_nodes.begin(), t.cell_nodes.begin() + 6),
            (std::vector<std::int64_t>{0, 1, 5, 0, 5, 4}));
  EXPECT_EQ(boundary_nodes(q), (std::vector<int>{0, 1, 2, 3, 4, 7, 8, 9, 10, 11}));
}

TEST(Poisson, PatchTestLinearIsExactOnDistortedMixedMeshes) {
  // The classic patch test: linear boundary data, f = 0, irregular mixed cells: P1 and
  // isoparametric Q1 both contain the linears, so the solution is exact to round-off.
  auto u = [](const Vec3& x) { return 1.0 + 2.0 * x.x() - 3.0 * x.y(); };
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FeMesh m = test::random_mixed_mesh(9, 7, seed, 0.25);
    const SolveResult r = solve_poisson(
        m, [](const Vec3&) { return 0.0; }, u);
    EXPECT_EQ(r.n_unknowns + r.n_dirichlet, static_cast<int>(m.n_nodes()));
    EXPECT_EQ(r.n_dirichlet, 2 * (9 + 7));
    EXPECT_LT(max_nodal_error(m, r.u, u), 1e-12);
    const ErrorNorms e = errors(m, r.u, u, [](const Vec3&) { return Vec2(2.0, -3.0); });
    EXPECT_LT(e.l2, 1e-12);
    EXPECT_LT(e.h1, 1e-11);
  }
}

TEST(Poisson, P1ReproducesLinearWithSource) {
  // −Δu = 0 for linear u even on all-triangle meshes; with f ≠ 0, u = x² + y² (−Δu = −4) is
  // not in P1 — so check the linear one on triangles only here.
  auto u = [](const Vec3& x) { return 0.5 - x.x() + 4.0 * x.y(); };
  const FeMesh m = test::random_mixed_mesh(8, 8, 5, 0.3, 1.0);
  const SolveResult r = solve_poisson(
      m, [](const Vec3&) { return 0.0; }, u);
  EXPECT_LT(max_nodal_error(m, r.u, u), 1e-12);
}

TEST(Poisson, Q1ReproducesBilinearOnRectangles) {
  // u = 1 + x + 2y + 3xy is harmonic and in Q1 on rectangles (non-uniform spacing too).
  auto u = [](const Vec3& x) { return 1.0 + x.x() + 2.0 * x.y() + 3.0 * x.x() * x.y(); };
  FeMesh m = quad_grid(6, 5, Vec2(-1, 0), Vec2(2, 1));
  for (Vec3& x : m.nodes) x.x() = x.x() * std::abs(x.x()), x.y() = x.y() * x.y();  // graded, still rectangles
  const SolveResult r = solve_poisson(
      m, [](const Vec3&) { return 0.0; }, u);
  EXPECT_LT(max_nodal_error(m, r.u, u), 1e-12);
  const ErrorNorms e =
      errors(m, r.u, u, [](const Vec3& x) { return Vec2(1.0 + 3.0 * x.y(), 2.0 + 3.0 * x.x()); });
  EXPECT_LT(e.l2, 1e-12);
  EXPECT_LT(e.h1, 1e-11);
}

TEST(Poisson, ConvergenceRatesOnUniformMeshes) {
  const AnalyticProblem p = smooth_problem();
  for (const bool quads : {true, false}) {
    std::vector<ErrorNorms> e;
    for (const int n : {8, 16, 32}) {
      const FeMesh m = quads ? quad_grid(n, n) : tri_grid(n, n);
      const SolveResult r = solve_poisson(m, p.f, p.u);
      e.push_back(errors(m, r.u, p.u, p.grad));
    }
    for (std::size_t k = 1; k < e.size(); ++k) {
      const double rl2 = std::log2(e[k - 1].l2 / e[k].l2), rh1 = std::log2(e[k - 1].h1 / e[k].h1);
      std::cout << (quads ? "Q1" : "P1") << " rates L2 " << rl2 << " H1 " << rh1 << " (L2 " << e[k].l2
                << ", H1 " << e[k].h1 << ")\n";
      EXPECT_NEAR(rl2, 2.0, 0.1) << (quads ? "Q1" : "P1");
      EXPECT_NEAR(rh1, 1.0, 0.1) << (quads ? "Q1" : "P1");
    }
  }
}

TEST(Poisson, TanhLayerErrorsDecreaseWithRefinement) {
  const AnalyticProblem p = tanh_problem(0.05);
  double last_h1 = INFINITY;
  for (const int n : {16, 32, 64}) {
    const FeMesh m = quad_grid(n, n);
    const SolveResult r = solve_poisson(m, p.f, p.u);
    const ErrorNorms e = errors(m, r.u, p.u, p.grad);
    std::cout << "tanh delta 0.05, Q1 " << n << "x" << n << ": L2 " << e.l2 << " H1 " << e.h1 << "\n";
    EXPECT_LT(e.h1, 0.75 * last_h1);
    last_h1 = e.h1;
  }
}

// s = x + y − 1 has density 1 − |s| on the unit square, so ∫∫ tanh²(s/δ) = 1 − 2δ² ln cosh(1/δ)
// and ∫∫ |∇ tanh(s/δ)|² = 8/(3δ) − (8 ln 2)/3 + 2/3 (to e^(−2/δ)). On a 4 × 4 grid (h = 25δ)
// the plain Gauss rules sample the layer at a handful of points; the composite rule with
// pieces of δ/2 must get both integrals, on quads and on triangles.
TEST(Poisson, CompositeQuadratureMeasuresAnUnresolvedLayer) {
  const double delta = 0.01;
  const AnalyticProblem p = tanh_problem(delta);
  const double l2 = std::sqrt(1 - 2 * delta * delta * std::log(std::cosh(1 / delta)));
  const double h1 = std::sqrt(8 / (3 * delta) - 8 * std::log(2.0) / 3 + 2.0 / 3);
  for (const bool quads : {true, false}) {
    SCOPED_TRACE(quads ? "quads" : "triangles");
    const FeMesh m = quads ? quad_grid(4, 4) : tri_grid(4, 4);
    const std::vector<double> zero(m.n_nodes(), 0.0);  // u_h = 0: the norms of u itself
    const ErrorNorms plain = errors(m, zero, p.u, p.grad);
    const ErrorNorms fine = errors(m, zero, p.u, p.grad, {delta / 2});
    EXPECT_NEAR(fine.l2, l2, 1e-5 * l2);
    EXPECT_NEAR(fine.h1, h1, 1e-4 * h1);
    EXPECT_GT(std::abs(plain.h1 - h1), 0.05 * h1) << "plain rule " << plain.h1 << ", exact " << h1;
  }
}

// The Galerkin solution minimises |u − v|_H1 over the v with its boundary values (Galerkin
// orthogonality), so it is no worse in H1 than the nodal interpolant — provided the load is
// integrated well enough. On a 16 × 16 grid at δ = 0.01 (h = 6δ) the 2 × 2 rule misses the
// layer's load (L2 error 2–3× larger: 0.41 against 0.14 on quads); pieces of δ/2 restore it.
TEST(Poisson, LoadQuadratureKeepsTheGalerkinSolutionOptimalInH1) {
  const double delta = 0.01;
  const AnalyticProblem p = tanh_problem(delta);
  const Quadrature fine{delta / 2};
  for (const bool quads : {true, false}) {
    SCOPED_TRACE(quads ? "quads" : "triangles");
    const FeMesh m = quads ? quad_grid(16, 16) : tri_grid(16, 16);
    std::vector<double> interp(m.n_nodes());
    for (std::size_t i = 0; i < m.n_nodes(); ++i) interp[i] = p.u(m.nodes[i]);
    const double h1_interp = errors(m, interp, p.u, p.grad, fine).h1;
    const ErrorNorms e_fine = errors(m, solve_poisson(m, p.f, p.u, fine).u, p.u, p.grad, fine);
    const ErrorNorms e_plain = errors(m, solve_poisson(m, p.f, p.u).u, p.u, p.grad, fine);
    EXPECT_LE(e_fine.h1, h1_interp);
    EXPECT_GT(e_plain.h1, h1_interp) << "the plain load was expected to lose the optimality";
    EXPECT_GT(e_plain.l2, 2 * e_fine.l2) << "(L2, measured on the fine rule)";
  }
}

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const SolverError& e) {
    return e.what();
  }
  return "(no SolverError)";
}

TEST(Poisson, ErrorsByMessage) {
  auto zero = [](const Vec3&) { return 0.0; };
  FeMesh m = quad_grid(2, 2);
  m.nodes[4].z() = 0.3;
  EXPECT_EQ(message_of([&] { (void)solve_poisson(m, zero, zero); }),
            "mesh: node 4 has z = 0.3, the solver needs z = 0");
  FeMesh cw = quad_grid(2, 2);
  std::swap(cw.cell_nodes[1], cw.cell_nodes[3]);  // cell 0 clockwise
  EXPECT_EQ(message_of([&] { (void)solve_poisson(cw, zero, zero); }),
            "mesh: cell 0 has non-positive area (-0.25), cells must be counter-clockwise");
  const FeMesh ok = quad_grid(2, 2);
  EXPECT_EQ(message_of([&] {
              (void)errors(ok, std::vector<double>(3), zero, [](const Vec3&) { return Vec2(0, 0); });
            }),
            "solution has 3 values, mesh has 9 nodes");
  EXPECT_EQ(message_of([] { (void)quad_grid(0, 3); }), "grid: 0 x 3 cells, need >= 1 x 1");
  EXPECT_EQ(message_of([&] { (void)solve_poisson(ok, zero, zero, {-0.5}); }),
            "quadrature: max_piece = -0.5 must be >= 0");
}

}  // namespace
}  // namespace aniquad::fe
