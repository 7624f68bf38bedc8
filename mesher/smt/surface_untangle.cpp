#include "mesher/smt/surface_untangle.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "mesher/core/surface_check.hpp"

namespace aniquad::smt {
namespace {

/// A node's star on the surface: per face its corners' points and normals, the node's own
/// recomputed for each candidate position.
struct Star3 {
  const Mesh& m;
  const Surface& s;
  NodeH n;
  struct Face {
    int k = 0;
    int self = 0;
    std::array<Vec3, 4> x;
    std::array<Vec3, 4> nrm;
  };
  std::vector<Face> faces;

  void gather() {
    faces.clear();
    for (const FaceH f : m.faces_around(n)) {
      Face& F = faces.emplace_back();
      const auto ns = m.face_nodes(f);
      F.k = m.face_size(f);
      for (int i = 0; i < F.k; ++i) {
        if (ns[i] == n) F.self = i;
        F.x[i] = m.xyz(ns[i]);
        F.nrm[i] = corner_normal(m, s, f, ns[i]);
      }
    }
  }

  /// Smallest corner sine on the surface with the node at x, normal nx (pole: kept as gathered).
  [[nodiscard]] double score(const Vec3& x, const Vec3& nx, bool own_normal) const {
    double worst = 1.0;
    for (const Face& F : faces) {
      std::array<Vec3, 4> p = F.x;
      std::array<Vec3, 4> nr = F.nrm;
      p[F.self] = x;
      if (own_normal) nr[F.self] = nx;
      const Vec3 area = face_vector_area({p.data(), static_cast<std::size_t>(F.k)});
      for (int j = 0; j < F.k; ++j) {
        const Vec3 e1 = p[(j + 1) % F.k] - p[j], e2 = p[(j + F.k - 1) % F.k] - p[j];
        worst = std::min(worst, corner_sine_on_surface(e1, e2, nr[j], area));
      }
    }
    return worst;
  }
};

bool improve(Ctx& c, const Surface& s, NodeH n) {
  Mesh& m = c.m;
  if (is_fixed(m, n) || m.is_isolated(n) || m.is_pole(n)) return false;
  Star3 st{m, s, n, {}};
  st.gather();
  c.star.gather(m, n);
  auto at = [&](const Vec2& p, Vec3& x, Vec3& nx) {
    Vec3 a, b;
    s.evaluate({&p, 1}, {&x, 1}, {&a, 1}, {&b, 1});
    nx = a.cross(b);
  };
  // A collapsing edge counts as a corner of sine length / 0.4, as in the (u,v) repair.
  auto shortest = [&](const Vec2& q) {
    double l = 1e300;
    for (std::size_t e = 0; e < c.star.nbr.size(); ++e)
      l = std::min(l, metric::length(q, c.star.nbr[e], m.metric(n), *c.star.nbr_M[e]));
    return l / (4.0 * kMinEdgeMetricLength);
  };
  const Vec2 p0 = m.uv(n);
  Vec3 x, nx;
  at(p0, x, nx);
  double f = std::min(st.score(m.xyz(n), nx, true), shortest(p0));
  const double f0 = f;
  double lsum = 0.0;
  for (std::size_t e = 0; e < c.star.nbr.size(); ++e)
    lsum += metric::length(p0, c.star.nbr[e], m.metric(n), *c.star.nbr_M[e]);
  double step = 0.2 * lsum / std::max<std::size_t>(c.star.nbr.size(), 1);
  const Mat2 Si = metric::inv_sqrt(m.metric(n));
  Vec2 p = p0;
  for (int it = 0; it < 40 && step > 1e-3 * 0.2 * lsum && f < 0.5; ++it) {
    int best = -1;
    double fb = f;
    Vec2 qb;
    for (int k = 0; k < 16; ++k) {
      const double t = k * std::numbers::pi / 8.0;
      const Vec2 q = p + step * (Si * Vec2(std::cos(t), std::sin(t)));
      at(q, x, nx);
      const double fk = std::min(st.score(x, nx, true), shortest(q));
      if (fk > fb && c.star.valid_with(q)) fb = fk, best = k, qb = q;
    }
    if (best >= 0) {
      p = qb;
      f = fb;
    } else {
      step *= 0.5;
    }
  }
  if (!(f > f0)) return false;
  move_node(c, n, p);
  return true;
}

}  // namespace

int untangle_on_surface(Ctx& c, const Surface& surface, std::span<const int> faces) {
  int moves = 0;
  for (int round = 0; round < 3; ++round) {
    int moved = 0;
    for (const int fi : faces) {
      const FaceH f(fi);
      if (f.idx < 0 || f.idx >= c.m.n_faces_allocated() || c.m.is_deleted(f)) continue;
      const auto ns = c.m.face_nodes(f);
      for (int i = 0; i < c.m.face_size(f); ++i) moved += improve(c, surface, ns[i]) ? 1 : 0;
    }
    moves += moved;
    if (moved == 0) break;
  }
  return moves;
}

}  // namespace aniquad::smt

namespace aniquad {

int repair_folds_on_surface(Mesh& mesh, const Surface& surface, const PatchMetric* metric,
                            std::span<const int> faces) {
  SmtCounts counts;
  smt::Ctx c{mesh, nullptr, metric, counts, {}, {}, {}, 0.5, {}};
  return smt::untangle_on_surface(c, surface, faces);
}

}  // namespace aniquad
