// run_adaptive_loop(): the closed loop on the tanh layer problem, and its uniform reference.
#include "fe_bridge/adaptive/adaptive_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "adapt/mesh_metric_field.hpp"
#include "adapt/metric_build.hpp"
#include "fe_bridge/api/complexity_count.hpp"
#include "fe_bridge/solver/grid.hpp"
#include "fe_bridge/solver/poisson.hpp"
#include "fe_bridge/solver/test_problems.hpp"
#include "fe_bridge/transfer/transfer.hpp"
#include "mesher/cases/basic_metrics.hpp"
#include "mesher/core/stopwatch.hpp"
#include "mesher/gmsh/occ_builder.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {

namespace {

void check_options(const AdaptiveLoopOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("adaptive loop: " + what); };
  if (!(o.delta > 0.0)) bad("delta = " + std::to_string(o.delta) + " must be > 0");
  if (o.coarse_n < 2) bad("coarse_n = " + std::to_string(o.coarse_n) + " must be >= 2");
  if (o.cycles < 1) bad("cycles = " + std::to_string(o.cycles) + " must be >= 1");
  if (o.warmup_cycles < 0) bad("warmup_cycles = " + std::to_string(o.warmup_cycles) + " must be >= 0");
  if (o.complexities.empty()) bad("no target complexity");
  for (std::size_t i = 0; i < o.complexities.size(); ++i) {
    if (!(o.complexities[i] > 0.0)) bad("complexity " + std::to_string(o.complexities[i]) + " must be > 0");
    if (i > 0 && o.complexities[i] < o.complexities[i - 1])
      bad("complexities must ascend (" + std::to_string(o.complexities[i]) + " after " +
          std::to_string(o.complexities[i - 1]) + ")");
  }
  if (!std::isfinite(o.quadrature_piece))
    bad("quadrature_piece = " + std::to_string(o.quadrature_piece) + " must be finite (< 0: automatic)");
  for (int n : o.uniform_n)
    if (n < 1) bad("uniform grid n = " + std::to_string(n) + " must be >= 1");
}

