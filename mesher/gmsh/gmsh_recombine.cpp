#include "mesher/gmsh/gmsh_recombine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "mesher/core/stopwatch.hpp"
#include "mesher/gmsh/detail.hpp"

namespace aniquad {
namespace {
using gmsh_detail::guarded;

/// Directed edges used by one triangle only: the boundary, as (from, to) pairs.
std::vector<std::pair<int, int>> boundary_edges(const std::vector<std::array<int, 3>>& tris) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : tris)
    for (int j = 0; j < 3; ++j) {
      const int a = t[static_cast<std::size_t>(j)], b = t[static_cast<std::size_t>((j + 1) % 3)];
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::pair<int, int>> out;
  for (const auto& t : tris)
    for (int j = 0; j < 3; ++j) {
      const int a = t[static_cast<std::size_t>(j)], b = t[static_cast<std::size_t>((j + 1) % 3)];
      if (count[{std::min(a, b), std::max(a, b)}] == 1) out.emplace_back(a, b);
    }
  return out;
}

void build(const std::vector<Vec2>& pts, const std::vector<std::array<int, 3>>& tris) {
  const auto bnd = boundary_edges(tris);
  std::vector<bool> on_boundary(pts.size(), false);
  for (const auto& [a, b] : bnd)
    on_boundary[static_cast<std::size_t>(a)] = on_boundary[static_cast<std::size_t>(b)] = true;
  gmsh::model::addDiscreteEntity(1, 1);
  gmsh::model::addDiscreteEntity(2, 1, {1});
  std::vector<std::size_t> tags_c, tags_s;
  std::vector<double> xyz_c, xyz_s;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    auto& tags = on_boundary[i] ? tags_c : tags_s;
    auto& xyz = on_boundary[i] ? xyz_c : xyz_s;
    tags.push_back(i + 1);
    xyz.insert(xyz.end(), {pts[i].x(), pts[i].y(), 0.0});
  }
  gmsh::model::mesh::addNodes(1, 1, tags_c, xyz_c);
  gmsh::model::mesh::addNodes(2, 1, tags_s, xyz_s);
  std::vector<std::size_t> lines;
  for (const auto& [a, b] : bnd)
    lines.insert(lines.end(), {static_cast<std::size_t>(a) + 1, static_cast<std::size_t>(b) + 1});
  std::vector<std::size_t> line_tags(bnd.size()), tri_tags(tris.size()), tri_nodes;
  for (std::size_t e = 0; e < bnd.size(); ++e) line_tags[e] = tris.size() + e + 1;
  for (std::size_t e = 0; e < tris.size(); ++e) {
    tri_tags[e] = e + 1;
    for (int v : tris[e]) tri_nodes.push_back(static_cast<std::size_t>(v) + 1);
  }
  gmsh::model::mesh::addElementsByType(1, 1, line_tags, lines);
  gmsh::model::mesh::addElementsByType(1, 2, tri_tags, tri_nodes);
}

/// Signed area (shoelace) of a cell of p.
template <std::size_t N>
double signed_area(const std::array<int, N>& c, const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t j = 0; j < N; ++j) {
    const Vec2& u = p[static_cast<std::size_t>(c[j])];
    const Vec2& v = p[static_cast<std::size_t>(c[(j + 1) % N])];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return a;
}

template <std::size_t N>
std::vector<std::array<int, N>> read_cells(int type, const std::unordered_map<std::size_t, int>& tag2index) {
  std::vector<std::size_t> elems, nodes;
  gmsh::model::mesh::getElementsByType(type, elems, nodes, -1);
  std::vector<std::array<int, N>> out(elems.size());
  for (std::size_t e = 0; e < elems.size(); ++e)
    for (std::size_t j = 0; j < N; ++j) out[e][j] = tag2index.at(nodes[N * e + j]);
  return out;
}

/// Gmsh keeps the input's orientation; should the whole result come back clockwise, it is
/// turned over as a whole. Never cell by cell: a cell Gmsh inverted stays inverted, so that
/// it is counted as such (turning it alone would make its edges clash with its neighbours').
void orient_counter_clockwise(std::vector<std::array<int, 4>>& quads, std::vector<std::array<int, 3>>& tris,
                              const std::vector<Vec2>& p) {
  long positive = 0, negative = 0;
  for (const auto& q : quads) (signed_area(q, p) >= 0.0 ? positive : negative) += 1;
  for (const auto& t : tris) (signed_area(t, p) >= 0.0 ? positive : negative) += 1;
  if (negative <= positive) return;
  for (auto& q : quads) std::reverse(q.begin() + 1, q.end());
  for (auto& t : tris) std::reverse(t.begin() + 1, t.end());
}

}  // namespace

GmshRecombineResult gmsh_recombine(const std::vector<Vec2>& pts, const std::vector<std::array<int, 3>>& tris,
                                   int algorithm, int topology_passes) {
  if (algorithm < 0 || algorithm > 3)
    throw std::invalid_argument("gmsh_recombine: algorithm " + std::to_string(algorithm) +
                                " is not 0, 1, 2 or 3");
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int v : tris[t])
      if (v < 0 || static_cast<std::size_t>(v) >= pts.size())
        throw std::invalid_argument("gmsh_recombine: triangle " + std::to_string(t) + " uses point " +
                                    std::to_string(v) + " of " + std::to_string(pts.size()));
  gmsh_detail::ScratchModel scratch("recombine");
  gmsh_detail::ScopedOption algo("Mesh.RecombinationAlgorithm", algorithm);
  gmsh_detail::ScopedOption subdivision("Mesh.SubdivisionAlgorithm", algorithm >= 2 ? 1 : 0);
  gmsh_detail::ScopedOption renumber("Mesh.Renumber", 0);  // keep node tag = input index + 1
  // The subdivision places new nodes on the geometry unless linear, and a discrete surface
  // has no parametrisation to place them with.
  gmsh_detail::ScopedOption linear("Mesh.SecondOrderLinear", 1);
  std::optional<gmsh_detail::ScopedOption> topology;
  if (topology_passes >= 0) topology.emplace("Mesh.RecombineOptimizeTopology", topology_passes);
  GmshRecombineResult out;
  out.algorithm = algorithm;
  guarded("gmsh_recombine (algorithm " + std::to_string(algorithm) + ")", [&] {
    build(pts, tris);
    const auto t0 = std::chrono::steady_clock::now();
    gmsh::model::mesh::recombine();
    if (algorithm >= 2) gmsh::model::mesh::refine();
    out.seconds = seconds_since(t0);
    std::vector<std::size_t> tags;
    std::vector<double> xyz, par;
    gmsh::model::mesh::getNodes(tags, xyz, par, -1, -1, false, false);
    // Point i is node tag i + 1, so input indices stay valid even where Gmsh's topological
    // clean-up removed a node (that point is then simply unused).
    std::size_t max_tag = pts.size();
    for (std::size_t t : tags) max_tag = std::max(max_tag, t);
    out.points.assign(max_tag, Vec2(std::nan(""), std::nan("")));
    std::copy(pts.begin(), pts.end(), out.points.begin());
    std::unordered_map<std::size_t, int> tag2index;
    for (std::size_t k = 0; k < tags.size(); ++k) {
      tag2index.emplace(tags[k], static_cast<int>(tags[k] - 1));
      out.points[tags[k] - 1] = Vec2(xyz[3 * k], xyz[3 * k + 1]);
    }
    out.quads = read_cells<4>(3, tag2index);
    out.triangles = read_cells<3>(2, tag2index);
    orient_counter_clockwise(out.quads, out.triangles, out.points);
  });
  return out;
}

}  // namespace aniquad
