#include "tests/support/random_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "mesher/core/ops.hpp"

namespace aniquad::test {
namespace {

bool left(const Vec2& a, const Vec2& b, const Vec2& c) {
  return signed_area(a, b, c) > 0.0;
}

Classification grid_cls(int i, int j, int nx, int ny, double u, double v) {
  const bool l = i == 0, r = i == nx, b = j == 0, t = j == ny;
  if ((l || r) && (b || t)) return {NodeKind::Vertex, b ? (l ? 1 : 2) : (r ? 3 : 4), 0.0};
  if (b) return {NodeKind::Curve, 1, u};
  if (r) return {NodeKind::Curve, 2, v};
  if (t) return {NodeKind::Curve, 3, 1.0 - u};
  if (l) return {NodeKind::Curve, 4, 1.0 - v};
  return {NodeKind::Surface, 1, 0.0};
}

std::vector<NodeData> grid_nodes(const RandomGridOptions& opt, Rng& rng) {
  std::vector<NodeData> nodes;
  const double hx = 1.0 / opt.nx, hy = 1.0 / opt.ny;
  for (int j = 0; j <= opt.ny; ++j)
    for (int i = 0; i <= opt.nx; ++i) {
      double u = i * hx, v = j * hy;
      // Boundary nodes slide along their side only; corners stay.
      if (i > 0 && i < opt.nx) u += opt.jitter * hx * rng.uniform(-1.0, 1.0);
      if (j > 0 && j < opt.ny) v += opt.jitter * hy * rng.uniform(-1.0, 1.0);
      NodeData d;
      d.uv = Vec2(u, v);
      d.xyz = Vec3(u, v, 0.0);
      d.M = opt.anisotropic ? random_metric(rng) : Mat2::Identity();
      d.cls = grid_cls(i, j, opt.nx, opt.ny, u, v);
      nodes.push_back(d);
    }
  return nodes;
}

}  // namespace

Mat2 random_metric(Rng& rng) {
  const double t = rng.uniform(0.0, std::numbers::pi);
  const double h1 = rng.uniform(0.05, 0.3), h2 = rng.uniform(0.05, 0.3);
  Mat2 R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  return R * Vec2(1.0 / (h1 * h1), 1.0 / (h2 * h2)).asDiagonal() * R.transpose();
}

Mesh random_grid(const RandomGridOptions& opt) {
  Rng rng(opt.seed);
  std::vector<NodeData> nodes = grid_nodes(opt, rng);
  auto id = [&](int i, int j) { return j * (opt.nx + 1) + i; };
  std::vector<std::vector<int>> faces;
  for (int j = 0; j < opt.ny; ++j)
    for (int i = 0; i < opt.nx; ++i) {
      const int q[4] = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
      const Vec2 p[4] = {nodes[q[0]].uv, nodes[q[1]].uv, nodes[q[2]].uv, nodes[q[3]].uv};
      const bool convex = left(p[3], p[0], p[1]) && left(p[0], p[1], p[2]) && left(p[1], p[2], p[3]) &&
                          left(p[2], p[3], p[0]);
      const bool as_quad = rng.uniform() < opt.quad_fraction;
      if (convex && as_quad) {
        faces.push_back({q[0], q[1], q[2], q[3]});
        continue;
      }
      // A diagonal whose two triangles are positive (both, when the cell is convex).
      bool d02 = rng.uniform() < 0.5;
      if (!(left(p[0], p[1], p[2]) && left(p[0], p[2], p[3]))) d02 = false;
      if (!(left(p[1], p[2], p[3]) && left(p[1], p[3], p[0]))) d02 = true;
      if (d02) {
        faces.push_back({q[0], q[1], q[2]});
        faces.push_back({q[0], q[2], q[3]});
      } else {
        faces.push_back({q[1], q[2], q[3]});
        faces.push_back({q[1], q[3], q[0]});
      }
    }
  Mesh m = Mesh::from_index_faces(std::move(nodes), faces);
  for (int k = 0; k < opt.n_flips; ++k) {
    const EdgeH e(rng.below(m.n_edges_allocated()));
    if (check_swap(m, e) == OpStatus::Ok) apply_swap(m, e);
  }
  for (int k = 0; k < opt.n_splits; ++k) {
    const EdgeH e(rng.below(m.n_edges_allocated()));
    const double t = rng.uniform(0.3, 0.7);
    if (m.is_deleted(e)) continue;
    const HalfedgeH h = Mesh::halfedge(e, 0);
    NodeData d;
    d.uv = (1.0 - t) * m.uv(m.from_node(h)) + t * m.uv(m.to_node(h));
    d.xyz = Vec3(d.uv.x(), d.uv.y(), 0.0);
    d.M = opt.anisotropic ? random_metric(rng) : Mat2::Identity();
    d.cls = {NodeKind::Surface, 1, 0.0};
    if (check_split(m, e, d.uv) == OpStatus::Ok) apply_split(m, e, d);
  }
  return m;
}

void classify_by_boundary(Mesh& m) {
  m.for_each_node([&](NodeH n) {
    m.set_cls(n, m.is_boundary(n) ? Classification{NodeKind::Curve, 1, 0.0}
                                  : Classification{NodeKind::Surface, 1, 0.0});
  });
}

Mesh make_mesh(const std::vector<Vec2>& uv, const std::vector<std::vector<int>>& faces) {
  std::vector<NodeData> nodes;
  for (const Vec2& p : uv) {
    NodeData d;
    d.uv = p;
    d.xyz = Vec3(p.x(), p.y(), 0.0);
    nodes.push_back(d);
  }
  Mesh m = Mesh::from_index_faces(std::move(nodes), faces);
  classify_by_boundary(m);
  return m;
}

std::vector<int> neighbours(const Mesh& m, NodeH n) {
  std::vector<int> out;
  for (HalfedgeH h : m.outgoing(n)) out.push_back(m.to_node(h).idx);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::vector<int>> canonical_faces(const Mesh& m) {
  std::vector<std::vector<int>> out;
  m.for_each_face([&](FaceH f) {
    const auto n = m.face_nodes(f);
    std::vector<int> v;
    for (int i = 0; i < m.face_size(f); ++i) v.push_back(n[i].idx);
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
    out.push_back(std::move(v));
  });
  std::sort(out.begin(), out.end());
  return out;
}

std::string mesh_difference(const Mesh& a, const Mesh& b) {
  std::ostringstream s;
  if (a.n_nodes() != b.n_nodes() || a.n_edges() != b.n_edges() || a.n_faces() != b.n_faces()) {
    s << "counts (V,E,F) differ: (" << a.n_nodes() << "," << a.n_edges() << "," << a.n_faces() << ") vs ("
      << b.n_nodes() << "," << b.n_edges() << "," << b.n_faces() << ")";
    return s.str();
  }
  const int nn = std::max(a.n_nodes_allocated(), b.n_nodes_allocated());
  for (int i = 0; i < nn; ++i) {
    const NodeH n(i);
    const bool la = i < a.n_nodes_allocated() && !a.is_deleted(n);
    const bool lb = i < b.n_nodes_allocated() && !b.is_deleted(n);
    if (la != lb) {
      s << "node " << i << " is live in only one mesh";
      return s.str();
    }
    if (la && (a.uv(n) != b.uv(n) || a.cls(n) != b.cls(n))) {
      s << "node " << i << " differs: uv (" << a.uv(n).transpose() << ") vs (" << b.uv(n).transpose() << ")";
      return s.str();
    }
  }
  const auto fa = canonical_faces(a), fb = canonical_faces(b);
  for (std::size_t i = 0; i < fa.size(); ++i)
    if (fa[i] != fb[i]) {
      s << "face list differs at sorted position " << i;
      return s.str();
    }
  return {};
}

int euler_characteristic(const Mesh& m) {
  return m.n_nodes() - m.n_edges() + m.n_faces();
}

double total_area_uv(const Mesh& m) {
  double a = 0.0;
  m.for_each_face([&](FaceH f) { a += face_area_uv(m, f); });
  return a;
}

}  // namespace aniquad::test