double signed_area(const FeMesh& m, std::size_t c) {
  const auto b = static_cast<std::size_t>(m.cell_offsets[c]);
  const int k = m.cell_size(c);
  double a = 0.0;
  for (int i = 0; i < k; ++i) {
    const Vec3& p = m.nodes[static_cast<std::size_t>(m.cell_nodes[b + static_cast<std::size_t>(i)])];
    const Vec3& q =
        m.nodes[static_cast<std::size_t>(m.cell_nodes[b + static_cast<std::size_t>((i + 1) % k)])];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return 0.5 * a;
}

/// Quads whose bilinear map is not orientation preserving at some corner.
long count_nonconvex(const FeMesh& m) {
  long bad = 0;
  for (std::size_t c = 0; c < m.n_cells(); ++c) {
    if (m.cell_size(c) != 4) continue;
    const auto b = static_cast<std::size_t>(m.cell_offsets[c]);
    for (std::size_t i = 0; i < 4; ++i) {
      const Vec3& p = m.nodes[static_cast<std::size_t>(m.cell_nodes[b + (i + 3) % 4])];
      const Vec3& q = m.nodes[static_cast<std::size_t>(m.cell_nodes[b + i])];
      const Vec3& r = m.nodes[static_cast<std::size_t>(m.cell_nodes[b + (i + 1) % 4])];
      if ((r - q).x() * (p - q).y() - (r - q).y() * (p - q).x() <= 0.0) {
        ++bad;
        break;
      }
    }
  }
  return bad;
}

fe::Quadrature quadrature(const AdaptiveLoopOptions& o) {
  return {o.quadrature_piece < 0.0 ? 0.5 * o.delta : o.quadrature_piece};
}

UniformRecord uniform_run(int n, const fe::AnalyticProblem& prob, const fe::Quadrature& quad) {
  const FeMesh mesh = fe::quad_grid(n, n);
  const fe::SolveResult s = fe::solve_poisson(mesh, prob.f, prob.u, quad);
  const fe::ErrorNorms e = fe::errors(mesh, s.u, prob.u, prob.grad, quad);
  return {n, static_cast<long>(mesh.n_nodes()), static_cast<long>(mesh.n_cells()), e.l2, e.h1};
}

MetricSpec metric_spec(const AdaptiveLoopOptions& o, double target) {
  MetricSpec spec = o.metric;
  spec.kind = MetricSpec::Kind::FromSolution;
  spec.complexity = target;
  return spec;
}

/// The state carried from cycle to cycle: the current mesh and its solution.
struct State {
  FeMesh mesh;
  std::vector<double> u;
};

CycleRecord cycle(State& st, const CadModel& square, const AdaptiveLoopOptions& o, double target,
                  const fe::AnalyticProblem& prob) {
  CycleRecord r;
  r.target = target;
  const fe::Quadrature quad = quadrature(o);
  auto t0 = Clock::now();
  const std::vector<NodalField> fields{{"u", 1, st.u}};
  const MetricFieldPtr metric = metric_from_solution(st.mesh, fields, metric_spec(o, target));
  if (const auto* mf = dynamic_cast<const adapt::MeshMetricField*>(metric.get()))
    r.complexity = adapt::complexity(mf->mesh(), mf->metrics());
  r.seconds_metric = seconds_since(t0);
  t0 = Clock::now();
  // (an empty progress function is not passed on: wrapped, it would be called and throw)
  auto mesh = [&](const MetricField& m) {
    return o.pipeline_progress ? mesh_quads(square, m, o.pipeline, o.pipeline_progress)
                               : mesh_quads(square, m, o.pipeline);
  };
  QuadMesh qm = mesh(*metric);
  // N counts quads: off by more than the tolerance, again in the scaled metric, and a third
  // time from the two counts when the second is still off; the nearest kept (as run_mesh).
  r.quads_first = static_cast<long>(qm.mesh.quads.size());
  std::size_t kept = 0;
  const std::vector<CountTry> tries = correct_count(
      target, o.metric.complexity_tol, kCountMeshes, qm, kept,
      [&](double s) {
        std::string stopped;  // if a try cannot be made, the meshes before it stand
        return second_mesh([&] { return mesh(ScaledMetric(metric, s)); }, stopped);
      },
      [](const QuadMesh& m) { return static_cast<double>(m.mesh.quads.size()); },
      [](const QuadMesh& m) { return m.report.status == MeshStatus::Done; });
  r.meshings = static_cast<int>(tries.size());
  r.complexity_scale = tries[kept].scale;
  r.partial = qm.report.status == MeshStatus::Partial;
  r.message = qm.report.message;
  FeMesh next = to_fe_mesh(qm.mesh);
  r.seconds_mesh = seconds_since(t0);
  r.n_nodes = static_cast<long>(next.n_nodes());
  r.n_quads = static_cast<long>(qm.mesh.quads.size());
  r.n_triangles = static_cast<long>(qm.mesh.triangles.size());

  // The previous solution at the new nodes: the warm start an iterative solver would use. The
  // reference solver is direct (LDLT), so it only measures what the transfer loses.
  t0 = Clock::now();
  const FieldTransfer transfer(st.mesh);
  const std::vector<double> warm = transfer.transfer(fields, next.nodes).front().values;
  r.transfer_l2 = fe::errors(next, warm, prob.u, prob.grad, quad).l2;
  std::vector<double> exact(next.n_nodes());
  for (std::size_t i = 0; i < exact.size(); ++i) exact[i] = prob.u(next.nodes[i]);
  r.interp_l2 = fe::errors(next, exact, prob.u, prob.grad, quad).l2;
  r.n_nonconvex = count_nonconvex(next);
  r.seconds_transfer = seconds_since(t0);

  t0 = Clock::now();
  const fe::SolveResult s = fe::solve_poisson(next, prob.f, prob.u, quad);
  const fe::ErrorNorms e = fe::errors(next, s.u, prob.u, prob.grad, quad);
  const double far = 5.0 * o.delta * std::sqrt(2.0);  // |x + y − 1| = √2 × distance to the line
  r.l2_far = fe::errors(next, s.u, prob.u, prob.grad, quad, [far](const Vec3& x) {
               return std::abs(x.x() + x.y() - 1.0) > far;
             }).l2;
  r.seconds_solve = seconds_since(t0);
  r.l2 = e.l2;
  r.h1 = e.h1;
  for (std::size_t i = 0; i < warm.size(); ++i)
    r.transfer_max_change = std::max(r.transfer_max_change, std::abs(warm[i] - s.u[i]));
  st.mesh = std::move(next);
  st.u = s.u;
  return r;
}

}  // namespace

std::vector<CycleRecord> AdaptiveLoopResult::last_cycles() const {
  std::vector<CycleRecord> out;
  for (std::size_t i = 0; i < cycles.size(); ++i)
    if (i + 1 == cycles.size() || cycles[i + 1].target != cycles[i].target) out.push_back(cycles[i]);
  std::stable_sort(out.begin(), out.end(),
                   [](const CycleRecord& a, const CycleRecord& b) { return a.target < b.target; });
  return out;
}

