#include "fe_bridge/solver/poisson.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

namespace aniquad::fe {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

struct QPoint {
  double a, b, w;  // reference coordinates and weight
};

constexpr int kMaxPieces = 64;  // per side of a cell, bounds the cost of a composite rule

std::vector<QPoint> tri_rule(int degree) {
  if (degree <= 2)
    return {{1.0 / 6, 1.0 / 6, 1.0 / 6}, {2.0 / 3, 1.0 / 6, 1.0 / 6}, {1.0 / 6, 2.0 / 3, 1.0 / 6}};
  // 7-point rule of degree 5 (Radon), weights for the reference triangle of area ½.
  const double a1 = 0.059715871789770, b1 = 0.470142064105115, w1 = 0.132394152788506 / 2;
  const double a2 = 0.797426985353087, b2 = 0.101286507323456, w2 = 0.125939180544827 / 2;
  return {{1.0 / 3, 1.0 / 3, 0.225 / 2},
          {b1, b1, w1},
          {a1, b1, w1},
          {b1, a1, w1},
          {b2, b2, w2},
          {a2, b2, w2},
          {b2, a2, w2}};
}

std::vector<QPoint> quad_rule(int n) {
  const std::vector<std::pair<double, double>> g =
      n == 2 ? std::vector<std::pair<double, double>>{{-1 / std::sqrt(3.0), 1.0}, {1 / std::sqrt(3.0), 1.0}}
             : std::vector<std::pair<double, double>>{
                   {-std::sqrt(0.6), 5.0 / 9}, {0.0, 8.0 / 9}, {std::sqrt(0.6), 5.0 / 9}};
  std::vector<QPoint> r;
  for (const auto& [x, wx] : g)
    for (const auto& [y, wy] : g) r.push_back({x, y, wx * wy});
  return r;
}

/// Shape functions, their physical gradients, the point and the Jacobian determinant.
struct Eval {
  int s = 0;
  std::array<double, 4> N{};
  std::array<Vec2, 4> grad{};
  Vec2 x;
  double detJ = 0.0;
};

Eval evaluate(const FeMesh& m, std::size_t c, double a, double b) {
  Eval e;
  e.s = m.cell_size(c);
  std::array<Vec2, 4> dN;
  if (e.s == 3) {
    e.N = {1 - a - b, a, b, 0};
    dN = {Vec2(-1, -1), Vec2(1, 0), Vec2(0, 1), Vec2(0, 0)};
  } else {
    e.N = {(1 - a) * (1 - b) / 4, (1 + a) * (1 - b) / 4, (1 + a) * (1 + b) / 4, (1 - a) * (1 + b) / 4};
    dN = {Vec2(-(1 - b), -(1 - a)) / 4, Vec2(1 - b, -(1 + a)) / 4, Vec2(1 + b, 1 + a) / 4,
          Vec2(-(1 + b), 1 - a) / 4};
  }
  Mat2 J = Mat2::Zero();
  e.x = Vec2::Zero();
  for (int k = 0; k < e.s; ++k) {
    const Vec3& p =
        m.nodes[static_cast<std::size_t>(m.cell_nodes[static_cast<std::size_t>(m.cell_offsets[c] + k)])];
    J += p.head<2>() * dN[static_cast<std::size_t>(k)].transpose();
    e.x += e.N[static_cast<std::size_t>(k)] * p.head<2>();
  }
  e.detJ = J.determinant();
  const Mat2 JinvT = J.inverse().transpose();
  for (int k = 0; k < e.s; ++k) e.grad[static_cast<std::size_t>(k)] = JinvT * dN[static_cast<std::size_t>(k)];
  return e;
}

int node_of(const FeMesh& m, std::size_t c, int k) {
  return static_cast<int>(m.cell_nodes[static_cast<std::size_t>(m.cell_offsets[c] + k)]);
}

std::vector<QPoint> rule(const FeMesh& m, std::size_t c, bool high) {
  if (m.cell_size(c) == 3) return tri_rule(high ? 5 : 2);
  return quad_rule(high ? 3 : 2);
}

/// Pieces along a side of physical length len so that each is at most h (1 when h = 0).
int pieces(double len, double h) {
  if (!(h > 0.0)) return 1;
  return std::clamp(static_cast<int>(std::ceil(len / h - 1e-9)), 1, kMaxPieces);
}

double side(const FeMesh& m, std::size_t c, int a, int b) {
  return (m.nodes[static_cast<std::size_t>(node_of(m, c, a))] -
          m.nodes[static_cast<std::size_t>(node_of(m, c, b))])
      .norm();
}

/// The cell's rule, composite when the cell is larger than q.max_piece: a quad is split into
/// ka × kb equal squares of its reference square (ka, kb from the sides along ξ and η, so an
/// aligned stretched quad is cut along its length only), a triangle into k² equal triangles.
std::vector<QPoint> composite_rule(const FeMesh& m, std::size_t c, bool high, const Quadrature& q) {
  const std::vector<QPoint> base = rule(m, c, high);
  if (!(q.max_piece > 0.0)) return base;
  std::vector<QPoint> out;
  if (m.cell_size(c) == 4) {
    const int ka = pieces(std::max(side(m, c, 0, 1), side(m, c, 3, 2)), q.max_piece);
    const int kb = pieces(std::max(side(m, c, 0, 3), side(m, c, 1, 2)), q.max_piece);
    if (ka == 1 && kb == 1) return base;
    const double sa = 1.0 / ka, sb = 1.0 / kb;  // half-widths of a piece in [-1, 1]
    for (int i = 0; i < ka; ++i)
      for (int j = 0; j < kb; ++j)
        for (const QPoint& p : base)
          out.push_back({-1 + (2 * i + 1 + p.a) * sa, -1 + (2 * j + 1 + p.b) * sb, p.w * sa * sb});
    return out;
  }
  const int k = pieces(std::max({side(m, c, 0, 1), side(m, c, 1, 2), side(m, c, 2, 0)}), q.max_piece);
  if (k == 1) return base;
  const double s = 1.0 / k;
  for (int i = 0; i < k; ++i)
    for (int j = 0; i + j < k; ++j)
      for (const QPoint& p : base) {
        out.push_back({(i + p.a) * s, (j + p.b) * s, p.w * s * s});  // upright piece
        if (i + j + 1 < k) out.push_back({(i + 1 - p.a) * s, (j + 1 - p.b) * s, p.w * s * s});  // flipped
      }
  return out;
}

void check_mesh(const FeMesh& m) {
  if (m.n_cells() == 0) throw SolverError("mesh: has no cells");
  double scale = 0.0;
  for (const Vec3& x : m.nodes) scale = std::max(scale, x.head<2>().cwiseAbs().maxCoeff());
  for (std::size_t i = 0; i < m.n_nodes(); ++i)
    if (!m.nodes[i].allFinite() || std::abs(m.nodes[i].z()) > 1e-12 * std::max(1.0, scale))
      throw SolverError("mesh: node " + std::to_string(i) + " has z = " + num(m.nodes[i].z()) +
                        ", the solver needs z = 0");
  for (std::size_t c = 0; c < m.n_cells(); ++c) {
    const int s = m.cell_size(c);
    if (s != 3 && s != 4)
      throw SolverError("mesh: cell " + std::to_string(c) + " has " + std::to_string(s) + " nodes");
    for (int k = 0; k < s; ++k)
      if (node_of(m, c, k) < 0 || node_of(m, c, k) >= static_cast<int>(m.n_nodes()))
        throw SolverError("mesh: cell " + std::to_string(c) + " refers to node " +
                          std::to_string(node_of(m, c, k)));
    for (const QPoint& q : rule(m, c, false)) {
      const double d = evaluate(m, c, q.a, q.b).detJ;
      if (!(d > 0.0))
        throw SolverError("mesh: cell " + std::to_string(c) + " has non-positive area (" +
                          num(s == 3 ? d / 2 : d * 4) + "), cells must be counter-clockwise");
    }
  }
}

void check_quadrature(const Quadrature& q) {
  if (!(q.max_piece >= 0.0) || !std::isfinite(q.max_piece))
    throw SolverError("quadrature: max_piece = " + num(q.max_piece) + " must be >= 0");
}

}  // namespace

