#include "fe_bridge/chart/planar.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "mesher/core/metric.hpp"

namespace aniquad {

PlanarChart fit_plane(std::span<const Vec3> pts, const Vec3& normal_hint) {
  PlanarChart c;
  if (pts.empty()) return c;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Mat3 C = Mat3::Zero();
  for (const Vec3& p : pts) C += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(C);
  c.origin = mean;
  c.normal = es.eigenvectors().col(0).normalized();
  if (normal_hint.squaredNorm() > 0 ? c.normal.dot(normal_hint) < 0 : c.normal.z() < 0) c.normal = -c.normal;
  // Keep x and y as they are for a mesh in the xy plane (the common case).
  Vec3 a = std::abs(c.normal.dot(Vec3::UnitX())) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  c.e1 = (a - a.dot(c.normal) * c.normal).normalized();
  c.e2 = c.normal.cross(c.e1);
  for (const Vec3& p : pts) {
    c.max_deviation = std::max(c.max_deviation, std::abs((p - mean).dot(c.normal)));
    c.extent = std::max(c.extent, (p - mean).norm());
  }
  return c;
}

void PlanarMetric::eval(const Vec2& uv, Vec3* xyz, Mat2* M) const {
  const Vec3 x = chart_.to_xyz(uv);
  if (xyz != nullptr) *xyz = x;
  if (M != nullptr) *M = metric::surface_metric(field_.at(x), chart_.e1, chart_.e2);
}

ChartedPatch make_charted_patch(int patch, std::vector<NodeData> nodes, std::vector<std::vector<NodeH>> faces,
                                std::vector<std::int64_t> local2global, bool refuse_folds) {
  ChartedPatch out;
  out.local2global = std::move(local2global);
  std::vector<double> area(faces.size(), 0.0);
  double total = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& v = faces[f];
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec2& p = nodes[v[i].idx].uv;
      const Vec2& q = nodes[v[(i + 1) % v.size()].idx].uv;
      area[f] += 0.5 * (p.x() * q.y() - p.y() * q.x());
    }
    total += area[f];
  }
  out.flipped = total < 0;
  if (refuse_folds)
    for (std::size_t f = 0; f < faces.size(); ++f)
      if (out.flipped ? area[f] >= 0 : area[f] <= 0)
        throw std::invalid_argument("patch " + std::to_string(patch) + ": face " + std::to_string(f) +
                                    " is folded in (u,v) (area " + std::to_string(area[f]) + ", patch " +
                                    std::to_string(total) +
                                    "): an inverted input face or a chart it cannot cut");
  if (out.flipped)
    for (auto& v : faces) std::reverse(v.begin(), v.end());
  try {
    out.mesh = Mesh::from_faces(std::move(nodes), faces);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("patch " + std::to_string(patch) + ": " + e.what());
  }
  out.mesh.for_each_node([&](NodeH n) {
    // t: the node's given id, so that the copies of a node (a periodic seam cut open) are one
    // boundary node to the checks and to the assembly (convert.cpp's numbering).
    const auto i = static_cast<std::size_t>(n.idx);
    const double id = i < out.local2global.size() ? static_cast<double>(out.local2global[i]) : 0.0;
    if (out.mesh.is_boundary(n)) out.mesh.set_cls(n, Classification{NodeKind::Curve, patch, id});
  });
  return out;
}

ChartedPatch chart_patch(int patch, std::span<const Vec3> nodes,
                         std::span<const std::vector<std::int64_t>> faces, const PlanarChart& chart,
                         const PatchMetric& metric) {
  std::vector<std::int64_t> l2g;
  for (const auto& f : faces) l2g.insert(l2g.end(), f.begin(), f.end());
  std::sort(l2g.begin(), l2g.end());
  l2g.erase(std::unique(l2g.begin(), l2g.end()), l2g.end());
  std::map<std::int64_t, int> g2l;
  for (std::size_t i = 0; i < l2g.size(); ++i) g2l[l2g[i]] = static_cast<int>(i);
  std::vector<NodeData> nd(l2g.size());
  for (std::size_t i = 0; i < nd.size(); ++i) {
    nd[i].uv = chart.to_uv(nodes[static_cast<std::size_t>(l2g[i])]);
    nd[i].xyz = nodes[static_cast<std::size_t>(l2g[i])];
    metric.eval(nd[i].uv, nullptr, &nd[i].M);
  }
  std::vector<std::vector<NodeH>> lf;
  for (const auto& f : faces) {
    std::vector<NodeH> v;
    for (std::int64_t g : f) v.emplace_back(g2l[g]);
    lf.push_back(std::move(v));
  }
  return make_charted_patch(patch, std::move(nd), std::move(lf), std::move(l2g), false);
}

std::map<int, std::vector<std::vector<std::int64_t>>> faces_by_patch(const OutputMesh& m) {
  std::map<int, std::vector<std::vector<std::int64_t>>> by_patch;
  for (std::size_t q = 0; q < m.quads.size(); ++q)
    by_patch[m.quad_patch.empty() ? 0 : m.quad_patch[q]].push_back({m.quads[q].begin(), m.quads[q].end()});
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    by_patch[m.triangle_patch.empty() ? 0 : m.triangle_patch[t]].push_back(
        {m.triangles[t].begin(), m.triangles[t].end()});
  return by_patch;
}

}  // namespace aniquad
