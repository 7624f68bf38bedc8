#include "adapt/mesh_graph.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "adapt/adapt_error.hpp"

namespace aniquad::adapt {
namespace {

std::string fmt_double(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

int node_at(const FeMesh& m, std::size_t c, int k) {
  return cell_node(m, c, k);
}

void check_cells(const FeMesh& m) {
  if (m.cell_offsets.empty() || m.cell_offsets.front() != 0 ||
      m.cell_offsets.back() != static_cast<std::int64_t>(m.cell_nodes.size()))
    throw AdaptError("mesh: cell_offsets do not match cell_nodes (" + std::to_string(m.cell_nodes.size()) +
                     " connectivity entries)");
  if (m.n_cells() == 0) throw AdaptError("mesh: has no cells");
  for (std::size_t i = 0; i < m.n_nodes(); ++i)
    if (!m.nodes[i].allFinite())
      throw AdaptError("mesh: node " + std::to_string(i) + " has a non-finite coordinate");
  for (std::size_t c = 0; c < m.n_cells(); ++c) {
    const int s = m.cell_size(c);
    if (s != 3 && s != 4)
      throw AdaptError("mesh: cell " + std::to_string(c) + " has " + std::to_string(s) +
                       " nodes (triangles and quads only)");
    for (int k = 0; k < s; ++k) {
      const auto id = m.cell_nodes[static_cast<std::size_t>(m.cell_offsets[c] + k)];
      if (id < 0 || id >= static_cast<std::int64_t>(m.n_nodes()))
        throw AdaptError("mesh: cell " + std::to_string(c) + " refers to node " + std::to_string(id) +
                         ", mesh has " + std::to_string(m.n_nodes()) + " nodes");
    }
  }
}

// Area vector: ½ a×b for a triangle, ½ d₁×d₂ (diagonals) for a quad — exact for planar quads.
Vec3 area_vector(const FeMesh& m, std::size_t c) {
  const Vec3& p0 = m.nodes[static_cast<std::size_t>(node_at(m, c, 0))];
  const Vec3& p1 = m.nodes[static_cast<std::size_t>(node_at(m, c, 1))];
  const Vec3& p2 = m.nodes[static_cast<std::size_t>(node_at(m, c, 2))];
  if (m.cell_size(c) == 3) return 0.5 * (p1 - p0).cross(p2 - p0);
  const Vec3& p3 = m.nodes[static_cast<std::size_t>(node_at(m, c, 3))];
  return 0.5 * (p2 - p0).cross(p3 - p1);
}

double max_edge2(const FeMesh& m, std::size_t c) {
  double e2 = 0.0;
  const int s = m.cell_size(c);
  for (int k = 0; k < s; ++k) {
    const Vec3 d = m.nodes[static_cast<std::size_t>(node_at(m, c, (k + 1) % s))] -
                   m.nodes[static_cast<std::size_t>(node_at(m, c, k))];
    e2 = std::max(e2, d.squaredNorm());
  }
  return e2;
}

}  // namespace

Frame frame_from_normal(const Vec3& n) {
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(n[k]) < std::abs(n[axis])) axis = k;
  Vec3 e = Vec3::Zero();
  e[axis] = 1.0;
  Frame f;
  f.n = n;
  f.t1 = (e - e.dot(n) * n).normalized();
  f.t2 = n.cross(f.t1);
  return f;
}

MeshGraph build_graph(const FeMesh& m) {
  check_cells(m);
  MeshGraph g;
  const std::size_t nn = m.n_nodes();
  const std::size_t nc = m.n_cells();
  g.node2cells.resize(nn);
  g.node2nodes.resize(nn);
  g.cell_normal.resize(nc);
  g.cell_centroid.resize(nc);
  std::map<std::pair<int, int>, int> edge_use;
  for (std::size_t c = 0; c < nc; ++c) {
    const int s = m.cell_size(c);
    g.cell_normal[c] = area_vector(m, c);
    const double area = g.cell_normal[c].norm();
    if (!(area > 1e-12 * max_edge2(m, c)))
      throw AdaptError("mesh: cell " + std::to_string(c) + " is degenerate (area " + fmt_double(area) + ")");
    Vec3 centroid = Vec3::Zero();
    for (int k = 0; k < s; ++k) {
      const int a = node_at(m, c, k);
      const int b = node_at(m, c, (k + 1) % s);
      centroid += m.nodes[static_cast<std::size_t>(a)];
      g.node2cells[static_cast<std::size_t>(a)].push_back(static_cast<int>(c));
      ++edge_use[{std::min(a, b), std::max(a, b)}];
    }
    g.cell_centroid[c] = centroid / s;
  }
  g.is_boundary.assign(nn, false);
  for (const auto& [e, uses] : edge_use) {
    g.edges.push_back(e);
    g.node2nodes[static_cast<std::size_t>(e.first)].push_back(e.second);
    g.node2nodes[static_cast<std::size_t>(e.second)].push_back(e.first);
    if (uses == 1)
      g.is_boundary[static_cast<std::size_t>(e.first)] = g.is_boundary[static_cast<std::size_t>(e.second)] =
          true;
  }
  g.frame.resize(nn);
  for (std::size_t i = 0; i < nn; ++i) {
    std::sort(g.node2nodes[i].begin(), g.node2nodes[i].end());
    Vec3 n = Vec3::Zero();
    double largest = 0.0;
    Vec3 n_largest = Vec3::UnitZ();
    for (const int c : g.node2cells[i]) {
      const Vec3& a = g.cell_normal[static_cast<std::size_t>(c)];
      n += a;
      if (a.norm() > largest) largest = a.norm(), n_largest = a;
    }
    // Cells of opposite orientation may cancel; fall back on the largest cell's normal.
    if (n.norm() < 1e-3 * largest) n = n_largest;
    g.frame[i] = frame_from_normal(n.normalized());
  }
  return g;
}

void check_field(const FeMesh& m, const NodalField& f, int component) {
  const std::string name = "field '" + f.name + "'";
  if (f.n_components < 1) throw AdaptError(name + " has " + std::to_string(f.n_components) + " components");
  const std::size_t want = m.n_nodes() * static_cast<std::size_t>(f.n_components);
  if (f.values.size() != want) {
    std::string msg = name + " has " + std::to_string(f.values.size()) + " values, mesh has " +
                      std::to_string(m.n_nodes()) + " nodes";
    if (f.n_components > 1) msg += " x " + std::to_string(f.n_components) + " components";
    throw AdaptError(msg);
  }
  if (component < 0 || component >= f.n_components)
    throw AdaptError(name + " has " + std::to_string(f.n_components) + " components, asked for component " +
                     std::to_string(component));
  for (std::size_t i = 0; i < m.n_nodes(); ++i)
    if (!std::isfinite(f.at(i, component)))
      throw AdaptError(name + " is not finite at node " + std::to_string(i) + " (" +
                       fmt_double(f.at(i, component)) + ")");
}

std::vector<int> node_patch(const FeMesh& m, const MeshGraph& g, int node, int rings) {
  std::vector<int> patch{node};
  std::vector<int> front{node};
  std::vector<char> seen(m.n_nodes(), 0);
  seen[static_cast<std::size_t>(node)] = 1;
  for (int r = 0; r < rings && !front.empty(); ++r) {
    std::vector<int> next;
    for (const int v : front)
      for (const int c : g.node2cells[static_cast<std::size_t>(v)])
        for (int k = 0; k < m.cell_size(static_cast<std::size_t>(c)); ++k) {
          const int w = node_at(m, static_cast<std::size_t>(c), k);
          if (!seen[static_cast<std::size_t>(w)]) {
            seen[static_cast<std::size_t>(w)] = 1;
            next.push_back(w);
          }
        }
    patch.insert(patch.end(), next.begin(), next.end());
    front = std::move(next);
  }
  std::sort(patch.begin(), patch.end());
  return patch;
}

std::vector<int> cell_patch(const FeMesh& m, const MeshGraph& g, int node, int rings) {
  std::vector<int> cells;
  for (const int v : node_patch(m, g, node, rings - 1))
    for (const int c : g.node2cells[static_cast<std::size_t>(v)]) cells.push_back(c);
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

}  // namespace aniquad::adapt