std::vector<int> boundary_nodes(const FeMesh& m) {
  std::map<std::pair<int, int>, int> use;
  for (std::size_t c = 0; c < m.n_cells(); ++c)
    for (int k = 0; k < m.cell_size(c); ++k) {
      const int a = node_of(m, c, k), b = node_of(m, c, (k + 1) % m.cell_size(c));
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<int> out;
  for (const auto& [e, n] : use)
    if (n == 1) out.push_back(e.first), out.push_back(e.second);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

SolveResult solve_poisson(const FeMesh& m, const ScalarFn& f, const ScalarFn& g, const Quadrature& quad) {
  check_mesh(m);
  check_quadrature(quad);
  SolveResult r;
  r.u.assign(m.n_nodes(), 0.0);
  std::vector<int> dof(m.n_nodes(), 0);  // ≥ 0: free unknown index; −1: Dirichlet
  for (const int b : boundary_nodes(m)) {
    dof[static_cast<std::size_t>(b)] = -1;
    r.u[static_cast<std::size_t>(b)] = g(m.nodes[static_cast<std::size_t>(b)]);
    ++r.n_dirichlet;
  }
  for (int& d : dof)
    if (d == 0) d = r.n_unknowns++;
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(r.n_unknowns);
  for (std::size_t c = 0; c < m.n_cells(); ++c) {
    const int s = m.cell_size(c);
    Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
    Eigen::Vector4d F = Eigen::Vector4d::Zero();
    // The stiffness needs only the plain rule (exact on parallelograms); the load f may vary
    // on a scale far below the cell (an unresolved layer), hence the composite rule.
    for (const QPoint& q : rule(m, c, false)) {
      const Eval e = evaluate(m, c, q.a, q.b);
      const double wdet = q.w * e.detJ;
      for (int i = 0; i < s; ++i)
        for (int j = 0; j < s; ++j)
          K(i, j) += wdet * e.grad[static_cast<std::size_t>(i)].dot(e.grad[static_cast<std::size_t>(j)]);
    }
    for (const QPoint& q : composite_rule(m, c, quad.max_piece > 0.0, quad)) {
      const Eval e = evaluate(m, c, q.a, q.b);
      const double wf = q.w * e.detJ * f(Vec3(e.x.x(), e.x.y(), 0.0));
      for (int i = 0; i < s; ++i) F[i] += wf * e.N[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < s; ++i) {
      const int di = dof[static_cast<std::size_t>(node_of(m, c, i))];
      if (di < 0) continue;
      rhs[di] += F[i];
      for (int j = 0; j < s; ++j) {
        const auto nj = static_cast<std::size_t>(node_of(m, c, j));
        if (dof[nj] >= 0)
          trip.emplace_back(di, dof[nj], K(i, j));
        else
          rhs[di] -= K(i, j) * r.u[nj];  // eliminated Dirichlet value
      }
    }
  }
  if (r.n_unknowns == 0) return r;
  Eigen::SparseMatrix<double> A(r.n_unknowns, r.n_unknowns);
  A.setFromTriplets(trip.begin(), trip.end());
  r.nnz = A.nonZeros();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success)
    throw SolverError("solve_poisson: factorisation failed (" + std::to_string(r.n_unknowns) + " unknowns)");
  const Eigen::VectorXd x = ldlt.solve(rhs);
  for (std::size_t i = 0; i < m.n_nodes(); ++i)
    if (dof[i] >= 0) r.u[i] = x[dof[i]];
  return r;
}

ErrorNorms errors(const FeMesh& m, const std::vector<double>& uh, const ScalarFn& u, const GradFn& grad_u,
                  const Quadrature& quad, const RegionFn& where) {
  check_mesh(m);
  check_quadrature(quad);
  if (uh.size() != m.n_nodes())
    throw SolverError("solution has " + std::to_string(uh.size()) + " values, mesh has " +
                      std::to_string(m.n_nodes()) + " nodes");
  double l2 = 0.0, h1 = 0.0;
  for (std::size_t c = 0; c < m.n_cells(); ++c)
    for (const QPoint& q : composite_rule(m, c, true, quad)) {
      const Eval e = evaluate(m, c, q.a, q.b);
      double v = 0.0;
      Vec2 gv = Vec2::Zero();
      for (int k = 0; k < e.s; ++k) {
        const double uk = uh[static_cast<std::size_t>(node_of(m, c, k))];
        v += e.N[static_cast<std::size_t>(k)] * uk;
        gv += uk * e.grad[static_cast<std::size_t>(k)];
      }
      const Vec3 x(e.x.x(), e.x.y(), 0.0);
      if (where && !where(x)) continue;
      l2 += q.w * e.detJ * std::pow(u(x) - v, 2);
      h1 += q.w * e.detJ * (grad_u(x) - gv).squaredNorm();
    }
  return {std::sqrt(l2), std::sqrt(h1)};
}

}  // namespace aniquad::fe
