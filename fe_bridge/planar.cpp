#include "fe_bridge/planar.hpp"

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

ChartedPatch chart_patch(int patch, std::span<const Vec3> nodes,
                         std::span<const std::vector<std::int64_t>> faces, const PlanarChart& chart,
                         const PatchMetric& metric) {
  ChartedPatch out;
  std::map<std::int64_t, int> g2l;
  for (const auto& f : faces)
    for (std::int64_t g : f)
      if (g2l.emplace(g, 0).second) out.local2global.push_back(g);
  std::sort(out.local2global.begin(), out.local2global.end());
  for (std::size_t i = 0; i < out.local2global.size(); ++i) g2l[out.local2global[i]] = static_cast<int>(i);
  std::vector<NodeData> nd(out.local2global.size());
  for (std::size_t i = 0; i < nd.size(); ++i) {
    nd[i].uv = chart.to_uv(nodes[static_cast<std::size_t>(out.local2global[i])]);
    nd[i].xyz = nodes[static_cast<std::size_t>(out.local2global[i])];
    metric.eval(nd[i].uv, nullptr, &nd[i].M);
  }
  std::vector<std::vector<NodeH>> lf;
  double area = 0.0;
  for (const auto& f : faces) {
    std::vector<NodeH> v;
    for (std::int64_t g : f) v.emplace_back(g2l[g]);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec2& p = nd[v[i].idx].uv;
      const Vec2& q = nd[v[(i + 1) % v.size()].idx].uv;
      area += p.x() * q.y() - p.y() * q.x();
    }
    lf.push_back(std::move(v));
  }
  out.flipped = area < 0;
  if (out.flipped)
    for (auto& v : lf) std::reverse(v.begin(), v.end());
  try {
    out.mesh = Mesh::from_faces(std::move(nd), lf);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("patch " + std::to_string(patch) + ": " + e.what());
  }
  out.mesh.for_each_node([&](NodeH n) {
    if (out.mesh.is_boundary(n)) out.mesh.set_cls(n, Classification{NodeKind::Curve, patch, 0.0});
  });
  return out;
}

namespace {

/// The stored per-node metric of an output mesh, looked up by node id.
class NodeMetricLookup final : public MetricField {
 public:
  explicit NodeMetricLookup(const OutputMesh& m) : m_(m) {}
  [[nodiscard]] Mat3 at(const Vec3&) const override { return current_; }
  [[nodiscard]] std::string describe() const override { return "stored node metric"; }
  void select(std::int64_t node) {
    current_ = metric::from_voigt(m_.node_metric[static_cast<std::size_t>(node)]);
  }

 private:
  const OutputMesh& m_;
  Mat3 current_ = Mat3::Identity();
};

}  // namespace

QualityReport quality_of_output(const OutputMesh& m) {
  if (m.node_metric.size() != m.nodes.size())
    throw std::invalid_argument("the mesh file has no per-node metric");
  std::map<int, std::vector<std::vector<std::int64_t>>> by_patch;
  for (std::size_t q = 0; q < m.quads.size(); ++q)
    by_patch[m.quad_patch.empty() ? 0 : m.quad_patch[q]].push_back({m.quads[q].begin(), m.quads[q].end()});
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    by_patch[m.triangle_patch.empty() ? 0 : m.triangle_patch[t]].push_back(
        {m.triangles[t].begin(), m.triangles[t].end()});
  QualityReport total;
  QualityOptions qo;
  qo.keep_values = false;
  for (const auto& [patch, faces] : by_patch) {
    std::vector<Vec3> pts;
    for (const auto& f : faces)
      for (std::int64_t g : f) pts.push_back(m.nodes[static_cast<std::size_t>(g)]);
    const PlanarChart chart = fit_plane(pts);
    if (!chart.is_planar(1e-6))
      throw std::invalid_argument("patch " + std::to_string(patch) + " is curved (off its plane by " +
                                  std::to_string(chart.max_deviation) +
                                  "): its quality is in the .quality.json that `aniquad mesh` writes");
    NodeMetricLookup lookup(m);
    PlanarMetric pm(chart, lookup);
    ChartedPatch cp = chart_patch(patch, m.nodes, faces, chart, pm);
    cp.mesh.for_each_node([&](NodeH n) {
      lookup.select(cp.local2global[static_cast<std::size_t>(n.idx)]);
      Mat2 M;
      pm.eval(cp.mesh.uv(n), nullptr, &M);
      cp.mesh.set_metric(n, M);
    });
    combine(total, measure_quality(cp.mesh, qo));
  }
  return total;
}

}  // namespace aniquad
