#include "adapt/gradation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "adapt/adapt_error.hpp"
#include "mesher/core/metric.hpp"

namespace aniquad::adapt {
namespace {

double eta2(const Vec3& d, const Mat3& Mp, double beta) {
  const double l = std::sqrt(std::max(0.0, d.dot(Mp * d)));
  const double eta = 1.0 / (1.0 + l * std::log(beta));
  return eta * eta;
}

// Smallest generalised eigenvalue of (Mq, A): min over v of vᵀMq v / vᵀA v.
double min_ratio(const Mat3& Mq, const Mat3& A) {
  const Eigen::LLT<Mat3> llt(A);
  const Mat3 Linv = llt.matrixL().solve(Mat3::Identity());
  const Mat3 C = Linv * Mq * Linv.transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(0.5 * (C + C.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues()[0];
}

// Propagates p's metric to q; true if q's metric had to shrink.
bool propagate(const Vec3& xp, const Vec3& xq, const Mat3& Mp, Mat3& Mq, double beta, double tol) {
  const Mat3 A = eta2(xq - xp, Mp, beta) * Mp;
  // Most edges hold: Mq − (1 − tol) A positive definite (its leading minors > 0) is the
  // same test as min_ratio ≥ 1 − tol without the factorisation.
  const Mat3 B = Mq - (1.0 - tol) * A;
  if (B(0, 0) > 0.0 && B(0, 0) * B(1, 1) - B(0, 1) * B(1, 0) > 0.0 && B.determinant() > 0.0) return false;
  if (min_ratio(Mq, A) >= 1.0 - tol) return false;
  Mq = metric::intersect(Mq, A);
  return true;
}

}  // namespace

double gradation_ratio(const Vec3& xp, const Vec3& xq, const Mat3& Mp, const Mat3& Mq, double beta) {
  return min_ratio(Mq, eta2(xq - xp, Mp, beta) * Mp);
}

GradationResult gradate(const FeMesh& mesh, const MeshGraph& g, std::vector<Mat3>& M,
                        const GradationOptions& opt) {
  if (!(opt.beta >= 1.0) || !std::isfinite(opt.beta))
    throw AdaptError("options: gradation " + num(opt.beta) + " < 1");
  if (!(opt.tol > 0.0) || opt.max_sweeps < 1)
    throw AdaptError("options: gradation tol " + num(opt.tol) + " and max_sweeps " +
                     std::to_string(opt.max_sweeps) + " must be > 0");
  if (M.size() != mesh.n_nodes())
    throw AdaptError("metric has " + std::to_string(M.size()) + " values, mesh has " +
                     std::to_string(mesh.n_nodes()) + " nodes");
  GradationResult r;
  // An edge whose two metrics have not changed since it was last checked (and then held)
  // holds still: it is skipped, which leaves the result exactly that of checking every
  // edge in every sweep and makes the later sweeps cost only the edges near a change.
  // Stamps count checks: a node's stamp is the check that last changed it, an edge's the
  // check that last looked at it (an edge that changed one of its own nodes is looked at
  // again).
  std::vector<std::uint64_t> node_changed(M.size(), 0), edge_checked(g.edges.size(), 0);
  std::uint64_t clock = 0;
  while (r.sweeps < opt.max_sweeps) {
    ++r.sweeps;
    int changed = 0;
    // Gauss–Seidel sweeps alternately forward and backward over the (id-sorted) edges, so
    // a refinement travels across the mesh in a few sweeps whichever way it has to go.
    const bool forward = r.sweeps % 2 == 1;
    for (std::size_t k = 0; k < g.edges.size(); ++k) {
      const std::size_t e = forward ? k : g.edges.size() - 1 - k;
      const auto& [a, b] = g.edges[e];
      const auto p = static_cast<std::size_t>(a), q = static_cast<std::size_t>(b);
      if (std::max(node_changed[p], node_changed[q]) < edge_checked[e]) continue;
      ++clock;
      if (propagate(mesh.nodes[p], mesh.nodes[q], M[p], M[q], opt.beta, opt.tol)) {
        ++changed;
        node_changed[q] = clock;
      }
      if (propagate(mesh.nodes[q], mesh.nodes[p], M[q], M[p], opt.beta, opt.tol)) {
        ++changed;
        node_changed[p] = clock;
      }
      edge_checked[e] = clock;
    }
    r.n_updates += changed;
    if (changed == 0) {
      r.converged = true;
      break;
    }
  }
  return r;
}

}  // namespace aniquad::adapt
