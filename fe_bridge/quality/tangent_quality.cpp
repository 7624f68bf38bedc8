#include "fe_bridge/quality/tangent_quality.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "mesher/core/mesh.hpp"
#include "mesher/core/metric.hpp"

namespace aniquad {
namespace {

/// An orthonormal tangent frame (e1, e2) with e1 × e2 = n (n unit or zero).
std::pair<Vec3, Vec3> frame(Vec3 n) {
  if (!(n.squaredNorm() > 0)) n = Vec3::UnitZ();  // an isolated degenerate node: any plane
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = (a - a.dot(n) * n).normalized();
  return {e1, n.cross(e1)};
}

Vec3 vector_area(const OutputMesh& m, const std::vector<std::int64_t>& f) {
  Vec3 a = Vec3::Zero();
  const Vec3& o = m.nodes[static_cast<std::size_t>(f[0])];
  for (std::size_t i = 1; i + 1 < f.size(); ++i)
    a += 0.5 *
         (m.nodes[static_cast<std::size_t>(f[i])] - o).cross(m.nodes[static_cast<std::size_t>(f[i + 1])] - o);
  return a;
}

/// Every face on its own in its tangent plane (nodes duplicated per face).
Mesh face_mesh(const OutputMesh& m, const std::vector<std::vector<std::int64_t>>& faces,
               const std::map<std::int64_t, Vec3>& normal) {
  std::vector<NodeData> nd;
  std::vector<std::vector<NodeH>> lf;
  for (const auto& f : faces) {
    Vec3 n = Vec3::Zero(), c = Vec3::Zero();
    for (std::int64_t g : f) n += normal.at(g), c += m.nodes[static_cast<std::size_t>(g)];
    c /= static_cast<double>(f.size());
    // A face that faces the way its nodes' normals do is measured in its own plane, normal to
    // its vector area: there every corner has the sign it has about the face's own normal, as
    // the surface check (surface_check.hpp) asks (a warped quad, e.g. one of a cone's apex fan,
    // projected on the mean of its node normals can show a straight corner it does not have).
    // One turned over against them, in the plane of their mean, where it shows as inverted.
    const Vec3 area = vector_area(m, f);
    const bool with_nodes = area.dot(n) > 0.0;
    if (with_nodes || n.squaredNorm() == 0) n = area;
    const auto [e1, e2] = frame(n.normalized());
    std::vector<NodeH> v;
    for (std::int64_t g : f) {
      const Vec3& x = m.nodes[static_cast<std::size_t>(g)];
      NodeData d;
      d.uv = Vec2((x - c).dot(e1), (x - c).dot(e2));
      d.xyz = x;
      d.M = metric::surface_metric(metric::from_voigt(m.node_metric[static_cast<std::size_t>(g)]), e1, e2);
      v.emplace_back(static_cast<int>(nd.size()));
      nd.push_back(d);
    }
    lf.push_back(std::move(v));
  }
  return Mesh::from_faces(std::move(nd), lf);
}

}  // namespace

QualityReport tangent_plane_quality(const OutputMesh& m, const std::vector<std::vector<std::int64_t>>& faces,
                                    bool keep_face_values) {
  std::map<std::int64_t, Vec3> normal;
  std::map<std::pair<std::int64_t, std::int64_t>, int> edge_uses;
  for (const auto& f : faces) {
    const Vec3 a = vector_area(m, f);
    for (std::size_t i = 0; i < f.size(); ++i) {
      auto [it, is_new] = normal.emplace(f[i], Vec3::Zero());
      it->second += a;
      const std::int64_t p = f[i], q = f[(i + 1) % f.size()];
      ++edge_uses[{std::min(p, q), std::max(p, q)}];
    }
  }
  for (auto& [g, n] : normal)
    if (n.squaredNorm() > 0) n.normalize();
  QualityOptions qo;
  qo.keep_values = keep_face_values;
  QualityReport r = measure_quality(face_mesh(m, faces, normal), qo);
  r.edge_lengths.clear();  // the face mesh's (each edge once per face); lengths below
  // Nodes and edges from the connectivity: a node is interior when none of its edges is open.
  std::map<std::int64_t, int> valence;
  std::map<std::int64_t, bool> on_boundary;
  for (const auto& [e, n] : edge_uses)
    for (std::int64_t g : {e.first, e.second}) {
      ++valence[g];
      on_boundary[g] = on_boundary[g] || n == 1;
    }
  r.n_nodes = static_cast<std::int64_t>(normal.size());
  r.n_interior_nodes = r.n_irregular_interior = 0;
  for (const auto& [g, k] : valence)
    if (!on_boundary[g]) ++r.n_interior_nodes, r.n_irregular_interior += k != 4;
  r.n_edges = r.n_length_in_sqrt2 = r.n_length_in_2 = 0;
  r.length = Stats{};
  r.length_hist = Histogram(0.0, qo.length_max, qo.length_bins);
  auto end_length = [&](std::int64_t g, const Vec3& d) {
    const auto [e1, e2] = frame(normal.at(g));
    const Mat2 M =
        metric::surface_metric(metric::from_voigt(m.node_metric[static_cast<std::size_t>(g)]), e1, e2);
    return metric::length(Vec2(d.dot(e1), d.dot(e2)), M);
  };
  for (const auto& [e, n] : edge_uses) {
    const Vec3 d = m.nodes[static_cast<std::size_t>(e.second)] - m.nodes[static_cast<std::size_t>(e.first)];
    const double l = 0.5 * (end_length(e.first, d) + end_length(e.second, d));
    ++r.n_edges;
    r.length.add(l);
    r.length_hist.add(l);
    if (l >= std::numbers::sqrt2 / 2.0 && l <= std::numbers::sqrt2) ++r.n_length_in_sqrt2;
    if (l >= 0.5 && l <= 2.0) ++r.n_length_in_2;
  }
  return r;
}

}  // namespace aniquad
