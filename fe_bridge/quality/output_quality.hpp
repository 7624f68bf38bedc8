#pragma once
// The quality report of a mesh file (`aniquad quality`): the measures of mesher/core/quality
// in the metric stored at the nodes, patch by patch, in the (u,v) space the mesh was made in.
#include <map>
#include <optional>
#include <span>

#include "mesher/core/cad_model.hpp"
#include "mesher/core/mesh.hpp"
#include "mesher/core/metric_field.hpp"
#include "mesher/core/output_mesh.hpp"
#include "mesher/core/quality.hpp"

namespace aniquad {

/// Quality of every patch of an output mesh (by patch tag) in its stored per-node metric M3D,
/// measured as `aniquad mesh` measures it: in the parametric metric M = Jᵀ M3D J of each
/// node's (u,v). With `model` each patch's (u,v) is recovered on its CAD surface (the patch
/// tags are the model's surface tags; seams cut as in the background stage), except on a patch
/// whose chart collapses a side (a pole, an apex: no (u,v) metric there), which is measured in
/// its tangent planes. Without, a planar patch is measured in its best-fit plane
/// (exact too) and a curved one in its tangent planes (tangent_plane_quality: the same to
/// first order, seams not cut). Throws std::invalid_argument naming the patch: a patch tag
/// the model lacks, a node off its surface; also for a file without a per-node metric.
[[nodiscard]] std::map<int, QualityReport> quality_of_output(const OutputMesh& m,
                                                             const CadModel* model = nullptr);

/// The report `aniquad quality OUT.h5` (no geometry) gives for one patch of the file, from the
/// patch's own mesh before it is written: nodes joined as the file joins them (by node_ids, one
/// per node, where given; else by their CAD classification), each node's metric metric.at(xyz),
/// a planar patch in its best-fit plane, a curved one in its tangent planes. What the mesh
/// command's table prints, so it and the file's report are the same figures. With
/// keep_face_values the report's per-face vectors are filled in mesh.for_each_face order (the
/// file's /Mesh/quality is face_scaled_jacobian of it).
[[nodiscard]] QualityReport patch_quality_on_surface(const Mesh& mesh, int patch, const MetricField& metric,
                                                     std::span<const std::int64_t> node_ids = {},
                                                     bool keep_face_values = false);

/// Whether patch_quality_on_surface measures this mesh in its best-fit plane (a planar patch;
/// also for a mesh without faces), not in its tangent planes.
[[nodiscard]] bool measured_in_a_plane(const Mesh& mesh);

/// Per face of mesh (allocated), 1 when it is on the near side of patch_quality_side: one of
/// its nodes is near (per allocated node) or on a CAD curve or point.
[[nodiscard]] std::vector<char> near_side_faces(const Mesh& mesh, const std::vector<char>& near);

/// One side of patch_quality_on_surface cut in two, for a patch stitched from sub-patches
/// (patch_work.cpp), each side measured where its faces are. `near` (per allocated node of
/// mesh) marks the nodes near the seams; a node on a CAD curve or point counts as near too (a
/// periodic seam joins such nodes of two pieces). The far side: the faces none of whose nodes is
/// near, the nodes not near, the edges between two of them; the near side: the other faces,
/// nodes and edges. When every far node has the same faces in the mesh its side is measured in
/// as in the patch, the two sides' reports combined (combine()) are the patch's, up to the order
/// of the sums; per-face values (keep_face_values) in for_each_face order of the side's faces.
/// nullopt for a planar mesh (a planar patch is measured in its best-fit plane, as a whole).
[[nodiscard]] std::optional<QualityReport> patch_quality_side(const Mesh& mesh, const MetricField& metric,
                                                              const std::vector<char>& near, bool near_side,
                                                              bool keep_face_values);

}  // namespace aniquad
