#include "adapt/mesh_metric_field.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "adapt/adapt_error.hpp"
#include "adapt/mesh_graph.hpp"
#include "adapt/point_cloud_tree.hpp"
#include "mesher/core/metric.hpp"

namespace aniquad::adapt {
namespace {

// Weights on the edge a→b (cell positions ka, kb) at the point closest to x; its distance.
double closest_on_edge(const Vec3& x, const Vec3& a, const Vec3& b, double& t) {
  const Vec3 d = b - a;
  t = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - x).norm();
}

}  // namespace

// Per-cell data precomputed once: the cell's plane frame, its nodes in that plane, and a
// bounding sphere for a cheap rejection of far candidates.
struct CellGeo {
  Eigen::Matrix<double, 3, 2> T;
  Vec3 n, o, centre;
  std::array<Vec2, 4> p;
  double radius2 = 0.0;
  bool convex = false;  ///< a strictly convex quad: the half-plane test below is exact
};

struct MeshMetricField::Impl {
  FeMesh mesh;
  std::vector<Mat3> M, logM;
  std::string name;
  MeshGraph graph;
  std::vector<CellGeo> geo;
  PointCloud cloud;
  std::unique_ptr<PointTree> tree;
  std::vector<int> nbr_offset;  ///< cell c's neighbours: nbr[nbr_offset[c] + k] across edge k
  std::vector<int> nbr;         ///< -1 across a boundary (or non-manifold) edge

  // Cell adjacency across edges: edge k of cell c joins its nodes k and k+1.
  void build_neighbours() {
    const std::size_t nc = mesh.n_cells();
    nbr_offset.assign(nc + 1, 0);
    for (std::size_t c = 0; c < nc; ++c) nbr_offset[c + 1] = nbr_offset[c] + mesh.cell_size(c);
    nbr.assign(static_cast<std::size_t>(nbr_offset[nc]), -1);
    struct Half {
      int a, b, slot;
      bool operator<(const Half& o) const {
        return a != o.a ? a < o.a : (b != o.b ? b < o.b : slot < o.slot);
      }
    };
    std::vector<Half> halves;
    halves.reserve(nbr.size());
    for (std::size_t c = 0; c < nc; ++c)
      for (int k = 0; k < mesh.cell_size(c); ++k) {
        const int a = cell_node(mesh, c, k), b = cell_node(mesh, c, (k + 1) % mesh.cell_size(c));
        halves.push_back({std::min(a, b), std::max(a, b), nbr_offset[c] + k});
      }
    std::sort(halves.begin(), halves.end());
    std::vector<int> slot_cell(nbr.size());
    for (std::size_t c = 0; c < nc; ++c)
      for (int k = 0; k < mesh.cell_size(c); ++k)
        slot_cell[static_cast<std::size_t>(nbr_offset[c] + k)] = static_cast<int>(c);
    for (std::size_t i = 0; i < halves.size();) {
      std::size_t j = i;
      while (j < halves.size() && halves[j].a == halves[i].a && halves[j].b == halves[i].b) ++j;
      if (j - i == 2) {  // a manifold interior edge
        const auto s0 = static_cast<std::size_t>(halves[i].slot),
                   s1 = static_cast<std::size_t>(halves[i + 1].slot);
        nbr[s0] = slot_cell[s1], nbr[s1] = slot_cell[s0];
      }
      i = j;
    }
  }

  void build_geo() {
    geo.resize(mesh.n_cells());
    for (std::size_t c = 0; c < geo.size(); ++c) {
      CellGeo& G = geo[c];
      const Frame f = frame_from_normal(graph.cell_normal[c].normalized());
      G.T = f.T(), G.n = f.n, G.o = mesh.nodes[static_cast<std::size_t>(cell_node(mesh, c, 0))];
      G.centre = graph.cell_centroid[c];
      for (int k = 0; k < mesh.cell_size(c); ++k) {
        const Vec3& x = mesh.nodes[static_cast<std::size_t>(cell_node(mesh, c, k))];
        G.p[static_cast<std::size_t>(k)] = G.T.transpose() * (x - G.o);
        G.radius2 = std::max(G.radius2, (x - G.centre).squaredNorm());
      }
      if (mesh.cell_size(c) == 4) {
        G.convex = true;
        for (int k = 0; k < 4; ++k) {
          const Vec2 e0 = G.p[(k + 1) % 4] - G.p[k], e1 = G.p[(k + 2) % 4] - G.p[(k + 1) % 4];
          G.convex = G.convex && e0.x() * e1.y() - e0.y() * e1.x() > 0.0;
        }
      }
    }
  }

