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

  LocalIds(const std::vector<std::vector<std::int64_t>>& fs, std::size_t n_global) {
    std::size_t uses = 0;
    for (const auto& f : fs) uses += f.size();
    std::vector<int> local;  // global → local, when the file's nodes are few against the uses
    if (n_global <= 8 * uses + 1024) {
      local.assign(n_global, -1);
      for (const auto& f : fs)
        for (std::int64_t g : f) local[static_cast<std::size_t>(g)] = 0;
      for (std::size_t g = 0; g < n_global; ++g)
        if (local[g] == 0) {
          local[g] = static_cast<int>(global.size());
          global.push_back(static_cast<std::int64_t>(g));
        }
    } else {
      for (const auto& f : fs) global.insert(global.end(), f.begin(), f.end());
      std::sort(global.begin(), global.end());
      global.erase(std::unique(global.begin(), global.end()), global.end());
    }
    faces.reserve(fs.size());
    for (const auto& f : fs) {
      std::vector<int> l;
      l.reserve(f.size());
      for (std::int64_t g : f)
        l.push_back(local.empty()
                        ? static_cast<int>(std::lower_bound(global.begin(), global.end(), g) - global.begin())
                        : local[static_cast<std::size_t>(g)]);
      faces.push_back(std::move(l));
    }
  }
};

/// Faces which[begin, end) each on its own in its tangent plane (nodes duplicated per face).
Mesh face_mesh(const OutputMesh& m, const std::vector<std::vector<std::int64_t>>& faces, const LocalIds& ids,
               const std::vector<Vec3>& normal, const std::vector<std::size_t>& which, std::size_t begin,
               std::size_t end) {
  std::vector<NodeData> nd;
  std::vector<std::vector<int>> lf;
  lf.reserve(end - begin);
  nd.reserve(4 * (end - begin));
  for (std::size_t w = begin; w < end; ++w) {
    const std::size_t k = which[w];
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
    std::vector<int> v;
    v.reserve(f.size());
    for (std::int64_t g : f) {
      const Vec3& x = m.nodes[static_cast<std::size_t>(g)];
      NodeData d;
      d.uv = Vec2((x - c).dot(e1), (x - c).dot(e2));
      d.xyz = x;
      d.M = metric::surface_metric(metric::from_voigt(m.node_metric[static_cast<std::size_t>(g)]), e1, e2);
      v.push_back(static_cast<int>(nd.size()));
      nd.push_back(d);
    }
    lf.push_back(std::move(v));
  }
  return Mesh::from_index_faces(std::move(nd), lf);
}

/// Faces measured in chunks of this many (each chunk's face mesh stays small: a face mesh of a
/// whole large patch costs more in its allocation than in its measures).
constexpr std::size_t kChunk = 16384;

}  // namespace

QualityReport tangent_plane_quality(const OutputMesh& m, const std::vector<std::vector<std::int64_t>>& faces,
                                    bool keep_face_values, const TangentPart* part) {
  const LocalIds ids(faces, m.nodes.size());
  const std::size_t n_nodes = ids.global.size();
  std::vector<Vec3> normal(n_nodes, Vec3::Zero());
  std::vector<std::size_t> measured;  // the faces measured, in order
  for (std::size_t k = 0; k < faces.size(); ++k)
    if (part == nullptr || part->face[k] != 0) measured.push_back(k);
  const auto counted = [&](int l) {  // a node counted (its global id in the part)
    return part == nullptr ||
           part->node[static_cast<std::size_t>(ids.global[static_cast<std::size_t>(l)])] != 0;
  };
  std::vector<std::uint64_t> edges;  // every face's edges, (smaller, larger) local id in one word
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Vec3 a = vector_area(m, faces[k]);
    const std::vector<int>& f = ids.faces[k];
    for (std::size_t i = 0; i < f.size(); ++i) {
      normal[static_cast<std::size_t>(f[i])] += a;
      const auto p = static_cast<std::uint32_t>(f[i]), q = static_cast<std::uint32_t>(f[(i + 1) % f.size()]);
      edges.push_back(static_cast<std::uint64_t>(std::min(p, q)) << 32 | std::max(p, q));
    }
  }
  std::sort(edges.begin(), edges.end());
  struct EdgeUse {
    int a, b, n;
  };
  std::vector<EdgeUse> edge_uses;
  for (const std::uint64_t e : edges) {
    const int a = static_cast<int>(e >> 32), b = static_cast<int>(e & 0xffffffffU);
    if (!edge_uses.empty() && edge_uses.back().a == a && edge_uses.back().b == b)
      ++edge_uses.back().n;
    else
      edge_uses.push_back({a, b, 1});
  }
  for (Vec3& n : normal)
    if (n.squaredNorm() > 0) n.normalize();
  QualityOptions qo;
  qo.keep_values = keep_face_values;
  const std::size_t nm = measured.size();
  QualityReport r = measure_quality(face_mesh(m, faces, ids, normal, measured, 0, std::min(kChunk, nm)), qo);
  for (std::size_t b = kChunk; b < nm; b += kChunk)
    combine(r, measure_quality(face_mesh(m, faces, ids, normal, measured, b, std::min(b + kChunk, nm)), qo));
  r.edge_lengths.clear();  // the face meshes' (each edge once per face); lengths below
  // Nodes and edges from the connectivity: a node is interior when none of its edges is open.
  std::vector<int> valence(n_nodes, 0);
  std::vector<char> on_boundary(n_nodes, 0);
  for (const EdgeUse& e : edge_uses)
    for (int l : {e.a, e.b}) {
      ++valence[static_cast<std::size_t>(l)];
      on_boundary[static_cast<std::size_t>(l)] = on_boundary[static_cast<std::size_t>(l)] || e.n == 1;
    }
  r.n_nodes = r.n_interior_nodes = r.n_irregular_interior = 0;
  for (std::size_t l = 0; l < n_nodes; ++l) {
    if (!counted(static_cast<int>(l))) continue;
    ++r.n_nodes;
    if (valence[l] > 0 && !on_boundary[l]) ++r.n_interior_nodes, r.n_irregular_interior += valence[l] != 4;
  }
  r.n_edges = r.n_length_in_sqrt2 = r.n_length_in_2 = 0;
  r.length = Stats{};
  r.length_hist = Histogram(0.0, qo.length_max, qo.length_bins);
  // Each node's tangent frame and its metric restricted to it, once.
  struct Tangent {
    Vec3 e1, e2;
    Mat2 M;
  };
  std::vector<Tangent> tangent(n_nodes);
  for (std::size_t l = 0; l < n_nodes; ++l) {
    if (part != nullptr && !counted(static_cast<int>(l)) && !part->edge_either)
      continue;  // no edge of its counted
    const auto [e1, e2] = frame(normal[l]);
    tangent[l] = {e1, e2,
                  metric::surface_metric(
                      metric::from_voigt(m.node_metric[static_cast<std::size_t>(ids.global[l])]), e1, e2)};
  }
  auto end_length = [&](int l, const Vec3& d) {
    const Tangent& t = tangent[static_cast<std::size_t>(l)];
    return metric::length(Vec2(d.dot(t.e1), d.dot(t.e2)), t.M);
  };
  for (const EdgeUse& e : edge_uses) {
    if (part != nullptr &&
        (part->edge_either ? !counted(e.a) && !counted(e.b) : !counted(e.a) || !counted(e.b)))
      continue;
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
