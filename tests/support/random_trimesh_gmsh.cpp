#include "tests/support/random_trimesh_gmsh.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace aniquad::test {
namespace {

class TriRng {
 public:
  explicit TriRng(std::uint64_t seed) : g_(seed * 0x9E3779B97F4A7C15ULL + 12345) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int below(int n) { return static_cast<int>(g_() % static_cast<std::uint64_t>(n)); }

 private:
  std::mt19937_64 g_;
};

void ensure_gmsh() {
  static const bool once = [] {
    gmsh::initialize();
    gmsh::option::setNumber("General.Terminal", 0);
    return true;
  }();
  (void)once;
}

Mat2 metric_from(double theta, double h1, double h2) {
  const Vec2 e1(std::cos(theta), std::sin(theta)), e2(-std::sin(theta), std::cos(theta));
  return e1 * e1.transpose() / (h1 * h1) + e2 * e2.transpose() / (h2 * h2);
}

double area2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Random swaps on the face list through the mesh structure (only strictly convex pairs).
void random_flips(Mesh& m, TriRng& rng, int tries) {
  for (int t = 0; t < tries; ++t) {
    const EdgeH e(rng.below(m.n_edges_allocated()));
    if (m.is_deleted(e) || m.is_boundary(e)) continue;
    const HalfedgeH h = Mesh::halfedge(e, 0), o = Mesh::opposite(h);
    const NodeH a = m.from_node(h), b = m.to_node(h), x = m.to_node(m.next(h)), y = m.to_node(m.next(o));
    if (m.find_halfedge(x, y).is_valid()) continue;
    const Vec2 pa = m.uv(a), pb = m.uv(b), px = m.uv(x), py = m.uv(y);
    if (area2(px, pa, py) <= 1e-12 || area2(px, py, pb) <= 1e-12) continue;
    const std::array<FaceH, 2> old{m.face(h), m.face(o)};
    const std::vector<std::vector<NodeH>> nf{{x, a, y}, {x, y, b}};
    m.replace_faces(old, nf);
  }
}

// Gmsh's triangulate can leave out a hull triangle (p, q, x) on a side p→q, so an interior
// node x shows on the boundary: add such ears back until every hull node is a boundary node.
void fill_hull_notches(const std::vector<NodeData>& nodes, std::vector<std::vector<int>>& faces) {
  for (int round = 0; round < 64; ++round) {
    std::map<std::pair<int, int>, int> dir;
    for (const auto& f : faces)
      for (int k = 0; k < 3; ++k) dir[{f[k], f[(k + 1) % 3]}] = 1;
    std::map<int, int> next;  // boundary face-edges a→b (no b→a), by a
    for (const auto& [e, one] : dir)
      if (!dir.count({e.second, e.first})) next[e.first] = e.second;
    bool added = false;
    for (const auto& [u, x] : next) {
      if (nodes[x].cls.kind != NodeKind::Surface || !next.count(x)) continue;
      const int w = next.at(x);
      if (area2(nodes[u].uv, nodes[w].uv, nodes[x].uv) <= 0.0) continue;
      faces.push_back({u, w, x});
      added = true;
      break;
    }
    if (!added) return;
  }
}

}  // namespace

RandomTriOptions random_tri_family(std::uint64_t seed) {
  TriRng r(seed ^ 0xABCDEF);
  RandomTriOptions o;
  o.n_sides = r.uniform() < 0.5 ? 4 : 3 + r.below(6);
  o.n_boundary = 8 + 2 * r.below(30);
  o.n_interior = r.below(200);
  o.flip_fraction = r.uniform(0.0, 0.6);
  o.max_anisotropy = r.uniform(1.0, 50.0);
  return o;
}

