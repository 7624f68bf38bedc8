#pragma once
// Helpers of the SMT tests: signatures to compare meshes and boundaries exactly.
#include <algorithm>
#include <array>
#include <vector>

#include "mesher/core/mesh.hpp"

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

}  // namespace aniquad::test
