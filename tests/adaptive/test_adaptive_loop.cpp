// The closed adaptive loop on the tanh layer problem: the metric's complexity, the number of
// quads it produces, the error gain of one cycle over the uniform grid, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>

#include "adapt/mesh_metric_field.hpp"
#include "adapt/metric_build.hpp"
#include "fe_bridge/adaptive/adaptive_loop.hpp"
#include "fe_bridge/solver/grid.hpp"
#include "fe_bridge/solver/poisson.hpp"
#include "fe_bridge/solver/test_problems.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {

constexpr double kDelta = 0.01;

/// The Q1 solution of the tanh problem on an n × n grid, as a field.
struct Prior {
  FeMesh mesh;
  std::vector<NodalField> fields;
};
Prior prior_solution(int n) {
  const auto prob = fe::tanh_problem(kDelta);
  Prior p{fe::quad_grid(n, n), {}};
  p.fields.push_back({"u", 1, fe::solve_poisson(p.mesh, prob.f, prob.u).u});
  return p;
}

const adapt::MeshMetricField& as_mesh_field(const MetricFieldPtr& m) {
  const auto* f = dynamic_cast<const adapt::MeshMetricField*>(m.get());
  if (f == nullptr) throw std::logic_error("metric_from_solution did not return a MeshMetricField");
  return *f;
}

MetricSpec spec(double n, double gradation) {
  MetricSpec s;
  s.kind = MetricSpec::Kind::FromSolution;
  s.complexity = n;
  s.gradation = gradation;
  return s;
}

// metric_from_solution normalises ∫ √det M = N (lp_metric's bisection), then grades, which
// only shrinks sizes: the ungraded complexity is N, the graded one larger.
TEST(AdaptiveLoop, MetricComplexityIsTheTarget) {
  const Prior p = prior_solution(32);
  for (double n : {250.0, 1000.0, 4000.0}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    const auto raw = metric_from_solution(p.mesh, p.fields, spec(n, 0.0));
    const double c = adapt::complexity(as_mesh_field(raw).mesh(), as_mesh_field(raw).metrics());
    EXPECT_NEAR(c, n, 0.05 * n);
    const auto graded = metric_from_solution(p.mesh, p.fields, spec(n, 1.3));
    const double cg = adapt::complexity(as_mesh_field(graded).mesh(), as_mesh_field(graded).metrics());
    EXPECT_GE(cg, c * (1 - 1e-9));
  }
}

// A quad of unit metric edges has unit metric area, so NQ ≈ ∫ √det M of the metric actually
// meshed: the graded complexity C_g. (Unit equilateral triangles have area √3/4 and pair up
// into quads, NQ ≈ (4/√3)/2 · C_g ≈ 1.15 C_g; the measured count lies between the two.)
TEST(AdaptiveLoop, QuadCountFollowsTheGradedComplexity) {
  const GmshSession gmsh;
  const Prior p = prior_solution(32);
  const CadModel square = unit_square_model();
  for (double n : {250.0, 1000.0}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    const auto metric = metric_from_solution(p.mesh, p.fields, spec(n, 1.3));
    const double cg = adapt::complexity(as_mesh_field(metric).mesh(), as_mesh_field(metric).metrics());
    const QuadMesh q = mesh_quads(square, *metric);
    EXPECT_EQ(q.report.status, MeshStatus::Done) << q.report.message;
    EXPECT_TRUE(q.mesh.triangles.empty());
    const double nq = static_cast<double>(q.mesh.quads.size());
    EXPECT_NEAR(nq, cg, 0.25 * cg) << "NQ " << nq << ", graded complexity " << cg;
    // Every quad is a valid Q1 cell, counter-clockwise once converted.
    const FeMesh fe = to_fe_mesh(q.mesh);
    ASSERT_EQ(fe.n_cells(), q.mesh.quads.size());
  }
}

