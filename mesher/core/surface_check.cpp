// check_on_surface(): corner normals against the surface's, edge lengths, and the topology the
// solver sees (seam and pole nodes identified by their CAD classification).
#include "mesher/core/surface_check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <span>
#include <tuple>

#include "mesher/core/metric.hpp"

namespace aniquad {
namespace {

/// A corner sine this close to 0 is straight (a turn of 2e-4°), not folded.
constexpr double kFlatSine = 1e-6;

/// The (u,v) coordinate along which the chart collapses at a node (0: u, 1: v), or -1.
int free_coordinate(const Vec3& ru, const Vec3& rv) {
  const double a = ru.norm(), b = rv.norm();
  if (a < 1e-7 * b) return 0;
  if (b < 1e-7 * a) return 1;
  return -1;
}

struct Checker {
  const Mesh& m;
  const Surface* surface;
  const SurfaceCheckOptions& opt;
  SurfaceCheck out;
  std::vector<Vec3> ru, rv;
  std::vector<int> free;          // per node: free_coordinate
  std::vector<int> ident;         // per node: its identity on the surface
  std::vector<FaceDefect> found;  // `at` filled at the end

  void add(int face, Defect d, double value = 0.0) { found.push_back({face, d, Vec3::Zero(), value}); }

  void evaluate() {
    const int n = m.n_nodes_allocated();
    ru.assign(static_cast<std::size_t>(n), Vec3::UnitX());
    rv.assign(static_cast<std::size_t>(n), Vec3::UnitY());
    free.assign(static_cast<std::size_t>(n), -1);
    if (surface == nullptr) return;
    std::vector<Vec2> uv(static_cast<std::size_t>(n), Vec2::Zero());
    m.for_each_node([&](NodeH v) { uv[static_cast<std::size_t>(v.idx)] = m.uv(v); });
    surface->evaluate(uv, {}, ru, rv);
    m.for_each_node([&](NodeH v) {
      const auto i = static_cast<std::size_t>(v.idx);
      free[i] = m.is_pole(v) ? m.pole(v) : free_coordinate(ru[i], rv[i]);
    });
  }

  void identify(std::span<const std::int64_t> ids) {
    ident.assign(static_cast<std::size_t>(m.n_nodes_allocated()), -1);
    std::map<Classification, int> cad;
    std::map<std::int64_t, int> given;
    int next = 0;
    m.for_each_node([&](NodeH v) {
      const Classification& c = m.cls(v);
      const auto i = static_cast<std::size_t>(v.idx);
      if (!ids.empty()) {
        const std::int64_t g = i < ids.size() ? ids[i] : -1;
        if (g < 0) {
          ident[i] = next++;
        } else {
          const auto [it, is_new] = given.emplace(g, next);
          if (is_new) ++next;
          ident[i] = it->second;
        }
      } else if (c.kind == NodeKind::Surface) {
        ident[static_cast<std::size_t>(v.idx)] = next++;
      } else {
        const auto [it, is_new] = cad.emplace(c, next);
        if (is_new) ++next;
        ident[static_cast<std::size_t>(v.idx)] = it->second;
      }
    });
  }

  /// Where a face's corner at a pole sits for its face: the pole seen along its collapsed line
  /// from the face's other corners.
  [[nodiscard]] Vec2 seen_from(NodeH pole, const Vec2& q) const {
    Vec2 p = m.uv(pole);
    const int f = free[static_cast<std::size_t>(pole.idx)];
    if (f >= 0) p[f] = q[f];
    return p;
  }

  [[nodiscard]] Vec3 normal_at(NodeH v, FaceH f) const {
    const auto i = static_cast<std::size_t>(v.idx);
    if (free[i] < 0) return ru[i].cross(rv[i]);
    return normal_inside(m, *surface, f, v, free[i]);
  }

  [[nodiscard]] double edge_length(NodeH a, NodeH b) const {
    if (free[static_cast<std::size_t>(a.idx)] >= 0)
      return metric::length(seen_from(a, m.uv(b)), m.uv(b), m.metric(b), m.metric(b));
    if (free[static_cast<std::size_t>(b.idx)] >= 0)
      return metric::length(m.uv(a), seen_from(b, m.uv(a)), m.metric(a), m.metric(a));
    return metric::length(m.uv(a), m.uv(b), m.metric(a), m.metric(b));
  }

  /// The node on the surface: xyz, or (u, v, 0) without a surface.
  [[nodiscard]] Vec3 at(NodeH v) const { return surface ? m.xyz(v) : Vec3(m.uv(v).x(), m.uv(v).y(), 0.0); }

