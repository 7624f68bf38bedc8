#pragma once
// Converting a given triangulation (a user's own background mesh, or Gmsh's) into quads.
#include <functional>
#include <string_view>

#include "fe_bridge/api.hpp"
#include "mesher/core/fe_mesh.hpp"

namespace aniquad {

struct ConvertResult {
  OutputMesh mesh;  ///< boundary nodes first (input order), then each patch's surface nodes
  MeshReport report;
};

/// Converts the triangles of `in`, patch by patch (cell_tags; one patch when empty), with the
/// SMT in the metric `metric`. Every patch must be planar and have an even boundary; nodes on
/// patch boundaries are kept (and shared between patches). Boundary edges are listed once,
/// tagged with the first patch they bound. Throws std::invalid_argument naming the patch for a
/// curved patch, an odd boundary or a non-manifold patch.
[[nodiscard]] ConvertResult convert_triangles(const FeMesh& in, const MetricField& metric,
                                              const SmtOptions& opt = {},
                                              const std::function<void(std::string_view)>& progress = {});

}  // namespace aniquad
