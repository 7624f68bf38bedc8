#include "adapt/zz_indicator.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace aniquad::adapt {
namespace {

// ∫_K |G − ∇u_h|²: G interpolated from the nodes; 3 edge-midpoint rule on triangles (exact:
// ∇u_h constant, G linear), 2×2 Gauss on quads with the Q1 gradient at each Gauss point.
double cell_eta2(const FeMesh& m, const MeshGraph& g, std::size_t c, const std::vector<Vec3>& G,
                 const NodalField& f, int comp, const Vec3& grad_tri) {
  auto x = [&](int k) { return m.nodes[static_cast<std::size_t>(cell_node(m, c, k))]; };
  auto u = [&](int k) { return f.at(static_cast<std::size_t>(cell_node(m, c, k)), comp); };
  auto Gn = [&](int k) { return G[static_cast<std::size_t>(cell_node(m, c, k))]; };
  if (m.cell_size(c) == 3) {
    double s = 0.0;
    for (int k = 0; k < 3; ++k) s += (0.5 * (Gn(k) + Gn((k + 1) % 3)) - grad_tri).squaredNorm();
    return s * g.cell_normal[c].norm() / 3.0;
  }
  const double gp = 1.0 / std::sqrt(3.0);
  double s = 0.0;
  for (const double a : {-gp, gp})
    for (const double b : {-gp, gp}) {
      const double N[4] = {(1 - a) * (1 - b) / 4, (1 + a) * (1 - b) / 4, (1 + a) * (1 + b) / 4,
                           (1 - a) * (1 + b) / 4};
      Eigen::Matrix<double, 3, 2> J;
      J << 0.25 * ((1 - b) * (x(1) - x(0)) + (1 + b) * (x(2) - x(3))),
          0.25 * ((1 - a) * (x(3) - x(0)) + (1 + a) * (x(2) - x(1)));
      const Vec2 du(0.25 * ((1 - b) * (u(1) - u(0)) + (1 + b) * (u(2) - u(3))),
                    0.25 * ((1 - a) * (u(3) - u(0)) + (1 + a) * (u(2) - u(1))));
      const Mat2 JtJ = J.transpose() * J;
      const Vec3 grad = J * JtJ.ldlt().solve(du);
      Vec3 Gq = Vec3::Zero();
      for (int k = 0; k < 4; ++k) Gq += N[k] * Gn(k);
      s += (Gq - grad).squaredNorm() * J.col(0).cross(J.col(1)).norm();
    }
  return s;
}

}  // namespace

ZzResult zz_indicator(const FeMesh& mesh, const MeshGraph& g, const NodalField& field, int component,
                      const MetricOptions& opt, const HessianOptions& hopt) {
  check_options(opt);
  const std::vector<Vec3> G = recover_gradient(mesh, g, field, component, hopt);
  const std::vector<Vec3> raw = cell_gradients(mesh, field, component);
  ZzResult r;
  r.eta.resize(mesh.n_cells());
  std::vector<double> c_node(mesh.n_nodes(), 0.0), area_node(mesh.n_nodes(), 0.0);
  double total = 0.0, c_max = 0.0;
  for (std::size_t c = 0; c < mesh.n_cells(); ++c) {
    const double e2 = cell_eta2(mesh, g, c, G, field, component, raw[c]);
    r.eta[c] = std::sqrt(e2);
    total += e2;
    const double area = g.cell_normal[c].norm();
    const double density = r.eta[c] / area;  // c_K = η_K / |K| (see header)
    c_max = std::max(c_max, density);
    for (int k = 0; k < mesh.cell_size(c); ++k) {
      const auto v = static_cast<std::size_t>(cell_node(mesh, c, k));
      c_node[v] += area * density;
      area_node[v] += area;
    }
  }
  r.eta_global = std::sqrt(total);
  // A field the recovery reproduces exactly (linear) has η = 0: fall back on a uniform density.
  const double floor = c_max > 0.0 ? 1e-12 * c_max : 1.0;
  std::vector<Mat3> base(mesh.n_nodes());
  for (std::size_t i = 0; i < base.size(); ++i) {
    base[i] = std::max(floor, c_node[i] / area_node[i]) * Mat3::Identity();
  }
  r.metric = scale_to_complexity(mesh, g, base, opt);
  return r;
}

}  // namespace aniquad::adapt
