#pragma once
// Adjacency and tangent frames of an FeMesh, built once and shared by the recovery, metric and
// gradation steps. Works on planar meshes (z = 0) and on surface meshes embedded in 3D.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::adapt {

/// An orthonormal frame at a node: t1, t2 span the tangent plane, n is the unit normal.
struct Frame {
  Vec3 t1, t2, n;
  /// The 3×2 matrix [t1 t2] mapping tangent coordinates to global vectors.
  [[nodiscard]] Eigen::Matrix<double, 3, 2> T() const {
    Eigen::Matrix<double, 3, 2> m;
    m << t1, t2;
    return m;
  }
};

struct MeshGraph {
  std::vector<std::vector<int>> node2cells;  ///< cells around each node, ascending
  std::vector<std::vector<int>> node2nodes;  ///< nodes sharing a cell edge, ascending
  std::vector<std::pair<int, int>> edges;    ///< unique cell edges (a < b), sorted
  std::vector<bool> is_boundary;             ///< node lies on an edge used by one cell only
  std::vector<Vec3> cell_normal;             ///< area vector of each cell (|.| = area)
  std::vector<Vec3> cell_centroid;           ///< mean of the cell's nodes
  std::vector<Frame> frame;                  ///< per node, normal = area-weighted cell normals
};

/// Node k of cell c (no bounds check).
[[nodiscard]] inline int cell_node(const FeMesh& m, std::size_t c, int k) {
  return static_cast<int>(
      m.cell_nodes[static_cast<std::size_t>(m.cell_offsets[c]) + static_cast<std::size_t>(k)]);
}

/// Validates the mesh and builds its graph. Throws AdaptError on a cell that is not a
/// triangle or quad, a node id out of range, a non-finite coordinate (naming the node) or a
/// degenerate cell ("cell 17 is degenerate (area 0)"). O(cells · log).
[[nodiscard]] MeshGraph build_graph(const FeMesh& mesh);

/// Checks that `field` fits `mesh` and that `component` exists and is finite everywhere.
/// Throws AdaptError ("field 'u' has 1021 values, mesh has 1024 nodes", "field 'u' is not
/// finite at node 7 (nan)", "field 'u' has 1 components, asked for component 2").
void check_field(const FeMesh& mesh, const NodalField& field, int component);

/// A frame with normal n (unit): t1 from the global axis least aligned with n (ties: lowest
/// axis), so a planar z = 0 mesh gets t1 = x, t2 = y.
[[nodiscard]] Frame frame_from_normal(const Vec3& n);

/// Nodes within `rings` cell-rings of `node` (the node itself included), ascending.
[[nodiscard]] std::vector<int> node_patch(const FeMesh& mesh, const MeshGraph& g, int node, int rings);
/// Cells touching the node patch of `rings - 1` rings (rings = 1: the cells around the node).
[[nodiscard]] std::vector<int> cell_patch(const FeMesh& mesh, const MeshGraph& g, int node, int rings);

}  // namespace aniquad::adapt
