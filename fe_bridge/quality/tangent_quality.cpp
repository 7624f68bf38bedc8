#include "fe_bridge/quality/tangent_quality.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "mesher/core/mesh.hpp"
#include "mesher/core/metric.hpp"
#include "mesher/core/surface_check.hpp"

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
  std::array<Vec3, 4> p;
  const std::size_t k = std::min<std::size_t>(f.size(), p.size());
  for (std::size_t i = 0; i < k; ++i) p[i] = m.nodes[static_cast<std::size_t>(f[i])];
  return face_vector_area({p.data(), k});  // the surface check's (surface_check.hpp)
}

/// The patch's nodes numbered 0..n−1 in the order of their global ids (so every loop over them
/// or over edges sorted by their ends runs in the order of the global ids).
struct LocalIds {
  std::vector<std::int64_t> global;  ///< local → global, ascending
  std::vector<std::vector<int>> faces;

  explicit LocalIds(const std::vector<std::vector<std::int64_t>>& fs) {
    for (const auto& f : fs) global.insert(global.end(), f.begin(), f.end());
    std::sort(global.begin(), global.end());
    global.erase(std::unique(global.begin(), global.end()), global.end());
    faces.reserve(fs.size());
    for (const auto& f : fs) {
      std::vector<int> l;
      l.reserve(f.size());
      for (std::int64_t g : f)
        l.push_back(static_cast<int>(std::lower_bound(global.begin(), global.end(), g) - global.begin()));
      faces.push_back(std::move(l));
    }
  }
};

/// Every face on its own in its tangent plane (nodes duplicated per face).
Mesh face_mesh(const OutputMesh& m, const std::vector<std::vector<std::int64_t>>& faces, const LocalIds& ids,
               const std::vector<Vec3>& normal) {
  std::vector<NodeData> nd;
  std::vector<std::vector<NodeH>> lf;
  lf.reserve(faces.size());
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const auto& f = faces[k];
    Vec3 n = Vec3::Zero(), c = Vec3::Zero();
    for (std::size_t i = 0; i < f.size(); ++i)
      n += normal[static_cast<std::size_t>(ids.faces[k][i])], c += m.nodes[static_cast<std::size_t>(f[i])];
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
  const LocalIds ids(faces);
  const std::size_t n_nodes = ids.global.size();
  std::vector<Vec3> normal(n_nodes, Vec3::Zero());
  std::vector<std::pair<int, int>> edges;  // every face's edges, (smaller, larger) local id
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Vec3 a = vector_area(m, faces[k]);
    const std::vector<int>& f = ids.faces[k];
    for (std::size_t i = 0; i < f.size(); ++i) {
      normal[static_cast<std::size_t>(f[i])] += a;
      const int p = f[i], q = f[(i + 1) % f.size()];
      edges.emplace_back(std::min(p, q), std::max(p, q));
    }
  }
  std::sort(edges.begin(), edges.end());
  struct EdgeUse {
    int a, b, n;
  };
  std::vector<EdgeUse> edge_uses;
  for (const auto& e : edges) {
    if (!edge_uses.empty() && edge_uses.back().a == e.first && edge_uses.back().b == e.second)
      ++edge_uses.back().n;
    else
      edge_uses.push_back({e.first, e.second, 1});
  }
  for (Vec3& n : normal)
    if (n.squaredNorm() > 0) n.normalize();
  QualityOptions qo;
  qo.keep_values = keep_face_values;
  QualityReport r = measure_quality(face_mesh(m, faces, ids, normal), qo);
  r.edge_lengths.clear();  // the face mesh's (each edge once per face); lengths below
  // Nodes and edges from the connectivity: a node is interior when none of its edges is open.
  std::vector<int> valence(n_nodes, 0);
  std::vector<char> on_boundary(n_nodes, 0);
  for (const EdgeUse& e : edge_uses)
    for (int l : {e.a, e.b}) {
      ++valence[static_cast<std::size_t>(l)];
      on_boundary[static_cast<std::size_t>(l)] = on_boundary[static_cast<std::size_t>(l)] || e.n == 1;
    }
  r.n_nodes = static_cast<std::int64_t>(n_nodes);
  r.n_interior_nodes = r.n_irregular_interior = 0;
  for (std::size_t l = 0; l < n_nodes; ++l)
    if (valence[l] > 0 && !on_boundary[l]) ++r.n_interior_nodes, r.n_irregular_interior += valence[l] != 4;
  r.n_edges = r.n_length_in_sqrt2 = r.n_length_in_2 = 0;
  r.length = Stats{};
  r.length_hist = Histogram(0.0, qo.length_max, qo.length_bins);
  auto end_length = [&](int l, const Vec3& d) {
    const auto [e1, e2] = frame(normal[static_cast<std::size_t>(l)]);
    const Mat2 M = metric::surface_metric(
        metric::from_voigt(m.node_metric[static_cast<std::size_t>(ids.global[static_cast<std::size_t>(l)])]),
        e1, e2);
    return metric::length(Vec2(d.dot(e1), d.dot(e2)), M);
  };
  for (const EdgeUse& e : edge_uses) {
    const Vec3 d = m.nodes[static_cast<std::size_t>(ids.global[static_cast<std::size_t>(e.b)])] -
                   m.nodes[static_cast<std::size_t>(ids.global[static_cast<std::size_t>(e.a)])];
    const double l = 0.5 * (end_length(e.a, d) + end_length(e.b, d));
    ++r.n_edges;
    r.length.add(l);
    r.length_hist.add(l);
    if (l >= std::numbers::sqrt2 / 2.0 && l <= std::numbers::sqrt2) ++r.n_length_in_sqrt2;
    if (l >= 0.5 && l <= 2.0) ++r.n_length_in_2;
  }
  return r;
}

}  // namespace aniquad