  // Inside test and weights in the cell's plane; false if x projects outside.
  bool weights_inside(std::size_t c, const Vec3& x, Location& loc) const {
    const CellGeo& G = geo[c];
    const Vec3 r3 = x - G.centre;
    const double off = G.n.dot(r3);
    if ((r3 - off * G.n).squaredNorm() > G.radius2 * (1 + 1e-9)) return false;  // bounding disc
    const int s = mesh.cell_size(c);
    const auto& p = G.p;
    const Vec2 q = G.T.transpose() * (x - G.o);
    constexpr double eps = 1e-10;
    loc.w.fill(0.0);
    if (s == 3) {
      Mat2 A;
      A << p[1] - p[0], p[2] - p[0];
      const Vec2 b = A.inverse() * (q - p[0]);
      loc.w = {1.0 - b.x() - b.y(), b.x(), b.y(), 0.0};
      if (std::min({loc.w[0], loc.w[1], loc.w[2]}) < -eps) return false;
    } else {
      if (G.convex) {
        // Outside a half-plane of a convex quad (beyond a relative margin): outside the cell,
        // no Newton needed (most candidates of an anisotropic mesh end here).
        const double tol = 1e-9 * G.radius2;
        for (int k = 0; k < 4; ++k) {
          const Vec2 e = p[(k + 1) % 4] - p[k], r = q - p[k];
          if (e.x() * r.y() - e.y() * r.x() < -tol) return false;
        }
      }
      Vec2 st(0.0, 0.0);  // Newton on the bilinear map of [-1,1]²
      bool converged = false;
      for (int it = 0; it < 30 && !converged; ++it) {
        const double a = st.x(), b = st.y();
        const Vec2 r = 0.25 * ((1 - a) * (1 - b) * p[0] + (1 + a) * (1 - b) * p[1] +
                               (1 + a) * (1 + b) * p[2] + (1 - a) * (1 + b) * p[3]) -
                       q;
        Mat2 J;
        J << 0.25 * ((1 - b) * (p[1] - p[0]) + (1 + b) * (p[2] - p[3])),
            0.25 * ((1 - a) * (p[3] - p[0]) + (1 + a) * (p[2] - p[1]));
        const Vec2 step = J.inverse() * r;
        st -= step;
        converged = step.norm() < 1e-14 * (1.0 + st.norm());
        if (!st.allFinite() || st.norm() > 1e3) return false;
      }
      if (!converged || st.cwiseAbs().maxCoeff() > 1.0 + eps) return false;
      const double a = st.x(), b = st.y();
      loc.w = {(1 - a) * (1 - b) / 4, (1 + a) * (1 - b) / 4, (1 + a) * (1 + b) / 4, (1 - a) * (1 + b) / 4};
    }
    loc.distance = std::abs(off);
    return true;
  }

  // The closest point on the cell's boundary (x projects outside the cell).
  void weights_outside(std::size_t c, const Vec3& x, Location& loc) const {
    const int s = mesh.cell_size(c);
    loc.distance = INFINITY;
    for (int k = 0; k < s; ++k) {
      const int k1 = (k + 1) % s;
      double t = 0.0;
      const double d = closest_on_edge(x, mesh.nodes[static_cast<std::size_t>(cell_node(mesh, c, k))],
                                       mesh.nodes[static_cast<std::size_t>(cell_node(mesh, c, k1))], t);
      if (d < loc.distance) {
        loc.distance = d;
        loc.w.fill(0.0);
        loc.w[static_cast<std::size_t>(k)] = 1.0 - t;
        loc.w[static_cast<std::size_t>(k1)] = t;
      }
    }
  }

