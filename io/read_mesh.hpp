#pragma once
// Readers: our own HDF5 files back into an OutputMesh, and prior FE solutions (XDMF + HDF5
// as written by aniquad, meshio or dolfinx) into a mesh with nodal fields. Every problem
// with a file is one IoError naming the file, the dataset and what is wrong. Serial; no MPI.
#include <string>
#include <vector>

#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/output_mesh.hpp"

namespace aniquad::io {

/// Reads a file written by write_h5 (the schema in io/write_h5.hpp). Offsets come back 0.
/// Checks shapes, node ids, sizes of per-cell and per-node data, and finiteness.
/// Throws IoError.
[[nodiscard]] OutputMesh read_h5_mesh(const std::string& h5_path);

/// A prior finite-element solution: a triangle/quad mesh and its point data.
struct Solution {
  FeMesh mesh;
  std::vector<NodalField> fields;  ///< in file order; the last time step when there are several
};

/// Reads `path`: an `.xdmf` (parsed with pugixml; HDF and inline XML DataItems; Grid
/// "mesh" or the first Uniform grid with topology; Topology Triangle, Quadrilateral or Mixed of
/// those; Node attributes on that grid or on grids that share its nodes, e.g. dolfinx's
/// temporal collections), or an aniquad `.h5` (its /Fields). Cell patch tags fill
/// mesh.cell_tags when present. Throws IoError.
[[nodiscard]] Solution read_solution(const std::string& path);

}  // namespace aniquad::io
