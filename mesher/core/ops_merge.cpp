// Merging (Fig. 7d): the triangles enclosed by the loop n0→n1→n2→n3→n0 become one quad.
//
//   n3-------n2        n3-------n2
//   | \   .  /|        |         |
//   |  \ . /  |  ==>   |         |      enclosed interior nodes are deleted
//   |   \ /   |        |         |
//   n0-------n1        n0-------n1
#include <algorithm>
#include <string>
#include <vector>

#include "mesher/core/ops.hpp"
#include "mesher/core/ops_util.hpp"

namespace aniquad {
namespace {

struct Region {
  OpStatus status = OpStatus::Ok;
  std::vector<FaceH> faces;  ///< sorted by id
};

/// Flood-fills, from the left of the loop's half-edges, the faces reachable without crossing
/// the loop; refuses quads, the patch boundary and regions that are not disks.
Region enclosed(const Mesh& m, const std::array<NodeH, 4>& loop) {
  Region r;
  std::array<HalfedgeH, 4> lh{};
  for (int i = 0; i < 4; ++i) {
    if (!ops_util::node_ok(m, loop[i])) return {OpStatus::Deleted, {}};
    for (int j = 0; j < i; ++j)
      if (loop[i] == loop[j]) return {OpStatus::NotFound, {}};
  }
  for (int i = 0; i < 4; ++i) {
    lh[i] = m.find_halfedge(loop[i], loop[(i + 1) % 4]);
    if (!lh[i].is_valid()) return {OpStatus::NotFound, {}};
  }
  auto is_loop = [&](HalfedgeH h) { return std::find(lh.begin(), lh.end(), h) != lh.end(); };
  std::vector<FaceH> stack;
  auto visit = [&](FaceH f) {
    if (std::find(r.faces.begin(), r.faces.end(), f) != r.faces.end()) return;
    r.faces.push_back(f);
    stack.push_back(f);
  };
  for (HalfedgeH h : lh) {
    if (m.is_boundary(h)) return {OpStatus::NotSimple, {}};
    visit(m.face(h));
  }
  while (!stack.empty()) {
    const FaceH f = stack.back();
    stack.pop_back();
    if (!m.is_triangle(f)) return {OpStatus::NotSimple, {}};
    HalfedgeH g = m.halfedge(f);
    for (int i = 0; i < 3; ++i, g = m.next(g)) {
      if (is_loop(g)) continue;
      const HalfedgeH o = Mesh::opposite(g);
      if (m.is_boundary(o) || is_loop(o)) return {OpStatus::NotSimple, {}};
      visit(m.face(o));
    }
  }
  std::sort(r.faces.begin(), r.faces.end());
  return r;
}

/// The enclosed nodes must be movable (surface) nodes, and the region a disk: V − E + F = 1.
OpStatus check_region(const Mesh& m, const std::array<NodeH, 4>& loop, const std::vector<FaceH>& faces) {
  std::vector<NodeH> nodes;
  std::vector<int> edges;
  for (FaceH f : faces) {
    HalfedgeH g = m.halfedge(f);
    for (int i = 0; i < 3; ++i, g = m.next(g)) {
      nodes.push_back(m.from_node(g));
      edges.push_back(Mesh::edge(g).idx);
    }
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (NodeH n : nodes) {
    if (std::find(loop.begin(), loop.end(), n) != loop.end()) continue;
    if (ops_util::is_fixed(m, n)) return OpStatus::BoundaryNode;
  }
  const long euler =
      static_cast<long>(nodes.size()) - static_cast<long>(edges.size()) + static_cast<long>(faces.size());
  return euler == 1 ? OpStatus::Ok : OpStatus::NotSimple;
}

}  // namespace

OpStatus check_merge_quad(const Mesh& m, const std::array<NodeH, 4>& loop) {
  const Region r = enclosed(m, loop);
  if (r.status != OpStatus::Ok) return r.status;
  if (const OpStatus s = check_region(m, loop, r.faces); s != OpStatus::Ok) return s;
  if (!ops_util::quad_simple(m.uv(loop[0]), m.uv(loop[1]), m.uv(loop[2]), m.uv(loop[3])))
    return OpStatus::WouldInvert;
  return OpStatus::Ok;
}

FaceH apply_merge_quad(Mesh& m, const std::array<NodeH, 4>& loop) {
  if (const OpStatus s = check_merge_quad(m, loop); s != OpStatus::Ok)
    ops_util::refuse("apply_merge_quad",
                     "loop " + std::to_string(loop[0].idx) + "-" + std::to_string(loop[1].idx) + "-" +
                         std::to_string(loop[2].idx) + "-" + std::to_string(loop[3].idx),
                     s);
  const Region r = enclosed(m, loop);
  const std::vector<std::vector<NodeH>> nf{{loop[0], loop[1], loop[2], loop[3]}};
  const FaceH f = m.replace_faces(r.faces, nf).front();
  ops_util::paranoid_check(m, "apply_merge_quad");
  return f;
}

}  // namespace aniquad