// One cycle from a coarse grid: the adapted mesh beats the uniform grid of as many nodes.
// δ = 0.05 so that the 32 × 32 grid (h = 0.031) already sees the layer: at δ = 0.01 one cycle
// from it gives cells about as wide as the layer, aligned with it, and the 2 × 2 Gauss load
// quadrature of the solver misses f = 4u(1 − u²)/δ² (the error is O(1) until h⊥ < δ).
TEST(AdaptiveLoop, OneCycleBeatsTheUniformGrid) {
  AdaptiveLoopOptions o;
  o.delta = 0.05;
  o.coarse_n = 32;
  o.complexities = {500};
  o.cycles = 1;
  o.warmup_cycles = 0;
  const AdaptiveLoopResult r = run_adaptive_loop(o);
  ASSERT_EQ(r.cycles.size(), 1U);
  ASSERT_EQ(r.uniform.size(), 1U);
  const CycleRecord& a = r.cycles[0];
  const UniformRecord& u = r.uniform[0];
  EXPECT_NEAR(static_cast<double>(u.n_nodes), static_cast<double>(a.n_nodes), 0.1 * a.n_nodes);
  EXPECT_LT(a.l2, u.l2) << a.n_nonconvex << " non-convex quads, interpolant L2 " << a.interp_l2
                        << "; adapted " << a.l2 << " (" << a.n_nodes << " nodes), uniform " << u.l2 << " ("
                        << u.n_nodes << " nodes)";
  EXPECT_LT(a.h1, u.h1);
  {
    const FeMesh& m = r.final_mesh;
    std::vector<int> used(m.n_nodes(), 0);
    for (auto id : m.cell_nodes) ++used[static_cast<std::size_t>(id)];
    long orphan = 0;
    for (int k : used) orphan += k == 0;
    double area = 0, umax = 0;
    for (std::size_t c = 0; c < m.n_cells(); ++c) {
      const auto b = static_cast<std::size_t>(m.cell_offsets[c]);
      const int k = m.cell_size(c);
      for (int i = 0; i < k; ++i) {
        const Vec3& p = m.nodes[static_cast<std::size_t>(m.cell_nodes[b + i])];
        const Vec3& q = m.nodes[static_cast<std::size_t>(m.cell_nodes[b + (i + 1) % k])];
        area += 0.5 * (p.x() * q.y() - p.y() * q.x());
      }
    }
    for (double v : r.final_u) umax = std::max(umax, std::abs(v));
    EXPECT_EQ(orphan, 0) << "area " << area << " boundary nodes " << fe::boundary_nodes(m).size() << " umax "
                         << umax << " cells " << m.n_cells();
    EXPECT_NEAR(area, 1.0, 1e-9);
    long off = 0;
    for (int n : fe::boundary_nodes(m)) {
      const Vec3& x = m.nodes[static_cast<std::size_t>(n)];
      off += std::min({x.x(), x.y(), 1 - x.x(), 1 - x.y()}) > 1e-9;
    }
    std::map<std::pair<long, long>, int> edges;
    for (std::size_t c = 0; c < m.n_cells(); ++c) {
      const auto b = static_cast<std::size_t>(m.cell_offsets[c]);
      const int k = m.cell_size(c);
      for (int i = 0; i < k; ++i) {
        long p = m.cell_nodes[b + i], q = m.cell_nodes[b + (i + 1) % k];
        ++edges[{std::min(p, q), std::max(p, q)}];
      }
    }
    long triple = 0;
    for (auto& [e, n] : edges) triple += n > 2;
    EXPECT_EQ(off, 0) << "boundary nodes " << fe::boundary_nodes(m).size() << " umax " << umax << " edges>2 "
                      << triple;
  }
  EXPECT_LT(a.l2, r.coarse.l2);
  // The transferred coarse solution is no better than the coarse solution itself.
  EXPECT_GT(a.transfer_l2, a.l2);
  EXPECT_EQ(r.final_u.size(), r.final_mesh.n_nodes());
}