  [[nodiscard]] std::vector<int> candidates(const Vec3& x, std::size_t k) const {
    std::vector<std::size_t> idx(k);
    std::vector<double> d2(k);
    const std::size_t found = tree->knnSearch(x.data(), k, idx.data(), d2.data());
    std::vector<int> cells;  // may repeat a cell; the choice below breaks ties on ids
    cells.reserve(found * 6);
    for (std::size_t i = 0; i < found; ++i)
      for (const int c : graph.node2cells[idx[i]]) cells.push_back(c);
    return cells;
  }

  // Deterministic choice: the smaller distance, then the lower cell id.
  static bool better(const Location& a, const Location& b) {
    return b.cell < 0 || a.distance < b.distance || (a.distance == b.distance && a.cell < b.cell);
  }

  // The edge through which the segment p0 → x leaves cell c, in the cell's plane (the first
  // edge line it crosses outward), skipping edges whose neighbour is in `seen`; -1 if x is
  // before every such crossing (x inside the cell's half-planes) or every way out was seen.
  // `boundary` is set when the way out is a boundary edge (no neighbour).
  int exit_edge(std::size_t c, const Vec3& p0, const Vec3& x, const std::vector<int>& seen,
                bool& boundary) const {
    const CellGeo& G = geo[c];
    const Vec2 q0 = G.T.transpose() * (p0 - G.o), d = G.T.transpose() * (x - p0);
    const int s = mesh.cell_size(c);
    int best = -1;
    double first = 1.0;  // a crossing beyond x does not count
    for (int k = 0; k < s; ++k) {
      const Vec2& a = G.p[static_cast<std::size_t>(k)];
      const Vec2 e = G.p[static_cast<std::size_t>((k + 1) % s)] - a;
      const Vec2 out(e.y(), -e.x());  // outward for a CCW cell
      const double rate = out.dot(d);
      if (rate <= 0.0) continue;
      const double t = out.dot(a - q0) / rate;
      if (t >= first) continue;
      const int n = nbr[static_cast<std::size_t>(nbr_offset[c] + k)];
      // the cells just seen (a straight walk does not come back; this only breaks short
      // cycles of round-off, longer ones end at max_steps)
      const auto from = seen.size() > 64 ? seen.end() - 64 : seen.begin();
      if (n >= 0 && std::find(from, seen.end(), n) != seen.end()) continue;
      best = k, first = t;
    }
    boundary = best >= 0 && nbr[static_cast<std::size_t>(nbr_offset[c] + best)] < 0;
    return best;
  }

