#pragma once
// Writes the mesh for the solver: one HDF5 file in the schema below plus an XDMF3 sidecar
// that ParaView, meshio and dolfinx read.
//
//   /Mesh/geometry      [N,3]  float64   node coordinates (global numbering)
//   /Mesh/topology      [NQ,4] int64     quads, VTK counter-clockwise order ([NQ,9] with order 2:
//                                        corners, middles of edges 01 12 23 30, centre)
//   /Mesh/patch         [NQ]   int32     CAD surface tag per quad
//   /Mesh/quality       [NQ]   float64   per-quad quality (if given)
//   /Mesh/metric        [N,6]  float64   M3D as xx yy zz xy yz xz (metric::to_voigt; if given)
//   /Background/triangles [NT,3] int64, /Background/patch [NT] int32   (if any triangles)
//   /Mesh/physical      [NQ]   int32     physical surface tag per quad, 0: none (if the model has any)
//   /Boundary/edges     [NE,2] int64 ([NE,3] with order 2: ends, middle), /Boundary/curve [NE] int32
//   /Boundary/physical  [NE]   int32     physical curve tag per edge, 0: none (if the model has any)
//   /Names/dim, tag, physical [K] int32, name [K] fixed-length UTF-8, offsets [K+1] int64,
//         entities [M] int32: the model's entity names and physical groups, members as CSR
//   /Fields/<name>      [N] or [N,nc] float64                          (extra nodal fields)
//   root attributes: the OutputMesh attributes plus aniquad_format, as UTF-8 strings.
//
// The sidecar `<stem>.xdmf` holds the Grid "mesh" (quads, or the triangles when there are no
// quads) with patch/quality as Cell attributes and metric (Tensor6) and fields as Node
// attributes, then the tag grids dolfinx's read_meshtags reads: "patches" (cells by CAD
// surface), "curves" (edges by CAD curve), and "physical_surfaces" / "physical_curves" when the
// model has physical groups. dolfinx reads `<stem>.h5` whatever the DataItems say, so the pair
// always shares its stem. meshio reads only one Grid per file: `<stem>.mesh.xdmf` holds the
// mesh grid alone, and when a file has both quads and triangles the background triangles get
// their own sidecar `<stem>.background.xdmf`.
#include <mpi.h>

#include <functional>
#include <string>

#include "mesher/core/output_mesh.hpp"

namespace aniquad::io {

struct WriteOptions {
  bool write_xdmf = true;  ///< also write the XDMF sidecar(s)
  /// Test hook: called on every rank after each dataset is written, with its path
  /// ("/Mesh/geometry", …). A throw aborts the write like any other failure.
  std::function<void(const std::string& dataset)> after_dataset;
};

/// Writes `local` (this rank's rows, placed by its *_offset members) collectively into one
/// file. Every rank of `comm` must call it. Sizes are summed over the ranks; the row blocks
/// must tile the global arrays. Writes `<path>.tmp` (+ `<xdmf>.tmp`) and renames on success;
/// on any failure removes them and throws IoError on every rank, leaving an existing file
/// untouched. Without MPI_Init (or with one rank) it builds the file in memory (HDF5's core
/// driver) and writes it with every error checked. A disk or a file-size limit (ulimit -f)
/// without room for the file is refused before anything is written.
void write_h5(const OutputMesh& local, const std::string& h5_path, MPI_Comm comm,
              const WriteOptions& opts = {});

/// Serial write of a whole mesh; needs no MPI_Init.
void write_h5(const OutputMesh& mesh, const std::string& h5_path, const WriteOptions& opts = {});

/// The sidecar names for an HDF5 path: "dir/x.h5" -> "dir/x.xdmf" / "dir/x.mesh.xdmf" /
/// "dir/x.background.xdmf".
[[nodiscard]] std::string xdmf_path_for(const std::string& h5_path);
[[nodiscard]] std::string mesh_xdmf_path_for(const std::string& h5_path);
[[nodiscard]] std::string background_xdmf_path_for(const std::string& h5_path);

}  // namespace aniquad::io