FeMesh to_fe_mesh(const OutputMesh& in) {
  FeMesh m;
  m.nodes = in.nodes;
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    if (std::abs(m.nodes[i].z()) > 1e-9)
      throw std::invalid_argument("mesh: node " + std::to_string(i) + " has z = " +
                                  std::to_string(m.nodes[i].z()) + ", the plane z = 0 is needed");
    m.nodes[i].z() = 0.0;
  }
  for (const auto& q : in.quads) m.add_cell({q[0], q[1], q[2], q[3]});
  for (const auto& t : in.triangles) m.add_cell({t[0], t[1], t[2]});
  {
    std::vector<std::uint8_t> used(m.nodes.size(), 0);
    for (const auto k : m.cell_nodes) used[static_cast<std::size_t>(k)] = 1;
    for (std::size_t i = 0; i < used.size(); ++i)
      if (!used[i])
        throw std::invalid_argument("mesh: node " + std::to_string(i) + " (" +
                                    fmt::format("{:.17g}", m.nodes[i].x()) + ", " +
                                    fmt::format("{:.17g}", m.nodes[i].y()) +
                                    ") is in no cell (the stiffness matrix would be singular)");
  }
  for (std::size_t c = 0; c < m.n_cells(); ++c) {
    const double a = signed_area(m, c);
    const bool quad = c < in.quads.size();
    const std::size_t id = quad ? c : c - in.quads.size();
    if (a == 0.0 || !std::isfinite(a)) {
      std::string at;
      for (auto k = m.cell_offsets[c]; k < m.cell_offsets[c + 1]; ++k) {
        const Vec3& x = m.nodes[static_cast<std::size_t>(m.cell_nodes[static_cast<std::size_t>(k)])];
        at += fmt::format(" {} ({:.17g}, {:.17g})", m.cell_nodes[static_cast<std::size_t>(k)], x.x(), x.y());
      }
      throw std::invalid_argument(std::string(quad ? "quad " : "triangle ") + std::to_string(id) +
                                  " is degenerate (area " + fmt::format("{:.3g}", a) + "; nodes" + at + ")");
    }
    if (a < 0.0) {  // the surface's outward side is −z: keep the first node, reverse the rest
      auto b = m.cell_nodes.begin() + m.cell_offsets[c];
      std::reverse(b + 1, m.cell_nodes.begin() + m.cell_offsets[c + 1]);
    }
  }
  return m;
}

CadModel unit_square_model() {
  OccBuilder occ("unit square");
  occ.rectangle(Vec3(0, 0, 0), 1.0, 1.0);
  return occ.finish();
}

RateFit fit_rates(const std::vector<long>& n_nodes, const std::vector<double>& l2,
                  const std::vector<double>& h1) {
  if (n_nodes.size() < 2 || l2.size() != n_nodes.size() || h1.size() != n_nodes.size())
    throw std::invalid_argument("rate fit: " + std::to_string(n_nodes.size()) + " node counts, " +
                                std::to_string(l2.size()) + " and " + std::to_string(h1.size()) +
                                " errors (need >= 2 of each, as many)");
  auto slope = [&](const std::vector<double>& e) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(e.size());
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (n_nodes[i] <= 0 || !(e[i] > 0))
        throw std::invalid_argument("rate fit: point " + std::to_string(i) + " is (" +
                                    std::to_string(n_nodes[i]) + ", " + std::to_string(e[i]) +
                                    "), values must be > 0");
      const double x = std::log(static_cast<double>(n_nodes[i])), y = std::log(e[i]);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double d = n * sxx - sx * sx;
    if (!(d > 0)) throw std::invalid_argument("rate fit: all node counts equal");
    return (n * sxy - sx * sy) / d;
  };
  return {slope(l2), slope(h1)};
}

AdaptiveLoopResult run_adaptive_loop(const AdaptiveLoopOptions& o) {
  check_options(o);
  const GmshSession gmsh;  // one session for the whole loop (nested, reference counted)
  const fe::AnalyticProblem prob = fe::tanh_problem(o.delta);
  // The domain is known exactly, so it is built once from the CAD primitive rather than
  // recovered from each mesh's boundary (prior_domain would give the same square, rebuilt
  // every cycle through Gmsh).
  const CadModel square = unit_square_model();
  AdaptiveLoopResult res;
  State st{fe::quad_grid(o.coarse_n, o.coarse_n), {}};
  st.u = fe::solve_poisson(st.mesh, prob.f, prob.u, quadrature(o)).u;
  res.coarse = uniform_run(o.coarse_n, prob, quadrature(o));
  const std::size_t n_targets = o.complexities.size();
  for (std::size_t t = 0; t < n_targets; ++t)
    for (int k = 0, n = o.cycles + (t == 0 ? o.warmup_cycles : 0); k < n; ++k) {
      const double target = o.complexities[o.descending ? n_targets - 1 - t : t];
      res.cycles.push_back(cycle(st, square, o, target, prob));
      res.cycles.back().cycle = k;
      if (o.on_cycle) o.on_cycle(res.cycles.back());
    }
  std::vector<int> grids = o.uniform_n;
  if (grids.empty())
    for (const CycleRecord& r : res.last_cycles())
      grids.push_back(
          std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(r.n_nodes)))) - 1));
  std::sort(grids.begin(), grids.end());
  grids.erase(std::unique(grids.begin(), grids.end()), grids.end());
  for (int n : grids) res.uniform.push_back(uniform_run(n, prob, quadrature(o)));
  res.final_mesh = std::move(st.mesh);
  res.final_u = std::move(st.u);
  return res;
}

}  // namespace aniquad
