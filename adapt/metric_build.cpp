#include "adapt/metric_build.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "adapt/adapt_error.hpp"
#include "mesher/core/metric.hpp"

namespace aniquad::adapt {
namespace {

/// A tangent-plane tensor by its eigen-decomposition (values ascending).
struct Local {
  Vec2 mu;
  Mat2 V;
};

struct Bounds {
  double lmin, lmax, aniso2;  // eigenvalue bounds and the squared anisotropy
};

struct Clip {
  Vec2 lam;
  bool hit_min = false, hit_max = false, hit_aniso = false;
};

Clip clip(const Vec2& lam, const Bounds& b) {
  Clip c;
  for (int k = 0; k < 2; ++k) {
    c.lam[k] = std::clamp(lam[k], b.lmin, b.lmax);
    c.hit_max |= lam[k] < b.lmin;  // small eigenvalue ↔ large size
    c.hit_min |= lam[k] > b.lmax;
  }
  const int big = c.lam[1] >= c.lam[0] ? 1 : 0;
  if (c.lam[big] > b.aniso2 * c.lam[1 - big]) {
    c.lam[1 - big] = c.lam[big] / b.aniso2;
    c.hit_aniso = true;
  }
  return c;
}

double complexity_at(double D, const std::vector<Local>& loc, const std::vector<double>& w, const Bounds& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < loc.size(); ++i) sum += w[i] * std::sqrt(clip(D * loc[i].mu, b).lam.prod());
  return sum;
}

Bounds resolve_bounds(const FeMesh& mesh, const MetricOptions& opt, MetricResult& r) {
  Vec3 lo = mesh.nodes.front(), hi = mesh.nodes.front();
  for (const Vec3& x : mesh.nodes) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  const double diag = (hi - lo).norm();
  r.h_max = opt.h_max > 0.0 ? opt.h_max : std::max(diag, opt.h_min);
  r.h_min = opt.h_min > 0.0 ? opt.h_min : 1e-6 * r.h_max;
  return {1.0 / (r.h_max * r.h_max), 1.0 / (r.h_min * r.h_min), opt.max_anisotropy * opt.max_anisotropy};
}

void check_sizes(const FeMesh& mesh, const std::vector<Mat3>& M, const char* what) {
  if (M.size() != mesh.n_nodes())
    throw AdaptError(std::string(what) + " has " + std::to_string(M.size()) + " values, mesh has " +
                     std::to_string(mesh.n_nodes()) + " nodes");
  for (std::size_t i = 0; i < M.size(); ++i)
    if (!M[i].allFinite())
      throw AdaptError(std::string(what) + " is not finite at node " + std::to_string(i));
}

Local local_eig(const MeshGraph& g, std::size_t i, const Mat3& A) {
  const auto T = g.frame[i].T();
  const Mat2 At = T.transpose() * (0.5 * (A + A.transpose())) * T;
  Eigen::SelfAdjointEigenSolver<Mat2> es(At);
  return {es.eigenvalues(), es.eigenvectors()};
}

// Finds D with complexity(D) = N by bisection on log D (complexity is non-decreasing in D),
// then assembles the 3×3 metrics.
MetricResult normalise(const FeMesh& mesh, const MeshGraph& g, const std::vector<Local>& loc,
                       const MetricOptions& opt, MetricResult r) {
  const Bounds b = resolve_bounds(mesh, opt, r);
  const std::vector<double> w = node_weights(mesh, g);
  const double N = opt.target_complexity;
  double raw = 0.0;
  for (std::size_t i = 0; i < loc.size(); ++i) raw += w[i] * std::sqrt(loc[i].mu.prod());
  double lo = std::log(N / raw) - 2.0, hi = lo + 4.0;
  while (complexity_at(std::exp(lo), loc, w, b) > N && lo > -700.0) lo -= 4.0;
  while (complexity_at(std::exp(hi), loc, w, b) < N && hi < 700.0) hi += 4.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (complexity_at(std::exp(mid), loc, w, b) < N ? lo : hi) = mid;
  }
  r.scale = std::exp(0.5 * (lo + hi));
  r.M.resize(loc.size());
  for (std::size_t i = 0; i < loc.size(); ++i) {
    const Clip c = clip(r.scale * loc[i].mu, b);
    r.n_clipped_h_min += c.hit_min, r.n_clipped_h_max += c.hit_max, r.n_clipped_aniso += c.hit_aniso;
    const auto T = g.frame[i].T();
    const Eigen::Matrix<double, 3, 2> TV = T * loc[i].V;
    const Vec3& n = g.frame[i].n;
    r.M[i] = TV * c.lam.asDiagonal() * TV.transpose() + b.lmin * n * n.transpose();
  }
  r.complexity = complexity(mesh, g, r.M);
  if (std::abs(r.complexity - N) > 1e-3 * N)
    r.warnings.push_back("target complexity " + num(N) + " is not reachable within h_min " + num(r.h_min) +
                         ", h_max " + num(r.h_max) + ": got " + num(r.complexity));
  return r;
}

}  // namespace

