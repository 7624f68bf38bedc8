#pragma once
// Prior FE solutions from any supported file: XDMF/HDF5 (aniquad, meshio, dolfinx layouts)
// through io/, Gmsh .msh NodeData through the Gmsh adapter.
#include <string>
#include <vector>

#include "fe_bridge/api/api.hpp"
#include "mesher/core/fe_mesh.hpp"

namespace aniquad {

struct PriorSolution {
  std::string path;
  FeMesh mesh;
  std::vector<NodalField> fields;
  std::vector<ModelName> names;  ///< a .msh's entity names and physical groups (else empty)
  /// The field called `name`; throws std::invalid_argument naming the file and listing the
  /// fields it has.
  [[nodiscard]] const NodalField& field(const std::string& name) const;
};

/// The metric of `spec` (Kind::FromSolution) from the prior's fields spec.fields (their
/// metrics intersected, metric_from_solution): the one place the fields are chosen. Throws
/// std::invalid_argument naming the file when no field is given or one is missing.
[[nodiscard]] MetricFieldPtr metric_from_prior(const PriorSolution& prior, const MetricSpec& spec,
                                               std::vector<std::string>* warnings = nullptr);

/// Reads a prior solution by extension: .msh (Gmsh), .xdmf / .h5 (io::read_solution).
/// Throws IoError / GmshError / std::invalid_argument naming the file.
[[nodiscard]] PriorSolution read_prior_solution(const std::string& path);

}  // namespace aniquad
