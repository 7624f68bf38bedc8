#include "fe_bridge/driver/order2.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

namespace aniquad {
namespace {

/// The fraction f of the polyline p[0..n] at which half its length is reached.
double half_length_fraction(std::span<const Vec3> p) {
  const std::size_t n = p.size() - 1;
  std::vector<double> cum(p.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) cum[i + 1] = cum[i] + (p[i + 1] - p[i]).norm();
  const double half = 0.5 * cum[n];
  if (!(half > 0.0)) return 0.5;
  for (std::size_t i = 0; i < n; ++i)
    if (cum[i + 1] >= half) {
      const double seg = cum[i + 1] - cum[i];
      const double r = seg > 0.0 ? (half - cum[i]) / seg : 0.0;
      return (static_cast<double>(i) + r) / static_cast<double>(n);
    }
  return 0.5;
}

constexpr int kSamples = 8;  // sub-segments of an edge for its arc length

/// 1-D quadratic Lagrange basis on the nodes 0, 1/2, 1 (index 0, 1 = middle, 2) and derivative.
double lag(int k, double s) {
  return k == 0 ? 2.0 * (s - 0.5) * (s - 1.0) : k == 1 ? -4.0 * s * (s - 1.0) : 2.0 * s * (s - 0.5);
}
double dlag(int k, double s) {
  return k == 0 ? 4.0 * s - 3.0 : k == 1 ? 4.0 - 8.0 * s : 4.0 * s - 1.0;
}
// The 9 nodes (VTK order: corners, middles of edges 01 12 23 30, centre) on the 3×3 grid.
constexpr int kA[9] = {0, 2, 2, 0, 1, 2, 1, 0, 1};
constexpr int kB[9] = {0, 0, 2, 2, 0, 1, 2, 1, 1};

/// The (u,v) of node `n` as seen from the edge to `other`: a pole takes the other end's
/// coordinate along its collapsed side.
Vec2 uv_towards(const Mesh& m, NodeH n, NodeH other) {
  Vec2 uv = m.uv(n);
  if (m.is_pole(n)) uv[m.pole(n)] = m.uv(other)[m.pole(n)];
  return uv;
}

/// Moves every uv[i] to the surface point nearest target[i] (Gauss–Newton from uv[i], kept in
/// the patch's (u,v) box; a step that does not bring the point closer is not taken); x[i] gets
/// the point.
void project(const Surface& surface, const PatchInfo& patch, std::span<const Vec3> target,
             std::vector<Vec2>& uv, std::vector<Vec3>& x) {
  std::vector<Vec3> ru(uv.size()), rv(uv.size());
  x.resize(uv.size());
  surface.evaluate(uv, x, ru, rv);
  std::vector<Vec2> trial(uv.size());
  std::vector<Vec3> tx(uv.size());
  for (int it = 0; it < 5; ++it) {
    for (std::size_t i = 0; i < uv.size(); ++i) {
      const Vec3 r = target[i] - x[i];
      const double a = ru[i].dot(ru[i]), b = ru[i].dot(rv[i]), c = rv[i].dot(rv[i]);
      const double det = a * c - b * b;
      Vec2 step = Vec2::Zero();
      if (det > 1e-14 * (a * c) && det > 0.0) {
        const double gu = ru[i].dot(r), gv = rv[i].dot(r);
        step = Vec2((c * gu - b * gv) / det, (a * gv - b * gu) / det);
      }
      trial[i] = (uv[i] + step).cwiseMax(patch.uv_min).cwiseMin(patch.uv_max);
    }
    surface.evaluate(trial, tx, {}, {});
    bool moved = false;
    for (std::size_t i = 0; i < uv.size(); ++i)
      if ((tx[i] - target[i]).squaredNorm() < (x[i] - target[i]).squaredNorm()) {
        uv[i] = trial[i];
        moved = true;
      }
    if (!moved) break;
    surface.evaluate(uv, x, ru, rv);
  }
}

}  // namespace

double quad9_area(const std::array<Vec3, 9>& x) {
  const double a = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0)),
               b = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double wa = (18.0 + std::sqrt(30.0)) / 36.0, wb = (18.0 - std::sqrt(30.0)) / 36.0;
  const double g[4] = {0.5 - 0.5 * b, 0.5 - 0.5 * a, 0.5 + 0.5 * a, 0.5 + 0.5 * b};
  const double w[4] = {0.5 * wb, 0.5 * wa, 0.5 * wa, 0.5 * wb};
  double area = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      Vec3 xs = Vec3::Zero(), xt = Vec3::Zero();
      for (int k = 0; k < 9; ++k) {
        xs += dlag(kA[k], g[i]) * lag(kB[k], g[j]) * x[k];
        xt += lag(kA[k], g[i]) * dlag(kB[k], g[j]) * x[k];
      }
      area += w[i] * w[j] * xs.cross(xt).norm();
    }
  return area;
}

