#pragma once
// Readers: our own HDF5 files back into an OutputMesh, and prior FE solutions (XDMF + HDF5
// as written by aniquad, meshio or dolfinx) into a mesh with nodal fields. Every problem
// with a file is one IoError naming the file, the dataset and what is wrong. Serial; no MPI.
#include <functional>
#include <string>
#include <vector>

#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/output_mesh.hpp"

namespace aniquad::io {

/// Reads a file written by write_h5 (the schema in io/write_h5.hpp). Offsets come back 0.
/// Checks shapes, node ids, sizes of per-cell and per-node data, and finiteness.
/// Throws IoError.
struct ReadOptions {
  /// Also the root's string attributes into attributes, and /Names into names. They are variable-length
  /// strings, and HDF5 1.10 reads those unsafely from a damaged file (an overlapping memcpy in H5HG_read, or
  /// an endless loop, found by the fuzz pass): readers that need only the mesh skip them.
  bool provenance = true;
  /// Under the time limit of set_read_time_limit; off for a file this process just wrote.
  bool watched = true;
};
[[nodiscard]] OutputMesh read_h5_mesh(const std::string& h5_path, const ReadOptions& opts = {});

/// A prior finite-element solution: a triangle/quad mesh and its point data.
struct Solution {
  FeMesh mesh;
  std::vector<NodalField> fields;  ///< in file order; the last time step when there are several
};

/// Reads `path`: an `.xdmf` (parsed with pugixml; HDF and inline XML DataItems; Grid
/// "mesh" or the first Uniform grid with topology; Topology Triangle, Quadrilateral, Mixed of
/// those, or Quadrilateral_9 (each quad as the four bilinear quads of its nine nodes, as from an
/// aniquad `.h5` written with --order 2); Node attributes on that grid or on grids that share its nodes, e.g.
/// dolfinx's temporal collections), or an aniquad `.h5` (its /Fields). Cell patch tags fill mesh.cell_tags
/// when present. Throws IoError.
[[nodiscard]] Solution read_solution(const std::string& path);

/// A damaged HDF5 file can make the HDF5 library loop forever (1.10.8 loops on a corrupt
/// global heap behind a string attribute; h5dump does too). With a handler set, a read by
/// read_h5_mesh or read_solution that takes longer than `base_seconds` plus one second per
/// 20 MB of the file calls on_timeout("<file>: …") from a watchdog thread; the handler must
/// end the process (the reading thread cannot be stopped). Off by default; the command line
/// sets it.
void set_read_time_limit(double base_seconds, std::function<void(const std::string&)> on_timeout);

}  // namespace aniquad::io
