// Merging (Fig. 7d): the triangles enclosed by the loop n0→n1→n2→n3→n0 become one quad.
//
//   n3-------n2        n3-------n2
//   | \   .  /|        |         |
//   |  \ . /  |  ==>   |         |      enclosed interior nodes are deleted
//   |   \ /   |        |         |
//   n0-------n1        n0-------n1
#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "mesher/core/convex.hpp"
#include "mesher/core/ops.hpp"
#include "mesher/core/ops_util.hpp"

namespace aniquad {

OpStatus check_merge_quad(const Mesh& m, const std::array<NodeH, 4>& loop, int max_triangles,
                          std::vector<FaceH>* region) {
  std::array<HalfedgeH, 4> lh{};
  std::array<Vec2, 4> p{};
  for (int i = 0; i < 4; ++i) {
    if (!ops_util::node_ok(m, loop[static_cast<std::size_t>(i)])) return OpStatus::Deleted;
    for (int j = 0; j < i; ++j)
      if (loop[static_cast<std::size_t>(i)] == loop[static_cast<std::size_t>(j)]) return OpStatus::NotFound;
  }
  for (std::size_t i = 0; i < 4; ++i) {
    lh[i] = m.find_halfedge(loop[i], loop[(i + 1) % 4]);
    if (!lh[i].is_valid()) return OpStatus::NotFound;
    p[i] = m.uv(loop[i]);
  }
  if (!is_convex(p.data(), 4)) return OpStatus::WouldInvert;
  // Flood-fill from the face left of n0→n1 without crossing the loop: triangles only, inside
  // the patch, every loop half-edge's face reached.
  thread_local std::vector<FaceH> local;
  std::vector<FaceH>& fs = region != nullptr ? *region : local;
  fs.clear();
  const FaceH f0 = m.face(lh[0]);
  if (!f0.is_valid()) return OpStatus::NotSimple;
  if (!m.is_triangle(f0)) return OpStatus::NotTriangles;
  fs.push_back(f0);
  for (std::size_t i = 0; i < fs.size(); ++i) {
    HalfedgeH h = m.halfedge(fs[i]);
    for (int k = 0; k < 3; ++k, h = m.next(h)) {
      if (std::find(lh.begin(), lh.end(), h) != lh.end()) continue;
      const FaceH g = m.face(Mesh::opposite(h));
      if (!g.is_valid()) return OpStatus::NotSimple;
      if (!m.is_triangle(g)) return OpStatus::NotTriangles;
      if (std::find(fs.begin(), fs.end(), g) == fs.end()) {
        if (static_cast<int>(fs.size()) >= max_triangles) return OpStatus::TooLarge;
        fs.push_back(g);
      }
    }
  }
  for (const HalfedgeH h : lh)
    if (std::find(fs.begin(), fs.end(), m.face(h)) == fs.end()) return OpStatus::NotSimple;
  // Enclosed nodes are deleted: they must be plain surface nodes.
  for (const FaceH f : fs) {
    const auto ns = m.face_nodes(f);
    for (int k = 0; k < 3; ++k)
      if (std::find(loop.begin(), loop.end(), ns[static_cast<std::size_t>(k)]) == loop.end() &&
          ops_util::is_fixed(m, ns[static_cast<std::size_t>(k)]))
        return OpStatus::BoundaryNode;
  }
  return OpStatus::Ok;
}

FaceH apply_merge_quad(Mesh& m, const std::array<NodeH, 4>& loop) {
  std::vector<FaceH>& region = ops_util::scratch().region;
  if (const OpStatus s = check_merge_quad(m, loop, std::numeric_limits<int>::max(), &region);
      s != OpStatus::Ok)
    ops_util::refuse("apply_merge_quad",
                     "loop " + std::to_string(loop[0].idx) + "-" + std::to_string(loop[1].idx) + "-" +
                         std::to_string(loop[2].idx) + "-" + std::to_string(loop[3].idx),
                     s);
  const FaceH f =
      m.replace_faces(region, ops_util::new_faces({{loop[0], loop[1], loop[2], loop[3]}})).front();
  ops_util::paranoid_check(m, "apply_merge_quad");
  return f;
}

}  // namespace aniquad
