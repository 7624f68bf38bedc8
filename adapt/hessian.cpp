#include "adapt/hessian.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "adapt/adapt_error.hpp"

namespace aniquad::adapt {
namespace {

using MatX = Eigen::MatrixXd;

struct PatchFit {
  MatX coef;  ///< polynomial coefficients (rows) × right-hand sides (columns)
  Mat2 A;     ///< whitening map w = A ξ from tangent coordinates
  double rcond = 0.0;
  bool ok = false;
};

// Least-squares polynomial fit (degree 1 or 2) in whitened coordinates: rotating into the
// principal axes of the patch and scaling each by its extent makes the conditioning
// independent of the size and the stretching of the prior cells (adapted meshes are
// anisotropic), while an affine change of variables keeps quadratics quadratic.
PatchFit fit(const std::vector<Vec2>& xi, const MatX& rhs, int degree, int min_points, double min_rcond) {
  PatchFit f;
  const auto n = static_cast<Eigen::Index>(xi.size());
  const Eigen::Index m = degree == 1 ? 3 : 6;
  if (n < std::max<Eigen::Index>(m, min_points)) return f;
  Mat2 C = Mat2::Zero();
  for (const Vec2& p : xi) C += p * p.transpose();
  Eigen::SelfAdjointEigenSolver<Mat2> es(C / static_cast<double>(n));
  const Vec2 s2 = es.eigenvalues();
  if (!(s2[0] > 1e-24 * s2[1]) || !(s2[1] > 0.0)) return f;
  f.A = Vec2(1.0 / std::sqrt(s2[0]), 1.0 / std::sqrt(s2[1])).asDiagonal() * es.eigenvectors().transpose();
  MatX V(n, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 w = f.A * xi[static_cast<std::size_t>(i)];
    V(i, 0) = 1.0, V(i, 1) = w.x(), V(i, 2) = w.y();
    if (degree == 2) V(i, 3) = w.x() * w.x(), V(i, 4) = w.x() * w.y(), V(i, 5) = w.y() * w.y();
  }
  Eigen::JacobiSVD<MatX> svd(V, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  f.rcond = sv[m - 1] / sv[0];
  f.coef = svd.solve(rhs);
  f.ok = f.rcond >= min_rcond;
  return f;
}

// Enlarges the patch ring by ring until the fit is well posed; past max_rings, accepts the
// largest patch if it is at least numerically full rank.
template <class Sampler>
PatchFit fit_growing(const MeshGraph& g, int node, int degree, int min_points, const HessianOptions& opt,
                     Sampler&& sample) {
  const int r0 = 1 + (g.is_boundary[static_cast<std::size_t>(node)] ? opt.boundary_extra_rings : 0);
  PatchFit last;
  std::size_t n_last = 0;
  for (int r = r0; r <= std::max(r0, opt.max_rings); ++r) {
    std::vector<Vec2> xi;
    MatX rhs;
    sample(r, xi, rhs);
    if (r > r0 && xi.size() == n_last) break;  // the patch stopped growing: whole mesh
    n_last = xi.size();
    last = fit(xi, rhs, degree, min_points, opt.min_rcond);
    if (last.ok) return last;
  }
  if (last.rcond > 1e-10) return last;
  throw AdaptError("node " + std::to_string(node) + ": no well-posed " +
                   (degree == 2 ? std::string("quadratic") : std::string("linear")) + " patch within " +
                   std::to_string(opt.max_rings) + " rings (" + std::to_string(n_last) + " points)");
}

std::vector<double> component_values(const FeMesh& m, const NodalField& f, int comp) {
  check_field(m, f, comp);
  std::vector<double> u(m.n_nodes());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = f.at(i, comp);
  return u;
}

Vec3 cell_gradient(const FeMesh& m, std::size_t c, const std::vector<double>& u) {
  auto x = [&](int k) { return m.nodes[static_cast<std::size_t>(cell_node(m, c, k))]; };
  auto v = [&](int k) { return u[static_cast<std::size_t>(cell_node(m, c, k))]; };
  Eigen::Matrix<double, 3, 2> J;
  Vec2 du;
  if (m.cell_size(c) == 3) {
    J << x(1) - x(0), x(2) - x(0);
    du << v(1) - v(0), v(2) - v(0);
  } else {  // bilinear map on [-1,1]², derivatives at the centroid
    J << 0.25 * ((x(1) - x(0)) + (x(2) - x(3))), 0.25 * ((x(3) - x(0)) + (x(2) - x(1)));
    du << 0.25 * ((v(1) - v(0)) + (v(2) - v(3))), 0.25 * ((v(3) - v(0)) + (v(2) - v(1)));
  }
  const Mat2 JtJ = J.transpose() * J;
  return J * JtJ.ldlt().solve(du);
}

std::vector<Vec3> gradients_of(const FeMesh& m, const std::vector<double>& u) {
  std::vector<Vec3> G(m.n_cells());
  for (std::size_t c = 0; c < G.size(); ++c) G[c] = cell_gradient(m, c, u);
  return G;
}

// u ≈ a + bξ + cη + dξ² + eξη + fη² over the node patch of node i (whitened coordinates).
PatchFit nodal_quadratic(const FeMesh& m, const MeshGraph& g, const std::vector<double>& u, std::size_t i,
                         const HessianOptions& opt) {
  const auto T = g.frame[i].T();
  auto sample = [&](int rings, std::vector<Vec2>& xi, MatX& rhs) {
    const std::vector<int> nodes = node_patch(m, g, static_cast<int>(i), rings);
    rhs.resize(static_cast<Eigen::Index>(nodes.size()), 1);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const auto j = static_cast<std::size_t>(nodes[k]);
      xi.push_back(T.transpose() * (m.nodes[j] - m.nodes[i]));
      rhs(static_cast<Eigen::Index>(k), 0) = u[j];
    }
  };
  return fit_growing(g, static_cast<int>(i), 2, std::max(6, opt.min_points), opt, sample);
}

std::vector<Vec3> spr_gradient(const FeMesh& m, const MeshGraph& g, const std::vector<double>& u,
                               const HessianOptions& opt) {
  const std::vector<Vec3> G = gradients_of(m, u);
  std::vector<Vec3> out(m.n_nodes());
  for (std::size_t i = 0; i < m.n_nodes(); ++i) {
    const auto T = g.frame[i].T();
    if (g.is_boundary[i]) {
      // SPR is superconvergent on the symmetric patches of interior nodes only; on the
      // one-sided patch of a boundary node it extrapolates the O(h) oscillation of the P1
      // cell gradients, which method (b)'s second differentiation would turn into an O(1)
      // error. There the gradient of the least-squares quadratic of the nodal values is O(h²).
      const PatchFit f = nodal_quadratic(m, g, u, i, opt);
      out[i] = T * (f.A.transpose() * Vec2(f.coef(1, 0), f.coef(2, 0)));
      continue;
    }
    auto sample = [&](int rings, std::vector<Vec2>& xi, MatX& rhs) {
      const std::vector<int> cells = cell_patch(m, g, static_cast<int>(i), rings);
      rhs.resize(static_cast<Eigen::Index>(cells.size()), 2);
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const auto c = static_cast<std::size_t>(cells[k]);
        xi.push_back(T.transpose() * (g.cell_centroid[c] - m.nodes[i]));
        rhs.row(static_cast<Eigen::Index>(k)) = (T.transpose() * G[c]).transpose();
      }
    };
    const PatchFit f = fit_growing(g, static_cast<int>(i), 1, 3, opt, sample);
    // Values are fitted directly (not differentiated), so the whitening does not enter.
    out[i] = T * f.coef.row(0).transpose();
  }
  return out;
}

std::vector<Mat3> quadratic_fit(const FeMesh& m, const MeshGraph& g, const std::vector<double>& u,
                                const HessianOptions& opt) {
  std::vector<Mat3> H(m.n_nodes());
  for (std::size_t i = 0; i < m.n_nodes(); ++i) {
    PatchFit f = nodal_quadratic(m, g, u, i, opt);
    // Quadratic coefficients at round-off level of the data are noise (a linear field must
    // give H = 0, not an arbitrary anisotropic tensor once normalised by lp_metric).
    const double noise =
        1e2 * std::numeric_limits<double>::epsilon() / f.rcond * f.coef.col(0).head<3>().cwiseAbs().sum();
    if (f.coef.col(0).tail<3>().cwiseAbs().maxCoeff() <= noise) f.coef.col(0).tail<3>().setZero();
    Mat2 Hw;
    Hw << 2.0 * f.coef(3, 0), f.coef(4, 0), f.coef(4, 0), 2.0 * f.coef(5, 0);
    const Mat2 Ht = f.A.transpose() * Hw * f.A;  // back from whitened coordinates
    const auto T = g.frame[i].T();
    H[i] = T * Ht * T.transpose();
  }
  return H;
}

std::vector<Mat3> gradient_recovery_hessian(const FeMesh& m, const MeshGraph& g, const std::vector<double>& u,
                                            const HessianOptions& opt) {
  const std::vector<Vec3> grad = spr_gradient(m, g, u, opt);
  std::vector<Mat3> H(m.n_nodes(), Mat3::Zero());
  std::vector<double> gk(m.n_nodes());
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < gk.size(); ++i) gk[i] = grad[i][k];
    const std::vector<Vec3> dgk = spr_gradient(m, g, gk, opt);
    for (std::size_t i = 0; i < gk.size(); ++i) H[i].row(k) = dgk[i].transpose();
  }
  for (std::size_t i = 0; i < H.size(); ++i) {
    const Vec3& n = g.frame[i].n;
    const Mat3 P = Mat3::Identity() - n * n.transpose();
    H[i] = P * (0.5 * (H[i] + H[i].transpose())) * P;
  }
  return H;
}

}  // namespace