namespace {

Mesh random_trimesh_once(std::uint64_t seed, const RandomTriOptions& opt, int* n_bnd_nodes) {
  ensure_gmsh();
  TriRng rng(seed);
  const int ns = std::max(3, opt.n_sides);
  // Corners: the unit square, or a convex polygon with random angles on a circle.
  std::vector<Vec2> corner;
  if (ns == 4) {
    corner = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  } else {
    std::vector<double> ang(ns);
    for (int i = 0; i < ns; ++i) ang[i] = 2.0 * std::numbers::pi * (i + rng.uniform(0.1, 0.9)) / ns;
    for (double a : ang) corner.emplace_back(0.5 + 0.5 * std::cos(a), 0.5 + 0.5 * std::sin(a));
  }
  int nb = std::max(opt.n_boundary, ns);
  if (nb % 2) ++nb;
  std::vector<int> per_side(ns, 0);  // extra points per side
  for (int i = 0; i < nb - ns; ++i) ++per_side[rng.below(ns)];
  std::vector<NodeData> nodes;
  for (int s = 0; s < ns; ++s) {
    NodeData d;
    d.uv = corner[s];
    d.cls = Classification{NodeKind::Vertex, s + 1, 0.0};
    nodes.push_back(d);
    std::vector<double> t(per_side[s]);
    // Stratified parameters keep boundary points apart.
    for (int k = 0; k < per_side[s]; ++k) t[k] = (k + rng.uniform(0.2, 0.8)) / per_side[s];
    for (double tk : t) {
      NodeData b;
      b.uv = (1.0 - tk) * corner[s] + tk * corner[(s + 1) % ns];
      b.cls = Classification{NodeKind::Curve, s + 1, tk};
      nodes.push_back(b);
    }
  }
  const int n_bnd = static_cast<int>(nodes.size());
  double perim = 0.0;
  for (int s = 0; s < ns; ++s) perim += (corner[(s + 1) % ns] - corner[s]).norm();
  const double spacing = perim / n_bnd;
  auto inside = [&](const Vec2& p, double margin) {
    for (int s = 0; s < ns; ++s) {
      const Vec2 a = corner[s], b = corner[(s + 1) % ns];
      if (area2(a, b, p) / (b - a).norm() < margin) return false;
    }
    return true;
  };
  for (int i = 0, tries = 0; i < opt.n_interior && tries < 50 * opt.n_interior; ++tries) {
    const Vec2 p(rng.uniform(), rng.uniform());
    if (!inside(p, 0.3 * spacing)) continue;
    bool ok = true;
    for (const auto& d : nodes) ok = ok && (d.uv - p).norm() > 0.25 * spacing;
    if (!ok) continue;
    NodeData d;
    d.uv = p;
    d.cls = Classification{NodeKind::Surface, 1, 0.0};
    nodes.push_back(d);
    ++i;
  }
  // Gmsh's Delaunay drops collinear hull points: triangulate with the side points bulged
  // outward by a tiny parabola (a strictly convex hull), then put them back on the sides.
  std::vector<double> coord;
  for (const auto& d : nodes) {
    Vec2 p = d.uv;
    if (d.cls.kind == NodeKind::Curve) {
      const int s = d.cls.tag - 1;
      const Vec2 e = corner[(s + 1) % ns] - corner[s];
      const Vec2 out(e.y(), -e.x());
      p += 1e-6 * spacing * d.cls.t * (1.0 - d.cls.t) * out / out.norm();
    }
    coord.insert(coord.end(), {p.x(), p.y()});
  }
  std::vector<std::size_t> tri;
  gmsh::model::mesh::triangulate(coord, tri);
  std::vector<std::vector<int>> faces;
  for (std::size_t i = 0; i + 2 < tri.size(); i += 3) {
    std::vector<int> f{static_cast<int>(tri[i] - 1), static_cast<int>(tri[i + 1] - 1),
                       static_cast<int>(tri[i + 2] - 1)};
    const double a = area2(nodes[f[0]].uv, nodes[f[1]].uv, nodes[f[2]].uv);
    if (a == 0.0)
      throw std::runtime_error("random_trimesh(seed " + std::to_string(seed) + "): a flat triangle");
    if (a < 0) std::swap(f[1], f[2]);
    faces.push_back(std::move(f));
  }
  fill_hull_notches(nodes, faces);
  // Smooth random metric: rotating principal directions, anisotropy up to max_anisotropy.
  const double k1 = rng.uniform(0.5, 4.0), k2 = rng.uniform(0.5, 4.0), ph1 = rng.uniform(0, 6.3),
               ph2 = rng.uniform(0, 6.3), a0 = rng.uniform(0, 3.2);
  const double h0 = std::sqrt(1.0 / std::max<std::size_t>(nodes.size(), 1));
  for (auto& d : nodes) {
    d.xyz = Vec3(d.uv.x(), d.uv.y(), 0.0);
    if (!opt.metric) {
      d.M = Mat2::Identity() / (h0 * h0);
      continue;
    }
    const double th = a0 + 1.5 * std::sin(k1 * d.uv.x() + ph1) + 1.5 * std::cos(k2 * d.uv.y() + ph2);
    const double r =
        1.0 + (opt.max_anisotropy - 1.0) * (0.5 + 0.5 * std::sin(k2 * d.uv.x() - k1 * d.uv.y() + ph1));
    d.M = metric_from(th, h0 * std::sqrt(r), h0 / std::sqrt(r));
  }
  Mesh m = Mesh::from_index_faces(std::move(nodes), faces);
  random_flips(m, rng, static_cast<int>(opt.flip_fraction * m.n_edges()));
  m.compact();
  *n_bnd_nodes = n_bnd;
  return m;
}

int n_boundary_edges(const Mesh& m) {
  int n = 0;
  for (int i = 0; i < m.n_halfedges_allocated(); ++i) n += m.is_boundary(HalfedgeH(i)) ? 1 : 0;
  return n;
}

}  // namespace

