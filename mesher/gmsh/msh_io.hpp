#pragma once
// Gmsh .msh files through Gmsh's own API: the output mesh out, a prior solution in.
#include <string>
#include <vector>

#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/output_mesh.hpp"

namespace aniquad {

/// Writes `m` as an ASCII msh 4.1 file: one discrete surface entity per patch tag (quads
/// type 3, triangles type 2), one discrete curve entity per curve tag (boundary edges,
/// type 1); node tags are node_offset + index + 1. Each node field becomes a NodeData view
/// named after it; a non-empty node_metric becomes the 9-component NodeData "metric".
/// Writes `path`.tmp.msh and renames it onto `path` (Gmsh picks the format from the
/// extension, so the temporary keeps ".msh"); on failure no file is left behind.
/// Throws GmshError naming the file: inconsistent arrays, Gmsh failure, rename failure.
/// Needs a live GmshSession (it uses and removes a scratch model). Not thread-safe.
void write_msh(const OutputMesh& m, const std::string& path);

/// Checks what Gmsh 4.8's reader trusts, before it reads `path`: section counts against the
/// file's size, node tags within $Nodes' range, every element's and $NodeData entry's node a
/// node of the file (msh 4, ASCII and binary; msh 2 only its counts). Throws GmshError
/// "<path>: … (a corrupt file)". read_msh_solution calls it.
void check_msh_file(const std::string& path);

struct MshSolution {
  FeMesh mesh;                         ///< nodes in ascending tag order; triangles and quads
  std::vector<NodalField> fields;      ///< the NodeData views (first time step), in view order
  std::vector<std::size_t> node_tags;  ///< Gmsh tag of each node
  std::vector<ModelName> names;        ///< its entity names and physical groups (gmsh_detail::read_names)
};

/// Reads the surface mesh (triangles and quads, cell_tags = entity tag) and the NodeData
/// views of a .msh file. Throws GmshError naming the file: missing file, no nodes or no
/// surface element, a field whose size differs from the node count, a NaN or infinite value.
/// Needs a live GmshSession. Not thread-safe.
[[nodiscard]] MshSolution read_msh_solution(const std::string& path);

}  // namespace aniquad