std::vector<Mat3> recover_hessian(const FeMesh& mesh, const MeshGraph& graph, const NodalField& field,
                                  int component, const HessianOptions& opt) {
  const std::vector<double> u = component_values(mesh, field, component);
  if (opt.method == HessianMethod::QuadraticFit) return quadratic_fit(mesh, graph, u, opt);
  return gradient_recovery_hessian(mesh, graph, u, opt);
}

std::vector<Mat3> recover_hessian(const FeMesh& mesh, const NodalField& field, int component,
                                  const HessianOptions& opt) {
  return recover_hessian(mesh, build_graph(mesh), field, component, opt);
}

std::vector<Vec3> recover_gradient(const FeMesh& mesh, const MeshGraph& graph, const NodalField& field,
                                   int component, const HessianOptions& opt) {
  return spr_gradient(mesh, graph, component_values(mesh, field, component), opt);
}

std::vector<Vec3> recover_gradient(const FeMesh& mesh, const NodalField& field, int component,
                                   const HessianOptions& opt) {
  return recover_gradient(mesh, build_graph(mesh), field, component, opt);
}

std::vector<Vec3> cell_gradients(const FeMesh& mesh, const NodalField& field, int component) {
  return gradients_of(mesh, component_values(mesh, field, component));
}

}  // namespace aniquad::adapt
