#pragma once
// The mesh handed to the solver, as plain arrays in global numbering: what io/ writes
// (HDF5 + XDMF, .msh) and what the readers give back. Under MPI a rank holds the rows it
// owns; `node_offset` / `quad_offset` / … give their place in the global arrays.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/model_names.hpp"
#include "mesher/core/types.hpp"

namespace aniquad {

struct OutputMesh {
  std::vector<Vec3> nodes;                         ///< [N,3] coordinates
  std::vector<std::array<double, 6>> node_metric;  ///< [N,6] M3D as metric::to_voigt, or empty
  std::vector<std::array<std::int64_t, 4>> quads;  ///< [NQ,4] CCW seen from the outward side
  std::vector<int> quad_patch;                     ///< [NQ] surface tag
  /// Order 2 only ([NQ] or empty): per quad the middles of its edges 01 12 23 30 and its
  /// centre, so corners + these are a 9-node quad in VTK / Gmsh order.
  std::vector<std::array<std::int64_t, 5>> quad_high;
  std::vector<double>
      quad_quality;  ///< [NQ] scaled Jacobian in the metric on the surface (tangent planes), or empty
  std::vector<std::array<std::int64_t, 3>> triangles;       ///< [NT,3] (background meshes, partial results)
  std::vector<int> triangle_patch;                          ///< [NT]
  std::vector<std::array<std::int64_t, 2>> boundary_edges;  ///< [NE,2] edges on CAD curves
  std::vector<int> edge_curve;                              ///< [NE] curve tag
  std::vector<std::int64_t> edge_middle;                    ///< order 2 only: [NE] the edge's middle node
  std::vector<NodalField> node_fields;                      ///< extra nodal data (transferred fields)
  std::map<std::string, std::string> attributes;            ///< provenance: version, options, inputs
  std::vector<ModelName> names;  ///< the model's entity names and physical groups (rank 0's are written)

  // Global placement of this rank's rows (all 0 in a serial run).
  std::int64_t node_offset = 0;
  std::int64_t quad_offset = 0;
  std::int64_t triangle_offset = 0;
  std::int64_t edge_offset = 0;
};

}  // namespace aniquad