  void geometry(std::vector<double>& sj) {
    m.for_each_face([&](FaceH f) {
      ++out.n_faces;
      const int k = m.face_size(f);
      const auto fn = m.face_nodes(f);
      bool finite = true;
      for (int j = 0; j < k; ++j) finite = finite && m.xyz(fn[j]).allFinite() && m.uv(fn[j]).allFinite();
      if (!finite) {
        add(f.idx, Defect::NonFinite);
        sj.push_back(-1.0);
        return;
      }
      double worst = 1.0;
      bool folded = false;
      std::array<Vec3, 4> p;
      for (int j = 0; j < k; ++j) p[static_cast<std::size_t>(j)] = at(fn[j]);
      const Vec3 area = face_vector_area({p.data(), static_cast<std::size_t>(k)});
      HalfedgeH in = m.prev(m.halfedge(f));  // ends at corner j
      for (int j = 0; j < k; ++j, in = m.next(in)) {
        const Vec3& x = p[static_cast<std::size_t>(j)];
        const Vec3 e1 = p[static_cast<std::size_t>((j + 1) % k)] - x,
                   e2 = p[static_cast<std::size_t>((j + k - 1) % k)] - x;
        const double s = corner_sine_on_surface(e1, e2, normal_at(fn[j], f), area);
        worst = std::min(worst, s);
        if (s > 0.0) continue;
        // A straight corner between two curve segments (a CAD point in the middle of a straight
        // side, a patch with four boundary nodes and one quad) is the curves' discretisation.
        if (s > -kFlatSine && m.is_boundary(Mesh::edge(in)) && m.is_boundary(Mesh::edge(m.next(in))))
          ++out.n_flat_geometry_corners;
        else
          folded = true;
      }
      sj.push_back(worst);
      if (folded) add(f.idx, Defect::Folded, worst);
      std::array<double, 4> len{};
      HalfedgeH h = m.halfedge(f);
      for (int j = 0; j < k; ++j, h = m.next(h))
        len[static_cast<std::size_t>(j)] = edge_length(m.from_node(h), m.to_node(h));
      h = m.halfedge(f);
      for (int j = 0; j < k; ++j, h = m.next(h)) {
        const double l = len[static_cast<std::size_t>(j)];
        // A triangle has no opposite edge: only the floor.
        const double opposite = k == 4 ? len[static_cast<std::size_t>((j + 2) % 4)] : 1e300;
        if (l >= opt.min_edge_length || l >= opt.min_edge_length * opposite) continue;
        if (m.is_boundary(Mesh::edge(h)) || (m.cls(m.from_node(h)).kind != NodeKind::Surface &&
                                             m.cls(m.to_node(h)).kind != NodeKind::Surface))
          ++out.n_short_geometry_edges;
        else
          add(f.idx, Defect::CollapsedEdge, l);
      }
    });
  }

  void topology() {
    struct Use {
      int a, b, face;
      bool forward;
    };
    std::vector<Use> uses;
    std::vector<std::pair<std::array<int, 4>, int>> keys;
    m.for_each_face([&](FaceH f) {
      const int k = m.face_size(f);
      const auto fn = m.face_nodes(f);
      std::array<int, 4> key{-1, -1, -1, -1};  // a triangle's fourth stays -1: sorted first
      for (int j = 0; j < k; ++j) {
        const int a = ident[static_cast<std::size_t>(fn[j].idx)];
        const int b = ident[static_cast<std::size_t>(fn[(j + 1) % k].idx)];
        if (a == b) add(f.idx, Defect::CollapsedEdge);  // a seam's two sides joined
        uses.push_back({std::min(a, b), std::max(a, b), f.idx, a < b});
        key[static_cast<std::size_t>(j)] = a;
      }
      std::sort(key.begin(), key.end());
      keys.emplace_back(key, f.idx);
    });
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (keys[i].first == keys[i - 1].first) {
        add(keys[i - 1].second, Defect::DuplicateFace);
        add(keys[i].second, Defect::DuplicateFace);
      }
    std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) {
      return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
    });
    std::map<std::pair<int, int>, int> shared;        // face pair → edges in common
    std::vector<std::uint8_t> open(ident.size(), 0);  // per identity: has an edge of one face
    std::vector<int> n_faces(ident.size(), 0);
    for (std::size_t i = 0; i < uses.size();) {
      std::size_t j = i;
      while (j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b) ++j;
      const std::size_t n = j - i;
      if (n == 1) open[static_cast<std::size_t>(uses[i].a)] = open[static_cast<std::size_t>(uses[i].b)] = 1;
      if (n > 2 || (n == 2 && uses[i].forward == uses[i + 1].forward))
        for (std::size_t k = i; k < j; ++k) add(uses[k].face, Defect::NonManifoldEdge);
      if (n == 2) ++shared[{uses[i].face, uses[i + 1].face}];
      i = j;
    }
    for (const auto& [pair, n] : shared)
      if (n > 1) {
        add(pair.first, Defect::SharedEdges);
        add(pair.second, Defect::SharedEdges);
      }
    // Doublets: a node every edge of which has two faces, with two faces around it.
    std::vector<std::vector<int>> faces_at(ident.size());
    m.for_each_face([&](FaceH f) {
      const auto fn = m.face_nodes(f);
      for (int j = 0; j < m.face_size(f); ++j) {
        const auto id = static_cast<std::size_t>(ident[static_cast<std::size_t>(fn[j].idx)]);
        ++n_faces[id];
        if (faces_at[id].size() < 3) faces_at[id].push_back(f.idx);
      }
    });
    for (std::size_t id = 0; id < ident.size(); ++id)
      if (n_faces[id] == 2 && !open[id])
        for (int f : faces_at[id]) add(f, Defect::Doublet);
  }

