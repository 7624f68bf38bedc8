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
    // Every face's edge uses bucketed by the smaller identity of their ends (a counting sort:
    // O(faces)), each bucket then sorted by (larger identity, face); each face's identities
    // sorted (its key: two faces with one key are copies).
    const auto nf = static_cast<std::size_t>(m.n_faces_allocated());
    const std::size_t ni = ident.size();
    struct Use {
      int b, face;
      bool forward;
    };
    std::vector<std::array<int, 4>> key(nf, {-1, -1, -1, -1});  // a triangle's fourth stays -1
    std::vector<std::int64_t> start(ni + 1, 0);
    m.for_each_face([&](FaceH f) {
      const int k = m.face_size(f);
      const auto fn = m.face_nodes(f);
      std::array<int, 4>& fk = key[static_cast<std::size_t>(f.idx)];
      for (int j = 0; j < k; ++j) {
        const int a = ident[static_cast<std::size_t>(fn[j].idx)];
        const int b = ident[static_cast<std::size_t>(fn[(j + 1) % k].idx)];
        if (a == b) add(f.idx, Defect::CollapsedEdge);  // a seam's two sides joined
        ++start[static_cast<std::size_t>(std::min(a, b)) + 1];
        fk[static_cast<std::size_t>(j)] = a;
      }
      std::sort(fk.begin(), fk.end());
    });
    for (std::size_t i = 0; i < ni; ++i) start[i + 1] += start[i];
    std::vector<Use> uses(static_cast<std::size_t>(start[ni]));
    {
      std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
      m.for_each_face([&](FaceH f) {
        const int k = m.face_size(f);
        const auto fn = m.face_nodes(f);
        for (int j = 0; j < k; ++j) {
          const int a = ident[static_cast<std::size_t>(fn[j].idx)];
          const int b = ident[static_cast<std::size_t>(fn[(j + 1) % k].idx)];
          uses[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b))]++)] = {std::max(a, b),
                                                                                              f.idx, a < b};
        }
      });
    }
    // Per face, the faces it shares an edge with (one entry per shared edge): two or more
    // entries of one face are two faces with two edges in common.
    std::vector<std::array<int, 4>> partner(nf, {-1, -1, -1, -1});
    std::vector<std::uint8_t> n_partners(nf, 0);
    const auto add_partner = [&](int f, int g) {
      auto& n = n_partners[static_cast<std::size_t>(f)];
      if (n < 4) partner[static_cast<std::size_t>(f)][n++] = g;
    };
    std::vector<std::uint8_t> open(ni, 0);  // per identity: has an edge of one face
    for (std::size_t a = 0; a < ni; ++a) {
      const auto lo = uses.begin() + start[a], hi = uses.begin() + start[a + 1];
      std::sort(lo, hi,
                [](const Use& x, const Use& y) { return std::tie(x.b, x.face) < std::tie(y.b, y.face); });
      for (auto i = lo; i < hi;) {
        auto j = i;
        while (j < hi && j->b == i->b) ++j;
        const auto n = j - i;
        if (n == 1) open[a] = open[static_cast<std::size_t>(i->b)] = 1;
        if (n > 2 || (n == 2 && i->forward == (i + 1)->forward))
          for (auto k = i; k < j; ++k) add(k->face, Defect::NonManifoldEdge);
        if (n == 2) {
          add_partner(i->face, (i + 1)->face);
          if ((i + 1)->face != i->face) add_partner((i + 1)->face, i->face);
        }
        // Copies share their edges (two 4-cycles on one 4 nodes have two edges in common).
        for (auto x = i; x < j; ++x)
          for (auto y = x + 1; y < j; ++y)
            if (x->face != y->face &&
                key[static_cast<std::size_t>(x->face)] == key[static_cast<std::size_t>(y->face)]) {
              add(x->face, Defect::DuplicateFace);
              add(y->face, Defect::DuplicateFace);
            }
        i = j;
      }
    }
    for (std::size_t f = 0; f < nf; ++f)
      for (int x = 0; x < n_partners[f]; ++x)
        for (int y = x + 1; y < n_partners[f]; ++y)
          if (partner[f][static_cast<std::size_t>(x)] == partner[f][static_cast<std::size_t>(y)]) {
            add(static_cast<int>(f), Defect::SharedEdges);
            add(partner[f][static_cast<std::size_t>(x)], Defect::SharedEdges);
          }
    // Doublets: a node every edge of which has two faces, with two faces around it.
    std::vector<int> n_faces(ni, 0);
    m.for_each_face([&](FaceH f) {
      const auto fn = m.face_nodes(f);
      for (int j = 0; j < m.face_size(f); ++j)
        ++n_faces[static_cast<std::size_t>(ident[static_cast<std::size_t>(fn[j].idx)])];
    });
    m.for_each_face([&](FaceH f) {
      const auto fn = m.face_nodes(f);
      for (int j = 0; j < m.face_size(f); ++j) {
        const auto id = static_cast<std::size_t>(ident[static_cast<std::size_t>(fn[j].idx)]);
        if (n_faces[id] == 2 && open[id] == 0) add(f.idx, Defect::Doublet);
      }
    });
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