  // Point location: the cells around the 8 nearest nodes; if none holds x, a straight walk
  // across cells from the centroid of the nearest of them to x (each step through the edge
  // the segment leaves the current cell by, in that cell's plane). On a strongly anisotropic prior the
  // nearest nodes are often not the holding cell's (a 100:1 quad has its corners far along its length), which
  // the walk does not depend on. A walk stopped by the domain's boundary (a re-entrant corner between the
  // start and x) falls back to the cells of the 32 and 128 nearest nodes; a point found in no cell (outside
  // the mesh, or in the gap between two facets of a curved surface) takes the nearest cell seen from outside.
  // Deterministic: the start and every step depend only on x.
  [[nodiscard]] Location locate(const Vec3& x) const {
    const std::size_t n = mesh.n_nodes();
    auto best_inside = [&](const std::vector<int>& cells) {
      Location best;
      for (const int c : cells) {
        Location l;
        l.cell = c;
        if (weights_inside(static_cast<std::size_t>(c), x, l) && better(l, best))
          best = l, best.inside = true;
      }
      return best;
    };
    std::vector<int> seen = candidates(x, std::min<std::size_t>(8, n));
    if (Location l = best_inside(seen); l.cell >= 0) return l;
    Location nearest;
    for (const int c : seen) {
      Location l;
      l.cell = c;
      weights_outside(static_cast<std::size_t>(c), x, l);
      if (better(l, nearest)) nearest = l;
    }
    bool stopped_at_boundary = false;
    const Vec3 p0 = nearest.cell >= 0 ? graph.cell_centroid[static_cast<std::size_t>(nearest.cell)] : x;
    const std::size_t max_steps = geo.size();
    for (int c = nearest.cell, step = 0; c >= 0 && static_cast<std::size_t>(step) < max_steps; ++step) {
      bool boundary = false;
      const int k = exit_edge(static_cast<std::size_t>(c), p0, x, seen, boundary);
      if (k < 0) break;  // x before every crossing (a non-convex quad's dent) or a cycle
      if (boundary) {
        stopped_at_boundary = true;
        break;
      }
      c = nbr[static_cast<std::size_t>(nbr_offset[static_cast<std::size_t>(c)] + k)];
      seen.push_back(c);
      Location l;
      l.cell = c;
      if (weights_inside(static_cast<std::size_t>(c), x, l)) {
        l.inside = true;
        return l;
      }
      weights_outside(static_cast<std::size_t>(c), x, l);
      if (better(l, nearest)) nearest = l;
    }
    if (stopped_at_boundary)
      for (const std::size_t k : {std::size_t{32}, std::size_t{128}}) {
        const std::vector<int> cells = candidates(x, std::min(k, n));
        if (Location l = best_inside(cells); l.cell >= 0) return l;
        for (const int c : cells) {
          Location l;
          l.cell = c;
          weights_outside(static_cast<std::size_t>(c), x, l);
          if (better(l, nearest)) nearest = l;
        }
        if (k >= n) break;
      }
    return nearest;
  }
};

MeshMetricField::MeshMetricField(FeMesh mesh, std::vector<Mat3> metrics, std::string name)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.graph = build_graph(mesh);
  if (metrics.size() != mesh.n_nodes())
    throw AdaptError("metric has " + std::to_string(metrics.size()) + " values, mesh has " +
                     std::to_string(mesh.n_nodes()) + " nodes");
  m.logM.resize(metrics.size());
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    if (!metrics[i].allFinite() || !metric::is_spd(metrics[i]))
      throw AdaptError("metric is not SPD at node " + std::to_string(i));
    m.logM[i] = metric::log(metrics[i]);
  }
  m.mesh = std::move(mesh);
  m.M = std::move(metrics);
  m.name = std::move(name);
  m.build_geo();
  m.build_neighbours();
  m.cloud.pts = &m.mesh.nodes;
  m.tree = std::make_unique<PointTree>(3, m.cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
}

MeshMetricField::~MeshMetricField() = default;

MeshMetricField::Location MeshMetricField::locate(const Vec3& x) const {
  return impl_->locate(x);
}

Mat3 MeshMetricField::at(const Vec3& x) const {
  const Location l = impl_->locate(x);
  const auto c = static_cast<std::size_t>(l.cell);
  const FeMesh& mesh = impl_->mesh;
  // log-Euclidean (metric::interpolate), with the logs precomputed once per node.
  Mat3 L = Mat3::Zero();
  for (int k = 0; k < mesh.cell_size(c); ++k) {
    const auto node = static_cast<std::size_t>(cell_node(mesh, c, k));
    const double w = l.w[static_cast<std::size_t>(k)];
    if (w >= 1.0 - 1e-14) return impl_->M[node];  // at a node: the stored value, exactly
    L += w * impl_->logM[node];
  }
  return metric::exp(L);
}

std::string MeshMetricField::describe() const {
  return "MeshMetricField '" + impl_->name + "': " + std::to_string(impl_->mesh.n_nodes()) + " nodes, " +
         std::to_string(impl_->mesh.n_cells()) + " cells, log-Euclidean";
}

const FeMesh& MeshMetricField::mesh() const {
  return impl_->mesh;
}
const std::vector<Mat3>& MeshMetricField::metrics() const {
  return impl_->M;
}

}  // namespace aniquad::adapt