void check_options(const MetricOptions& o) {
  if (!(o.target_complexity > 0.0) || !std::isfinite(o.target_complexity))
    throw AdaptError("options: target complexity N = " + num(o.target_complexity) + " must be > 0");
  if (o.p != 1.0 && o.p != 2.0 && !(std::isinf(o.p) && o.p > 0.0))
    throw AdaptError("options: p = " + num(o.p) + " is not 1, 2 or inf");
  if (!(o.h_min >= 0.0) || !std::isfinite(o.h_min))
    throw AdaptError("options: h_min " + num(o.h_min) + " must be >= 0 (0 = automatic)");
  if (!(o.h_max >= 0.0) || !std::isfinite(o.h_max))
    throw AdaptError("options: h_max " + num(o.h_max) + " must be >= 0 (0 = automatic)");
  if (o.h_min > 0.0 && o.h_max > 0.0 && o.h_min > o.h_max)
    throw AdaptError("options: h_min " + num(o.h_min) + " > h_max " + num(o.h_max));
  if (!(o.max_anisotropy >= 1.0) || !std::isfinite(o.max_anisotropy))
    throw AdaptError("options: max_anisotropy " + num(o.max_anisotropy) + " < 1");
}

std::vector<double> node_weights(const FeMesh& mesh, const MeshGraph& g) {
  std::vector<double> w(mesh.n_nodes(), 0.0);
  const double gp = 1.0 / std::sqrt(3.0);
  for (std::size_t c = 0; c < mesh.n_cells(); ++c) {
    if (mesh.cell_size(c) == 3) {
      const double a = g.cell_normal[c].norm() / 3.0;
      for (int k = 0; k < 3; ++k) w[static_cast<std::size_t>(cell_node(mesh, c, k))] += a;
      continue;
    }
    auto x = [&](int k) { return mesh.nodes[static_cast<std::size_t>(cell_node(mesh, c, k))]; };
    for (const double s : {-gp, gp})
      for (const double t : {-gp, gp}) {
        const double N[4] = {(1 - s) * (1 - t) / 4, (1 + s) * (1 - t) / 4, (1 + s) * (1 + t) / 4,
                             (1 - s) * (1 + t) / 4};
        const Vec3 xs = 0.25 * ((1 - t) * (x(1) - x(0)) + (1 + t) * (x(2) - x(3)));
        const Vec3 xt = 0.25 * ((1 - s) * (x(3) - x(0)) + (1 + s) * (x(2) - x(1)));
        const double J = xs.cross(xt).norm();
        for (int k = 0; k < 4; ++k) w[static_cast<std::size_t>(cell_node(mesh, c, k))] += N[k] * J;
      }
  }
  return w;
}

double complexity(const FeMesh& mesh, const MeshGraph& g, const std::vector<Mat3>& M) {
  check_sizes(mesh, M, "metric");
  const std::vector<double> w = node_weights(mesh, g);
  double sum = 0.0;
  for (std::size_t i = 0; i < M.size(); ++i) {
    const auto T = g.frame[i].T();
    sum += w[i] * std::sqrt(std::max(0.0, (T.transpose() * M[i] * T).determinant()));
  }
  return sum;
}

double complexity(const FeMesh& mesh, const std::vector<Mat3>& M) {
  return complexity(mesh, build_graph(mesh), M);
}

MetricResult lp_metric(const FeMesh& mesh, const MeshGraph& g, const std::vector<Mat3>& H,
                       const MetricOptions& opt) {
  check_options(opt);
  check_sizes(mesh, H, "Hessian");
  std::vector<Local> loc(H.size());
  double big = 0.0;
  for (std::size_t i = 0; i < H.size(); ++i) {
    loc[i] = local_eig(g, i, H[i]);
    loc[i].mu = loc[i].mu.cwiseAbs();
    big = std::max(big, loc[i].mu.maxCoeff());
  }
  MetricResult r;
  if (!(big > 0.0)) {  // a linear field: nothing to resolve, the coarsest metric allowed
    const Bounds b = resolve_bounds(mesh, opt, r);
    r.M.assign(H.size(), b.lmin * Mat3::Identity());
    r.complexity = complexity(mesh, g, r.M);
    r.warnings.push_back("Hessian vanishes everywhere: metric is h_max everywhere");
    return r;
  }
  // eq. (Loseille–Alauzet, 2D): M_Lp = D det|H|^(-1/(2p+2)) |H|; p = ∞ gives D |H|.
  const double expo = std::isinf(opt.p) ? 0.0 : -1.0 / (2.0 * opt.p + 2.0);
  for (Local& l : loc) {
    l.mu = l.mu.cwiseMax(1e-12 * big);
    l.mu *= std::pow(l.mu.prod(), expo);
  }
  return normalise(mesh, g, loc, opt, std::move(r));
}

MetricResult lp_metric(const FeMesh& mesh, const std::vector<Mat3>& H, const MetricOptions& opt) {
  return lp_metric(mesh, build_graph(mesh), H, opt);
}

MetricResult scale_to_complexity(const FeMesh& mesh, const MeshGraph& g, const std::vector<Mat3>& M,
                                 const MetricOptions& opt) {
  check_options(opt);
  check_sizes(mesh, M, "metric");
  std::vector<Local> loc(M.size());
  for (std::size_t i = 0; i < M.size(); ++i) {
    loc[i] = local_eig(g, i, M[i]);
    if (!(loc[i].mu[0] > 0.0))
      throw AdaptError("metric is not positive definite at node " + std::to_string(i));
  }
  return normalise(mesh, g, loc, opt, MetricResult{});
}

std::vector<Mat3> intersect(const std::vector<Mat3>& A, const std::vector<Mat3>& B) {
  if (A.size() != B.size())
    throw AdaptError("intersect: metric fields have " + std::to_string(A.size()) + " and " +
                     std::to_string(B.size()) + " nodes");
  std::vector<Mat3> out(A.size());
  for (std::size_t i = 0; i < A.size(); ++i) out[i] = metric::intersect(A[i], B[i]);
  return out;
}

}  // namespace aniquad::adapt
