#pragma once
// The quality of a curved patch of a mesh file when its geometry is not at hand: each face is
// measured in its own tangent plane, each edge in the tangent planes of its two end nodes.
#include <cstdint>
#include <vector>

#include "mesher/core/output_mesh.hpp"
#include "mesher/core/quality.hpp"

namespace aniquad {

/// The measures of measure_quality() for the faces of one patch (global node ids into m, the
/// file's orientation), without a (u,v) chart:
///   - node normal: the normalised sum of the vector areas of the faces around the node;
///   - face measures (angles, scaled Jacobian, inversion, triangle aspect): in the plane
///     through the face's centroid normal to its vector area when that faces the way the mean
///     of its node normals does (every corner then has the sign it has in the surface check,
///     which measures it against the face's own normal too), else normal to that mean (a face
///     turned over against its neighbours shows as inverted there), with each node's metric
///     the restriction of its stored M3D to that plane;
///   - edge length: the mean of the lengths of the chord projected on the two end nodes'
///     tangent planes in their restricted metrics (metric::length's rule);
///   - nodes, interior nodes and valences from the connectivity.
/// To first order in h·curvature these are the (u,v) measures of `aniquad mesh`; a periodic
/// patch is not cut at a seam here, so its seam nodes count once and as interior.
/// Precondition: m.node_metric holds every node's metric.
/// With keep_face_values, the report's per-face vectors are filled in the order of `faces`.
/// A part of the patch measured alone (the two sides of a patch stitched from sub-patches):
/// the faces k with face[k] set (node normals still from every face given), the nodes with
/// node[global id] set, and the edges with both ends among them (edge_either: one end).
struct TangentPart {
  std::vector<char> face;  ///< per face of `faces`
  std::vector<char> node;  ///< per node of the file
  bool edge_either = false;
};

/// With `part`, the measures of that part only: counts, sums and per-face values of the faces,
/// nodes and edges in it (the per-face values in the order of `faces`).
[[nodiscard]] QualityReport tangent_plane_quality(const OutputMesh& m,
                                                  const std::vector<std::vector<std::int64_t>>& faces,
                                                  bool keep_face_values = false,
                                                  const TangentPart* part = nullptr);

}  // namespace aniquad
