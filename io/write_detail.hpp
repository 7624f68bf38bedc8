#pragma once
// Internal to io/: the global layout of a file being written, the checks of a rank's rows
// against it, and the XDMF sidecar writer.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mesher/core/output_mesh.hpp"

namespace aniquad::io::detail {

struct FieldInfo {
  std::string name;
  int n_components = 1;
};

/// What the whole file holds, identical on every rank.
struct Layout {
  std::int64_t n_nodes = 0, n_quads = 0, n_triangles = 0, n_edges = 0;
  bool has_metric = false, has_quality = false;
  bool order2 = false;  ///< 9-node quads (OutputMesh::quad_high)
  std::vector<FieldInfo> fields;
  std::map<std::string, std::string> attributes;
  std::vector<ModelName> names;  ///< rank 0's
  bool has_physical_surfaces = false, has_physical_curves = false;
};

/// Local consistency of one rank's rows against the global layout; "" when fine, else a
/// message "<dataset>: <problem>" (the caller prefixes the file name).
[[nodiscard]] std::string check_rows(const OutputMesh& m, const Layout& g);

/// Whether the row blocks (offset, count) of all ranks tile [0, total); "" when they do.
[[nodiscard]] std::string check_tiling(const std::string& what, const std::vector<std::int64_t>& offset_count,
                                       std::int64_t total);

/// Serialises / parses the field list, attributes and names (for broadcasting rank 0's).
[[nodiscard]] std::string encode(const std::vector<FieldInfo>& f,
                                 const std::map<std::string, std::string>& attrs,
                                 const std::vector<ModelName>& names);
void decode(const std::string& s, std::vector<FieldInfo>& f, std::map<std::string, std::string>& attrs,
            std::vector<ModelName>& names);

/// Which XDMF3 file: the solver's (the mesh grid and its tag grids), the mesh grid alone (for
/// meshio, which reads one grid per file), or the background triangles alone.
enum class XdmfKind { Solver, MeshOnly, Background };

/// Writes the XDMF3 text of `kind` to `path`; `h5_name` is the HDF5 file name the DataItems
/// refer to. Throws IoError.
void write_xdmf(const std::string& path, const std::string& h5_name, const Layout& g, XdmfKind kind,
                const std::string& error_name);

}  // namespace aniquad::io::detail