std::vector<CurvedDefect> merge_passes(const std::vector<CurvedDefect>& first,
                                       const std::vector<CurvedDefect>& second, std::size_t n_curve_edges) {
  std::vector<CurvedDefect> out;
  auto still = [&](const CurvedDefect& d) {
    return std::any_of(second.begin(), second.end(), [&](const CurvedDefect& s) {
      return !s.straightened && s.patch == d.patch && s.quad == d.quad;
    });
  };
  for (CurvedDefect d : first) {
    if (still(d)) continue;
    d.straightened = true;
    out.push_back(d);
  }
  for (const CurvedDefect& s : second)
    if (!s.straightened) out.push_back(s);
  for (std::size_t k = 0; k < n_curve_edges; ++k) out.push_back({-1, -1, Vec3::Zero(), 0.0, true});
  return out;
}

Vec3 curve_midpoint(const CurveGeometry& c, double t0, double t1) {
  std::vector<double> t(kSamples + 1);
  for (int i = 0; i <= kSamples; ++i) t[i] = t0 + (t1 - t0) * i / kSamples;
  std::vector<Vec3> x(t.size());
  c.evaluate(t, x, {});
  const double f = half_length_fraction(x);
  const double tm = t0 + f * (t1 - t0);
  Vec3 out;
  c.evaluate({&tm, 1}, {&out, 1}, {});
  return out;
}

std::vector<EdgeH> order2_inner_edges(const Mesh& m) {
  // Face order, then each face's edges in order: the faces and their nodes come in the same order
  // on every rank (a patch mesh sent to its writer keeps them; its edge indices need not).
  std::vector<EdgeH> out;
  std::vector<char> seen(static_cast<std::size_t>(m.n_edges_allocated()), 0);
  m.for_each_face([&](FaceH f) {
    if (!m.is_quad(f)) return;
    for (HalfedgeH h : m.face_halfedges(f)) {
      const EdgeH e = Mesh::edge(h);
      if (seen[e.idx] != 0 || m.is_boundary(Mesh::halfedge(e, 0)) || m.is_boundary(Mesh::halfedge(e, 1)))
        continue;
      seen[e.idx] = 1;
      out.push_back(e);
    }
  });
  return out;
}