Mesh random_trimesh(std::uint64_t seed, const RandomTriOptions& opt) {
  // Gmsh's triangulate rarely misses a hull point even so: such a draw (its boundary is not
  // exactly the polygon's points) is redrawn from a derived seed, deterministically.
  for (std::uint64_t attempt = 0;; ++attempt) {
    int nb = 0;
    Mesh m = random_trimesh_once(seed + attempt * 0x100000001ULL, opt, &nb);
    bool ok = n_boundary_edges(m) == nb;
    m.for_each_node([&](NodeH n) { ok = ok && !m.is_isolated(n); });
    if (ok || attempt == 16) return m;
  }
}

Mesh graded_trimesh(std::uint64_t seed, int target_quads) {
  TriRng rng(seed);
  const double L = 0.5 * std::numbers::pi, H = 2.0;
  auto hx = [](double x, double c) { return c * (0.25 - 0.2375 * std::exp(-x / 0.25)); };
  // Cells for c = 1, then c from NQ ∝ 1/c².
  double n1 = 0.0;
  for (double x = 0.0; x < L; x += 1e-4) n1 += 1e-4 / hx(x, 1.0);
  n1 *= H / 0.25;
  const double c = std::sqrt(n1 / std::max(target_quads, 4));
  std::vector<double> xs{0.0};
  while (xs.back() < L) xs.push_back(xs.back() + hx(xs.back(), c));
  const double sc = L / xs.back();
  for (double& x : xs) x *= sc;
  const int nx = static_cast<int>(xs.size()) - 1;
  const int ny = std::max(1, static_cast<int>(std::lround(H / (0.25 * c))));
  const double dy = H / ny;
  std::vector<NodeData> nodes;
  nodes.reserve(static_cast<std::size_t>((nx + 1) * (ny + 1)));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      NodeData d;
      const bool bi = i == 0 || i == nx, bj = j == 0 || j == ny;
      double x = xs[i], y = j * dy;
      const double hxi = i < nx ? xs[i + 1] - xs[i] : xs[i] - xs[i - 1];
      if (!bi && !bj) {
        x += 0.15 * std::min(hxi, xs[i] - xs[i - 1]) * rng.uniform(-1, 1);
        y += 0.15 * dy * rng.uniform(-1, 1);
      }
      d.uv = Vec2(x, y);
      d.xyz = Vec3(x, y, 0.0);
      const double h1 = hx(x, c) * sc, h2 = 0.25 * c;
      d.M = metric_from(0.0, h1, h2);
      if (bi && bj)
        d.cls = Classification{NodeKind::Vertex, (i ? 1 : 0) + (j ? 2 : 0) + 1, 0.0};
      else if (bj)
        d.cls = Classification{NodeKind::Curve, j ? 3 : 1, x / L};
      else if (bi)
        d.cls = Classification{NodeKind::Curve, i ? 2 : 4, y / H};
      else
        d.cls = Classification{NodeKind::Surface, 1, 0.0};
      nodes.push_back(d);
    }
  std::vector<std::vector<int>> faces;
  faces.reserve(static_cast<std::size_t>(2 * nx * ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, d = a + nx + 1, e = d + 1;
      if (rng.uniform() < 0.5) {
        faces.push_back({a, b, e});
        faces.push_back({a, e, d});
      } else {
        faces.push_back({a, b, d});
        faces.push_back({b, e, d});
      }
    }
  return Mesh::from_index_faces(std::move(nodes), faces);
}

}  // namespace aniquad::test
