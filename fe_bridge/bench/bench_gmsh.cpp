// Gmsh's recombination result as an aniquad::Mesh, so that measure_quality() gives the very
// same figures for Gmsh as for aniquad (metric at every node from the patch's SurfaceMetric).
#include <cmath>
#include <stdexcept>

#include "fe_bridge/bench/bench.hpp"

namespace aniquad::bench_detail {
namespace {

/// The node data of point i of Gmsh's result.
NodeData node_data(const Mesh& bg, const std::vector<int>& live, const GmshRecombineResult& r, int i,
                   const PatchMetric& metric, int patch_tag) {
  NodeData d;
  d.uv = r.points[i];
  d.cls = {NodeKind::Surface, patch_tag, 0.0};
  if (i < static_cast<int>(live.size())) {
    const NodeH n(live[i]);
    // Gmsh keeps boundary nodes in place; an interior node it moved gets a fresh metric.
    if ((bg.uv(n) - d.uv).norm() <= 1e-14 * (1.0 + bg.uv(n).norm())) {
      d.xyz = bg.xyz(n);
      d.M = bg.metric(n);
      d.cls = bg.cls(n);
      return d;
    }
    if (bg.cls(n).kind != NodeKind::Surface) d.cls = bg.cls(n);
  }
  metric.eval(d.uv, &d.xyz, &d.M);
  return d;
}

/// A new node on the patch boundary (a subdivided boundary edge) lies on the curve of its
/// boundary neighbours: classify it there, t midway between theirs. Next to a CAD point (a
/// Vertex neighbour, whose t on the curve is not known here) it takes its curve neighbour's
/// t, so (tag, t) does not name it alone: a surface check of such a mesh must be given node
/// ids (bench_distributions.cpp does).
void classify_boundary(Mesh& m) {
  m.for_each_node([&](NodeH n) {
    if (m.cls(n).kind != NodeKind::Surface || !m.is_boundary(n)) return;
    const HalfedgeH out = m.halfedge(n);  // boundary half-edge leaving n
    const NodeH a = m.to_node(out);
    const NodeH b = m.from_node(m.prev(out));
    const Classification& ca = m.cls(a);
    const Classification& cb = m.cls(b);
    Classification c{NodeKind::Curve, -1, 0.0};
    if (ca.kind == NodeKind::Curve && cb.kind == NodeKind::Curve && ca.tag == cb.tag) {
      c = {NodeKind::Curve, ca.tag, 0.5 * (ca.t + cb.t)};
    } else if (ca.kind == NodeKind::Curve) {
      c = {NodeKind::Curve, ca.tag, ca.t};
    } else if (cb.kind == NodeKind::Curve) {
      c = {NodeKind::Curve, cb.tag, cb.t};
    }
    if (c.tag >= 0) m.set_cls(n, c);
  });
}

}  // namespace

Mesh mesh_from_gmsh(const Mesh& bg, const GmshRecombineResult& r, const PatchMetric& metric, int patch_tag) {
  std::vector<int> live;  // Gmsh's input point i = live node live[i] of bg
  bg.for_each_node([&](NodeH n) { live.push_back(n.idx); });
  if (r.points.size() < live.size())
    throw std::runtime_error("gmsh-" + std::to_string(r.algorithm) + ": " + std::to_string(r.points.size()) +
                             " points for " + std::to_string(live.size()) + " input nodes");
  // Only the points used by an element become nodes (Gmsh's clean-up may leave some unused).
  std::vector<int> id(r.points.size(), -1);
  std::vector<NodeData> nodes;
  std::vector<std::vector<int>> faces;
  auto use = [&](int i) {
    if (id[i] < 0) {
      id[i] = static_cast<int>(nodes.size());
      nodes.push_back(node_data(bg, live, r, i, metric, patch_tag));
    }
    return id[i];
  };
  for (const auto& q : r.quads) faces.push_back({use(q[0]), use(q[1]), use(q[2]), use(q[3])});
  for (const auto& t : r.triangles) faces.push_back({use(t[0]), use(t[1]), use(t[2])});
  Mesh m = Mesh::from_index_faces(std::move(nodes), faces);
  classify_boundary(m);
  return m;
}

}  // namespace aniquad::bench_detail