  void finish(std::vector<double>& sj) {
    // One entry per face and kind, with the worst value (the smallest sine or length).
    std::sort(found.begin(), found.end(), [](const FaceDefect& a, const FaceDefect& b) {
      return std::tie(a.face, a.what, a.value) < std::tie(b.face, b.what, b.value);
    });
    for (const FaceDefect& d : found) {
      if (!out.defects.empty() && out.defects.back().face == d.face && out.defects.back().what == d.what)
        continue;
      FaceDefect fd = d;
      const auto fn = m.face_nodes(FaceH(d.face));
      const int k = m.face_size(FaceH(d.face));
      for (int j = 0; j < k; ++j) fd.at += at(fn[j]) / k;
      out.defects.push_back(fd);
      ++out.n_by_kind[static_cast<std::size_t>(d.what)];
    }
    for (const double v : sj)
      ++out.sj_hist[static_cast<std::size_t>(std::clamp(static_cast<int>((v + 1.0) * 50.0), 0, 99))];
    if (!sj.empty()) {
      std::sort(sj.begin(), sj.end());
      out.min_sj = sj.front();
      out.p5_sj = sj[static_cast<std::size_t>(0.05 * static_cast<double>(sj.size() - 1))];
    }
  }
};

}  // namespace

Vec3 face_vector_area(std::span<const Vec3> p) {
  Vec3 a = Vec3::Zero();
  for (std::size_t i = 1; i + 1 < p.size(); ++i) a += 0.5 * (p[i] - p[0]).cross(p[i + 1] - p[0]);
  return a;
}

double corner_sine_on_surface(const Vec3& e1, const Vec3& e2, const Vec3& normal, const Vec3& face_area) {
  const Vec3 c = e1.cross(e2);
  const double l = e1.norm() * e2.norm();
  const double dn = l * normal.norm(), da = l * face_area.norm();
  if (!(dn > 0.0) || !(da > 0.0)) return -1.0;
  return std::min(c.dot(normal) / dn, c.dot(face_area) / da);
}

Vec3 normal_inside(const Mesh& m, const Surface& s, FaceH f, NodeH v, int free) {
  const auto fn = m.face_nodes(f);
  const int k = m.face_size(f);
  Vec2 c = Vec2::Zero();
  int n = 0;
  for (int j = 0; j < k; ++j)
    if (fn[j] != v) c += m.uv(fn[j]), ++n;
  c /= std::max(n, 1);
  Vec2 p = m.uv(v);
  p[free] = c[free];  // the pole seen along its collapsed line from the face
  const Vec2 q = p + 1e-3 * (c - p);
  Vec3 a, b;
  s.evaluate({&q, 1}, {}, {&a, 1}, {&b, 1});
  return a.cross(b);
}

Vec3 corner_normal(const Mesh& m, const Surface& s, FaceH f, NodeH v) {
  const Vec2 uv = m.uv(v);
  Vec3 a, b;
  s.evaluate({&uv, 1}, {}, {&a, 1}, {&b, 1});
  const int free = m.is_pole(v) ? m.pole(v) : free_coordinate(a, b);
  return free < 0 ? Vec3(a.cross(b)) : normal_inside(m, s, f, v, free);
}

const char* to_string(Defect d) {
  switch (d) {
    case Defect::NonFinite:
      return "non-finite";
    case Defect::Folded:
      return "folded";
    case Defect::CollapsedEdge:
      return "collapsed edge";
    case Defect::DuplicateFace:
      return "duplicate";
    case Defect::SharedEdges:
      return "shares two edges";
    case Defect::NonManifoldEdge:
      return "non-manifold edge";
    case Defect::Doublet:
      return "doublet";
    case Defect::CurvedFolded:
      return "folded when curved";
  }
  return "?";
}

int SurfaceCheck::n_bad_faces() const {
  int n = 0;
  for (std::size_t i = 0; i < defects.size(); ++i) n += i == 0 || defects[i].face != defects[i - 1].face;
  return n;
}

std::string SurfaceCheck::summary() const {
  std::string s;
  for (int k = 0; k < kDefectKinds; ++k)
    if (n_by_kind[static_cast<std::size_t>(k)] > 0)
      s += (s.empty() ? "" : ", ") + std::to_string(n_by_kind[static_cast<std::size_t>(k)]) + " " +
           to_string(static_cast<Defect>(k));
  return s;
}

SurfaceCheck check_on_surface(const Mesh& m, const Surface* surface, const SurfaceCheckOptions& opt,
                              std::span<const std::int64_t> node_ids) {
  Checker c{m, surface, opt, {}, {}, {}, {}, {}, {}};
  c.evaluate();
  c.identify(node_ids);
  std::vector<double> sj;
  c.geometry(sj);
  c.topology();
  c.finish(sj);
  return c.out;
}

}  // namespace aniquad