// The loop of example 05 (δ = 0.01) up to N = 4000, three cycles each. Regression: from the
// third cycle at N = 1000 the metric asks for 1000:1 stretching along the layer; the
// background remesher then split edges of (u,v) slivers, putting new nodes on top of their
// opposite corners (a cascade down to coincident nodes), and at N = 4000 the SMT indexed a
// fan in which no side edge had a finite score (a crash); with two more cycles at N = 250 the
// fallback of the SMT, moving leftover triangles along long dual paths, crept down to nodes
// 1e-10 apart (a quad of zero area at N = 4000). Every cycle must stay all-quad with its
// quads within 10 % of N from N = 500 (N counts the graded metric's quads, corrected once by
// a second mesh), and the adapted L2 error must be at least 10× below the uniform grid's with
// as many nodes at every N after the first, 3× at the first (its loop starts from the coarse
// grid: after its two warm-up cycles the layer is still converging, and of N = 250 quads the
// gradation round the layer takes half; the figure there moves with every change of the
// meshes, 3.8–6.7× measured).
TEST(AdaptiveLoop, ExampleLoopToN4000) {
  AdaptiveLoopOptions o;
  // ANIQUAD_TEST_QUICK (quickstart.sh test-asan, ~35x slower): the same chain to N = 1000.
  const bool quick = std::getenv("ANIQUAD_TEST_QUICK") != nullptr;
  o.complexities =
      quick ? std::vector<double>{250, 500, 1000} : std::vector<double>{250, 500, 1000, 2000, 4000};
  o.cycles = 3;  // and the default 2 warm-up cycles at N = 250
  long triangles = 0, partial = 0;
  o.on_cycle = [&](const CycleRecord& c) {
    triangles += c.n_triangles, partial += c.partial;
    EXPECT_GE(c.meshings, 1);
    EXPECT_LE(c.meshings, 3);
    EXPECT_GT(c.l2_far, 0.0);  // the error spread outside the layer: part of the whole
    EXPECT_LT(c.l2_far, c.l2);
    if (c.target >= 500) {
      EXPECT_NEAR(static_cast<double>(c.n_quads) / c.target, 1.0, 0.10)
          << "N " << c.target << " cycle " << c.cycle;
    }
  };
  const AdaptiveLoopResult r = run_adaptive_loop(o);
  EXPECT_EQ(triangles, 0);
  EXPECT_EQ(partial, 0);
  const std::vector<CycleRecord> last = r.last_cycles();
  ASSERT_EQ(last.size(), o.complexities.size());
  ASSERT_EQ(r.uniform.size(), o.complexities.size());
  EXPECT_EQ(r.cycles.size(), 3 * o.complexities.size() + 2);
  for (std::size_t i = 0; i < last.size(); ++i) {
    SCOPED_TRACE("N = " + std::to_string(last[i].target));
    EXPECT_NEAR(static_cast<double>(r.uniform[i].n_nodes), static_cast<double>(last[i].n_nodes),
                0.1 * last[i].n_nodes);
    EXPECT_LT((i == 0 ? 3.0 : 10.0) * last[i].l2, r.uniform[i].l2);
  }
  // The L2 floor of the adaptive-loop issue: with the anisotropy bound at 1e3 (the old default)
  // the last N = 4000 cycle was at 6.5e-4, most of it outside the layer; at 300, 1.6–2.3e-4.
  EXPECT_LT(last.back().l2, quick ? 2e-3 : 4e-4);
  // Every cycle after the first N as a sample (not the last one alone): the L2 rate against
  // nodes at least the optimal Q1 rate's −1 less 0.15 (−1.55 measured).
  std::vector<long> n;
  std::vector<double> l2, h1;
  for (const CycleRecord& c : r.cycles)
    if (c.target != o.complexities.front()) n.push_back(c.n_nodes), l2.push_back(c.l2), h1.push_back(c.h1);
  const RateFit fit = fit_rates(n, l2, h1);
  EXPECT_LT(fit.l2_rate, -0.85);
  EXPECT_LT(fit.h1_rate, -0.5);
}

TEST(AdaptiveLoop, IsDeterministic) {
  AdaptiveLoopOptions o;
  o.coarse_n = 16;
  o.complexities = {300};
  o.cycles = 2;
  o.warmup_cycles = 0;
  const AdaptiveLoopResult a = run_adaptive_loop(o), b = run_adaptive_loop(o);
  ASSERT_EQ(a.final_mesh.nodes.size(), b.final_mesh.nodes.size());
  for (std::size_t i = 0; i < a.final_mesh.nodes.size(); ++i)
    ASSERT_EQ(a.final_mesh.nodes[i], b.final_mesh.nodes[i]) << i;
  EXPECT_EQ(a.final_mesh.cell_nodes, b.final_mesh.cell_nodes);
  EXPECT_EQ(a.final_u, b.final_u);
  ASSERT_EQ(a.cycles.size(), 2U);
  for (std::size_t k = 0; k < a.cycles.size(); ++k) {
    EXPECT_EQ(a.cycles[k].l2, b.cycles[k].l2);
    EXPECT_EQ(a.cycles[k].n_quads, b.cycles[k].n_quads);
  }
}