std::vector<std::array<std::int64_t, 5>> elevate_patch(const Mesh& m, const PatchInfo& patch,
                                                       std::span<const std::int64_t> gid,
                                                       const CurveEdgeMiddles& cm, std::int64_t first_id,
                                                       std::int64_t first_quad, std::vector<Vec3>& xyz,
                                                       std::vector<CurvedDefect>* defects,
                                                       std::vector<std::size_t>* want_straight) {
  const Surface& surface = *patch.surface;
  // Curve edges by their end nodes (a closed curve of two segments has two with the same ends).
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::size_t>> by_ends;
  for (std::size_t k = 0; k < cm.ends.size(); ++k)
    by_ends[{std::min(cm.ends[k][0], cm.ends[k][1]), std::max(cm.ends[k][0], cm.ends[k][1])}].push_back(k);

  std::vector<int> patch_curves;
  for (const auto& loop : patch.loops)
    for (const CurveUse& u : loop) patch_curves.push_back(u.curve);
  std::sort(patch_curves.begin(), patch_curves.end());

  // Every edge of a quad: its middle's (u,v) along its straight (u,v) line at half its 3D length.
  std::vector<std::int64_t> edge_id(static_cast<std::size_t>(m.n_edges_allocated()), -1);
  std::vector<Vec2> edge_uv(edge_id.size(), Vec2::Zero());
  std::vector<EdgeH> quad_edges;
  m.for_each_edge([&](EdgeH e) {
    const HalfedgeH h0 = Mesh::halfedge(e, 0), h1 = Mesh::halfedge(e, 1);
    const bool q0 = !m.is_boundary(h0) && m.is_quad(m.face(h0)),
               q1 = !m.is_boundary(h1) && m.is_quad(m.face(h1));
    if (q0 || q1) quad_edges.push_back(e);
  });
  // Each edge from its end with the smaller global id (then (u,v): a seam's two copies of a
  // node), whatever the half-edge numbering: the same floating-point path on every rank.
  auto canonical = [&](EdgeH e) {
    const HalfedgeH h = Mesh::halfedge(e, 0);
    const NodeH a = m.from_node(h), b = m.to_node(h);
    const auto ka = std::make_tuple(gid[a.idx], m.uv(a).x(), m.uv(a).y());
    const auto kb = std::make_tuple(gid[b.idx], m.uv(b).x(), m.uv(b).y());
    return ka <= kb ? h : Mesh::opposite(h);
  };
  std::vector<Vec2> samples;
  samples.reserve(quad_edges.size() * (kSamples + 1));
  for (EdgeH e : quad_edges) {
    const HalfedgeH h = canonical(e);
    const NodeH a = m.from_node(h), b = m.to_node(h);
    const Vec2 ua = uv_towards(m, a, b), ub = uv_towards(m, b, a);
    for (int i = 0; i <= kSamples; ++i)
      samples.push_back(ua + (ub - ua) * (static_cast<double>(i) / kSamples));
  }
  std::vector<Vec3> sx(samples.size());
  surface.evaluate(samples, sx, {}, {});
  std::vector<Vec2> mid_uv;
  for (std::size_t k = 0; k < quad_edges.size(); ++k) {
    const std::span<const Vec3> pts(&sx[k * (kSamples + 1)], kSamples + 1);
    const double f = half_length_fraction(pts);
    const Vec2 ua = samples[k * (kSamples + 1)], ub = samples[k * (kSamples + 1) + kSamples];
    edge_uv[quad_edges[k].idx] = ua + f * (ub - ua);
    mid_uv.push_back(edge_uv[quad_edges[k].idx]);
  }
  // Then the surface point nearest the chord's middle: the edge follows the surface's shortest
  // way between its ends (a (u,v) line near a pole is a small circle, far from it).
  std::vector<Vec3> chord_mid(quad_edges.size());
  for (std::size_t k = 0; k < quad_edges.size(); ++k) {
    const HalfedgeH h = canonical(quad_edges[k]);
    chord_mid[k] = 0.5 * (m.xyz(m.from_node(h)) + m.xyz(m.to_node(h)));
  }
  std::vector<Vec3> mid_x;
  project(surface, patch, chord_mid, mid_uv, mid_x);
  for (std::size_t k = 0; k < quad_edges.size(); ++k) edge_uv[quad_edges[k].idx] = mid_uv[k];

  // Ids: inner edges (order2_inner_edges' order), then the curve edges' shared nodes.
  const std::size_t base = xyz.size();
  std::int64_t next = first_id;
  std::vector<Vec3> local;  // coordinates of this patch's new nodes, by id - first_id
  std::vector<std::size_t> pos_of_edge(edge_id.size(), 0);
  for (std::size_t k = 0; k < quad_edges.size(); ++k) pos_of_edge[quad_edges[k].idx] = k;
  for (EdgeH e : order2_inner_edges(m)) {
    edge_id[e.idx] = next++;
    local.push_back(mid_x[pos_of_edge[e.idx]]);
  }
  auto node_x = [&](std::int64_t id) -> Vec3 {
    if (id >= first_id && id < first_id + static_cast<std::int64_t>(local.size()))
      return local[static_cast<std::size_t>(id - first_id)];
    return cm.xyz.at(static_cast<std::size_t>(id - cm.first_id));
  };
  for (EdgeH e : quad_edges) {
    if (edge_id[e.idx] >= 0) continue;
    const HalfedgeH h = Mesh::halfedge(e, 0);
    const std::int64_t ga = gid[m.from_node(h).idx], gb = gid[m.to_node(h).idx];
    auto it = by_ends.find({std::min(ga, gb), std::max(ga, gb)});
    std::vector<std::size_t> near;
    if (it == by_ends.end()) {
      // A loop that joins two curves at a CAD point within the loader's tolerance of a curve's
      // own end (OCC's Bottom.brep: 1e-3 apart): an edge of the patch's curves from one of the
      // same nodes (the nearest middle wins below).
      for (const auto& [ends, ks] : by_ends)
        if (ends.first == ga || ends.second == ga || ends.first == gb || ends.second == gb)
          for (std::size_t k : ks)
            if (std::binary_search(patch_curves.begin(), patch_curves.end(), cm.curve[k])) near.push_back(k);
    }
    if (it == by_ends.end() && near.empty()) {
      auto where = [&](NodeH n) {
        const Classification& c = m.cls(n);
        return std::string(c.kind == NodeKind::Vertex  ? "point "
                           : c.kind == NodeKind::Curve ? "curve "
                                                       : "surface ") +
               std::to_string(c.tag) + (c.kind == NodeKind::Curve ? " t=" + std::to_string(c.t) : "");
      };
      throw std::logic_error("patch " + std::to_string(patch.tag) + ": boundary edge " + std::to_string(ga) +
                             "-" + std::to_string(gb) + " (" + where(m.from_node(h)) + ", " +
                             where(m.to_node(h)) + ") is on no curve");
    }
    const std::vector<std::size_t>& candidates = it != by_ends.end() ? it->second : near;
    // Same ends: the curve edge whose middle is nearest the surface's (a closed curve of two
    // segments). Near the ends only: the one nearest the chord's middle, which uses global data
    // only, so both patches of the curve pick the same node.
    const Vec3 target = it != by_ends.end() ? mid_x[pos_of_edge[e.idx]] : chord_mid[pos_of_edge[e.idx]];
    // Candidates whose middles coincide (two CAD curves on the same ends and the same place, as
    // in OCC's shell1.brep) are one: the first, whichever patch asks.
    const double chord = (m.xyz(m.from_node(h)) - m.xyz(m.to_node(h))).norm();
    std::size_t best = candidates.front();
    double best_d = (cm.xyz[best] - target).norm();
    for (std::size_t k : candidates) {
      const double d = (cm.xyz[k] - target).norm();
      if (d < best_d && (cm.xyz[k] - cm.xyz[best]).norm() > 0.1 * chord) best_d = d, best = k;
    }
    edge_id[e.idx] = cm.first_id + static_cast<std::int64_t>(best);
  }

  // Centres, then the check of every curved quad.
  std::vector<FaceH> quads;
  m.for_each_face([&](FaceH f) {
    if (m.is_quad(f)) quads.push_back(f);
  });
  struct Q {
    std::array<Vec2, 9> uv;
    std::array<std::int64_t, 9> id;
  };
  std::vector<Q> qs(quads.size());
  std::vector<Vec2> centre_uv(quads.size());
  for (std::size_t k = 0; k < quads.size(); ++k) {
    const auto fn = m.face_nodes(quads[k]);
    const auto fh = m.face_halfedges(quads[k]);
    Q& q = qs[k];
    for (int i = 0; i < 4; ++i) {
      const NodeH n = fn[i];
      q.uv[i] = m.uv(n);
      if (m.is_pole(n)) {
        const int c = m.pole(n);
        q.uv[i][c] = 0.5 * (m.uv(fn[(i + 3) % 4])[c] + m.uv(fn[(i + 1) % 4])[c]);
      }
      q.id[i] = gid[n.idx];
      const EdgeH e = Mesh::edge(fh[i]);
      q.uv[4 + i] = edge_uv[e.idx];
      q.id[4 + i] = edge_id[e.idx];
    }
    centre_uv[k] =
        0.5 * (q.uv[4] + q.uv[5] + q.uv[6] + q.uv[7]) - 0.25 * (q.uv[0] + q.uv[1] + q.uv[2] + q.uv[3]);
    q.uv[8] = centre_uv[k];
  }
  // The centre: the surface point nearest the Coons point of the corners and edge middles.
  std::vector<Vec3> coons(quads.size());
  for (std::size_t k = 0; k < quads.size(); ++k) {
    const auto fn = m.face_nodes(quads[k]);
    Vec3 c = Vec3::Zero();
    for (int i = 0; i < 4; ++i) c += 0.5 * node_x(qs[k].id[4 + i]) - 0.25 * m.xyz(fn[i]);
    coons[k] = c;
  }
  std::vector<Vec3> centre_x;
  project(surface, patch, coons, centre_uv, centre_x);
  for (std::size_t k = 0; k < quads.size(); ++k) qs[k].uv[8] = centre_uv[k];
  for (std::size_t k = 0; k < quads.size(); ++k) {
    qs[k].id[8] = next++;
    local.push_back(centre_x[k]);
  }

  // Surface normals (r_u × r_v: the mesh is counter-clockwise in (u,v)) at the Gauss points.
  const double g = 0.5 * std::sqrt(3.0 / 5.0);
  const double gp[3] = {0.5 - g, 0.5, 0.5 + g};
  std::vector<Vec2> guv;
  guv.reserve(quads.size() * 9);
  for (const Q& q : qs)
    for (double s : gp)
      for (double t : gp) {
        Vec2 uv = Vec2::Zero();
        for (int i = 0; i < 9; ++i) uv += lag(kA[i], s) * lag(kB[i], t) * q.uv[i];
        guv.push_back(uv);
      }
  std::vector<Vec3> ru(guv.size()), rv(guv.size());
  surface.evaluate(guv, {}, ru, rv);

  auto min_jacobian = [&](const Q& q, std::size_t k, Vec3& where) {
    std::array<Vec3, 9> x;
    for (int i = 0; i < 9; ++i) x[i] = i < 4 ? m.xyz(m.face_nodes(quads[k])[i]) : node_x(q.id[i]);
    double size = 0.0;
    for (int i = 0; i < 4; ++i) size = std::max(size, (x[(i + 1) % 4] - x[i]).squaredNorm());
    double worst = INFINITY;
    int j = 0;
    for (double s : gp)
      for (double t : gp) {
        Vec3 xs = Vec3::Zero(), xt = Vec3::Zero(), xp = Vec3::Zero();
        for (int i = 0; i < 9; ++i) {
          xs += dlag(kA[i], s) * lag(kB[i], t) * x[i];
          xt += lag(kA[i], s) * dlag(kB[i], t) * x[i];
          xp += lag(kA[i], s) * lag(kB[i], t) * x[i];
        }
        const Vec3 n = ru[k * 9 + j].cross(rv[k * 9 + j]);
        ++j;
        const double nn = n.norm();
        const double jac = nn > 0.0 && size > 0.0 ? xs.cross(xt).dot(n) / (nn * size) : -1.0;
        if (jac < worst) worst = jac, where = xp;
      }
    return worst;
  };
  std::vector<std::size_t> bad;
  for (std::size_t k = 0; k < quads.size(); ++k) {
    Vec3 at;
    if (!(min_jacobian(qs[k], k, at) > 0.0)) bad.push_back(k);
  }
  const std::vector<std::size_t> first_bad = bad;
  // Straighten the inner edges and the centre of each folded quad, a few times over (a
  // straightened edge changes its neighbour too).
  for (int pass = 0; pass < 3 && !bad.empty(); ++pass) {
    for (std::size_t k : bad) {
      const Q& q = qs[k];
      const auto fn = m.face_nodes(quads[k]);
      for (int i = 0; i < 4; ++i) {
        const std::int64_t id = q.id[4 + i];
        if (id >= first_id && id < first_id + static_cast<std::int64_t>(local.size()))
          local[static_cast<std::size_t>(id - first_id)] = 0.5 * (m.xyz(fn[i]) + m.xyz(fn[(i + 1) % 4]));
      }
    }
    for (std::size_t k : bad) {
      const Q& q = qs[k];
      const auto fn = m.face_nodes(quads[k]);
      Vec3 c = Vec3::Zero();
      for (int i = 0; i < 4; ++i) c += 0.5 * node_x(q.id[4 + i]) - 0.25 * m.xyz(fn[i]);
      local[static_cast<std::size_t>(q.id[8] - first_id)] = c;
    }
    std::vector<std::size_t> still;
    for (std::size_t k = 0; k < quads.size(); ++k) {
      Vec3 at;
      if (!(min_jacobian(qs[k], k, at) > 0.0)) still.push_back(k);
    }
    bad = std::move(still);
  }
  // Still folded: a curve edge bulges across a thin quad. Its middle is shared with the patch
  // on the curve's other side, so the caller straightens it for both and calls again.
  if (want_straight != nullptr)
    for (std::size_t k : bad)
      for (int i = 0; i < 4; ++i) {
        const std::int64_t id = qs[k].id[4 + i];
        const bool own = id >= first_id && id < first_id + static_cast<std::int64_t>(local.size());
        if (!own) want_straight->push_back(static_cast<std::size_t>(id - cm.first_id));
      }
  if (defects != nullptr)
    for (std::size_t k : first_bad) {
      Vec3 at;
      const double j = min_jacobian(qs[k], k, at);
      defects->push_back({patch.tag, first_quad + static_cast<std::int64_t>(k), at, j, j > 0.0});
    }
  xyz.insert(xyz.begin() + static_cast<std::ptrdiff_t>(base), local.begin(), local.end());
  std::vector<std::array<std::int64_t, 5>> out(quads.size());
  for (std::size_t k = 0; k < quads.size(); ++k)
    for (int i = 0; i < 5; ++i) out[k][i] = qs[k].id[4 + i];
  return out;
}

}  // namespace aniquad
