#pragma once
// Converting a given triangulation (a user's own background mesh, or Gmsh's) into quads.
#include "fe_bridge/api/api.hpp"
#include "fe_bridge/chart/cad_chart.hpp"
#include "mesher/core/fe_mesh.hpp"

namespace aniquad {

struct ConvertOptions {
  SmtOptions smt;
  /// The geometry the triangles were made on (its surface tags = the cell tags), or null:
  /// then every patch must be planar.
  const CadModel* model = nullptr;
  UvRecoveryOptions uv;                          ///< how nodes find their (u,v) on the model's surfaces
  std::string input_name = "the triangulation";  ///< how errors about the input name it (its file)
};

struct ConvertResult {
  OutputMesh mesh;  ///< boundary nodes first (input order), then each patch's surface nodes
  MeshReport report;
};

/// Converts the triangles of `in`, patch by patch (cell_tags; one patch when empty), with the
/// SMT in the metric `metric`: in each patch's CAD (u,v) when opt.model is given (nodes
/// recovered on the surface, periodic seams cut, see chart_on_cad), else in its best-fit
/// plane. Every patch must have an even boundary; nodes on patch boundaries (seams included)
/// are kept and shared between patches. Boundary edges are listed once, tagged with the first
/// patch they bound. The pipeline's stages (pipeline.hpp) on one rank, stage 1 the charts:
/// `progress` gets the "chart" stage (start, one event per patch, done), then the "quads"
/// stage with a "quads" and a "post" event per patch, as the mesh command's. Throws
/// std::invalid_argument naming the patch for a curved patch without a model (with its
/// deviation from a plane), a patch tag the model lacks, a node off its surface, a folded
/// face, an odd boundary, a non-manifold patch, or two distinct nodes at the same point (a
/// triangulation stored twice on top of itself, or patches that do not share their boundary
/// nodes: overlapping quads no check on one patch sees), "<opt.input_name>: nodes A and B …".
[[nodiscard]] ConvertResult convert_triangles(const FeMesh& in, const MetricField& metric,
                                              const ConvertOptions& opt = {},
                                              const ProgressFn& progress = {});

}  // namespace aniquad