// descending: the largest N first (with the warm-up cycles, from the coarse grid), each smaller
// N from the finer mesh above it; the tables still see the N ascending.
TEST(AdaptiveLoop, DescendingRunsTheLargestNFirst) {
  AdaptiveLoopOptions o;
  o.complexities = {300, 600};
  o.cycles = 1;
  o.warmup_cycles = 1;
  o.descending = true;
  const AdaptiveLoopResult r = run_adaptive_loop(o);
  ASSERT_EQ(r.cycles.size(), 3U);
  EXPECT_EQ(r.cycles[0].target, 600.0);
  EXPECT_EQ(r.cycles[1].target, 600.0);
  EXPECT_EQ(r.cycles[1].cycle, 1);
  EXPECT_EQ(r.cycles[2].target, 300.0);
  EXPECT_EQ(r.cycles[2].cycle, 0);
  const std::vector<CycleRecord> last = r.last_cycles();
  ASSERT_EQ(last.size(), 2U);
  EXPECT_EQ(last[0].target, 300.0);
  EXPECT_EQ(last[1].target, 600.0);
  for (const CycleRecord& c : r.cycles) {
    EXPECT_EQ(c.n_triangles, 0);
    EXPECT_NEAR(static_cast<double>(c.n_quads) / c.target, 1.0, 0.15) << c.target;
  }
  // the small N starts from the finer mesh: its solution is at least as good as the
  // large N's first cycle from the coarse grid
  EXPECT_LT(r.cycles[2].l2, r.cycles[0].l2);
}

TEST(AdaptiveLoop, RejectsBadOptions) {
  AdaptiveLoopOptions o;
  o.delta = 0.0;
  EXPECT_THROW((void)run_adaptive_loop(o), std::invalid_argument);
  o = {};
  o.complexities = {1000, 500};
  EXPECT_THROW((void)run_adaptive_loop(o), std::invalid_argument);
  o = {};
  o.cycles = 0;
  EXPECT_THROW((void)run_adaptive_loop(o), std::invalid_argument);
  o = {};
  o.warmup_cycles = -1;
  EXPECT_THROW((void)run_adaptive_loop(o), std::invalid_argument);
  o = {};
  o.quadrature_piece = std::nan("");
  EXPECT_THROW((void)run_adaptive_loop(o), std::invalid_argument);
}

// A clockwise quad (outward side −z) is reversed keeping its first node; a CCW one is kept.
TEST(AdaptiveLoop, ToFeMeshMakesCellsCounterClockwise) {
  OutputMesh m;
  m.nodes = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(2, 0, 0), Vec3(2, 1, 0)};
  m.quads = {{0, 1, 2, 3}, {1, 2, 5, 4}};  // the second is clockwise
  const FeMesh fe = to_fe_mesh(m);
  ASSERT_EQ(fe.n_cells(), 2U);
  EXPECT_EQ(std::vector<std::int64_t>(fe.cell_nodes.begin(), fe.cell_nodes.end()),
            (std::vector<std::int64_t>{0, 1, 2, 3, 1, 4, 5, 2}));
  m.nodes[5].z() = 0.1;
  EXPECT_THROW((void)to_fe_mesh(m), std::invalid_argument);
  m.nodes[5].z() = 0.0;
  m.quads[1] = {1, 1, 1, 1};
  EXPECT_THROW((void)to_fe_mesh(m), std::invalid_argument);
  // a node in no cell (the stiffness matrix would be singular) is named
  m.quads[1] = {1, 4, 5, 2};
  m.nodes.emplace_back(3, 3, 0);
  try {
    (void)to_fe_mesh(m);
    ADD_FAILURE() << "no error for a node in no cell";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "mesh: node 6 (3, 3) is in no cell (the stiffness matrix would be singular)");
  }
}

TEST(AdaptiveLoop, FitRatesRecoversExactPowerLaws) {
  const std::vector<long> n{100, 400, 1600, 6400};
  std::vector<double> l2, h1;
  for (long k : n)
    l2.push_back(3.0 / static_cast<double>(k)), h1.push_back(2.0 / std::sqrt(static_cast<double>(k)));
  const RateFit f = fit_rates(n, l2, h1);
  EXPECT_NEAR(f.l2_rate, -1.0, 1e-12);
  EXPECT_NEAR(f.h1_rate, -0.5, 1e-12);
  EXPECT_THROW((void)fit_rates({100}, {1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW((void)fit_rates({100, 200}, {1.0, 0.0}, {1.0, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace aniquad
