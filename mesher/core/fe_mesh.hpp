#pragma once
// A plain finite-element mesh with nodal fields: what solution readers produce, what the
// error estimator consumes and what field transfer interpolates between. No adjacency.
#include <cstdint>
#include <string>
#include <vector>

#include "mesher/core/types.hpp"

namespace aniquad {

enum class CellType : std::uint8_t { Triangle = 3, Quad = 4 };

struct FeMesh {
  std::vector<Vec3> nodes;                    ///< coordinates (z = 0 for planar meshes)
  std::vector<std::int64_t> cell_nodes;       ///< connectivity, concatenated, CCW
  std::vector<std::int64_t> cell_offsets{0};  ///< cell i is [offsets[i], offsets[i+1])
  std::vector<int> cell_tags;                 ///< optional, per cell (patch tag); empty if none

  [[nodiscard]] std::size_t n_nodes() const { return nodes.size(); }
  [[nodiscard]] std::size_t n_cells() const { return cell_offsets.size() - 1; }
  [[nodiscard]] int cell_size(std::size_t c) const {
    return static_cast<int>(cell_offsets[c + 1] - cell_offsets[c]);
  }
  void add_cell(std::initializer_list<std::int64_t> ids) {
    cell_nodes.insert(cell_nodes.end(), ids);
    cell_offsets.push_back(static_cast<std::int64_t>(cell_nodes.size()));
  }
};

/// A nodal field: n_nodes × n_components values, node-major.
struct NodalField {
  std::string name;
  int n_components = 1;
  std::vector<double> values;
  [[nodiscard]] double at(std::size_t node, int comp = 0) const {
    return values[node * static_cast<std::size_t>(n_components) + static_cast<std::size_t>(comp)];
  }
};

}  // namespace aniquad
