#pragma once
// Prior FE solutions from any supported file: XDMF/HDF5 (aniquad, meshio, dolfinx layouts)
// through io/, Gmsh .msh NodeData through the Gmsh adapter.
#include <string>
#include <vector>

#include "mesher/core/fe_mesh.hpp"

namespace aniquad {

struct PriorSolution {
  std::string path;
  FeMesh mesh;
  std::vector<NodalField> fields;
  /// The field called `name`; throws std::invalid_argument naming the file and listing the
  /// fields it has.
  [[nodiscard]] const NodalField& field(const std::string& name) const;
};

/// Reads a prior solution by extension: .msh (Gmsh), .xdmf / .h5 (io::read_solution).
/// Throws IoError / GmshError / std::invalid_argument naming the file.
[[nodiscard]] PriorSolution read_prior_solution(const std::string& path);

}  // namespace aniquad
