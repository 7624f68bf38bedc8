#pragma once
// Helpers of the SMT tests: signatures to compare meshes and boundaries exactly.
#include <algorithm>
#include <array>
#include <vector>

#include "mesher/core/mesh.hpp"
#include "mesher/smt/local_ops.hpp"

namespace aniquad::test {

/// Boundary edges as sorted (uv, uv) pairs: equal iff the boundary nodes kept their positions
/// and the boundary edges are the same.
inline std::vector<std::array<double, 4>> boundary_signature(const Mesh& m) {
  std::vector<std::array<double, 4>> out;
  for (int i = 0; i < m.n_halfedges_allocated(); ++i) {
    const HalfedgeH h(i);
    if (m.is_deleted(h) || !m.is_boundary(h)) continue;
    const Vec2 a = m.uv(m.from_node(h)), b = m.uv(m.to_node(h));
    out.push_back({a.x(), a.y(), b.x(), b.y()});
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// A planar mesh of the given faces (indices into p), every node in the metric M, classified on
/// a curve (boundary) except the `interior` ones.
inline Mesh mesh_from(const std::vector<Vec2>& p, const std::vector<std::vector<int>>& f,
                      const std::vector<int>& interior, const Mat2& M = Mat2::Identity()) {
  std::vector<NodeData> nd(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    nd[i].uv = p[i];
    nd[i].xyz = Vec3(p[i].x(), p[i].y(), 0);
    nd[i].M = M;
    nd[i].cls = Classification{NodeKind::Curve, 1, 0.0};
  }
  for (int i : interior) nd[static_cast<std::size_t>(i)].cls = Classification{NodeKind::Surface, 1, 0.0};
  return Mesh::from_index_faces(nd, f);
}

/// The SMT context of a test: default options (changeable before the first operation), counts
/// to read back.
struct SmtRun {
  explicit SmtRun(Mesh& m) : c{m, &opt, nullptr, cnt, {}, {}, {}, 0.5, {}} {}
  SmtOptions opt;
  SmtCounts cnt;
  smt::Ctx c;
};

/// Every live face's node positions, in face order: equal iff two runs built the same mesh.
inline std::vector<double> mesh_signature(const Mesh& m) {
  std::vector<double> s;
  m.for_each_face([&](FaceH f) {
    const auto ns = m.face_nodes(f);
    for (int k = 0; k < m.face_size(f); ++k) s.insert(s.end(), {m.uv(ns[k]).x(), m.uv(ns[k]).y()});
    s.push_back(-1.0);
  });
  return s;
}

/// A 3×3 grid of quads of unit metric size (M = diag(1/h², 1/(4h)²)) whose 4 inner nodes are
/// free (the rest on a curve); node `moved` starts displaced by d.
inline Mesh metric_grid(double h, const Vec2& d, int moved) {
  const Mat2 M = (Mat2() << 1.0 / (h * h), 0.0, 0.0, 1.0 / (16.0 * h * h)).finished();
  std::vector<NodeData> nd;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      NodeData n;
      n.uv = Vec2(i * h, j * 4.0 * h);
      n.M = M;
      const bool inner = i > 0 && i < 3 && j > 0 && j < 3;
      n.cls = inner ? Classification{} : Classification{NodeKind::Curve, 1, 0.0};
      nd.push_back(n);
    }
  nd[static_cast<std::size_t>(moved)].uv += d;
  std::vector<std::vector<int>> f;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) f.push_back({j * 4 + i, j * 4 + i + 1, (j + 1) * 4 + i + 1, (j + 1) * 4 + i});
  return Mesh::from_index_faces(nd, f);
}

}  // namespace aniquad::test
