#pragma once
// check_on_surface(): the one definition of a valid mesh, on the surface the solver integrates
// over (not in the (u,v) working plane). Used by the pipeline's guards, its repair, the report
// and the exit code.
//
// A face of a patch mesh is valid when
//   - its coordinates are finite;
//   - at every corner the corner triangle (corner, next, previous) has its normal on the side of
//     the surface normal at that node (r_u × r_v there; where the chart is singular, at a pole,
//     the normal just inside the face) and on the side of the face's own vector area (no
//     twisted quad, an arrowhead in its own plane): no fold (a straight corner between two curve
//     segments is the curves' discretisation: counted, not a defect);
//   - no edge of it is collapsed: shorter than SurfaceCheckOptions::min_edge_length in the
//     metric and than that fraction of the quad's opposite edge (a quad that is a triangle with
//     a doubled node to a solver; a thin strip's quads, short on two opposite sides, are
//     anisotropic, not collapsed), unless
//     both its ends lie on CAD curves or points (the curves are discretised before the
//     conversion and shared between patches: a curve shorter than the floor has one segment, a
//     face narrower than the floor has boundary nodes that close; counted, not a defect: the
//     size asked for is coarser than the geometry);
//   - seen on the surface (nodes on a seam or a pole identified by their CAD classification, as
//     the output file numbers them): it is not a copy of another face, it shares at most one
//     edge with any other face, each of its edges is used by at most two faces in opposite
//     directions, and none of its nodes is an interior node of valence 2 (a doublet).
#include <array>
#include <span>
#include <string>
#include <vector>

#include "mesher/core/mesh.hpp"
#include "mesher/core/surface.hpp"

namespace aniquad {

enum class Defect : std::uint8_t {
  NonFinite,        ///< a coordinate is NaN or infinite
  Folded,           ///< a corner turns against the surface normal
  CollapsedEdge,    ///< an edge shorter than the floor in the metric
  DuplicateFace,    ///< the same nodes as another face
  SharedEdges,      ///< two or more edges in common with one other face
  NonManifoldEdge,  ///< an edge used by three faces or more, or twice in the same direction
  Doublet,          ///< a node inside the surface with only two faces
  CurvedFolded,     ///< order 2: the curved quad's Jacobian is not positive at a Gauss point
};
inline constexpr int kDefectKinds = 8;

[[nodiscard]] const char* to_string(Defect d);

struct FaceDefect {
  int face = -1;  ///< face index in the mesh checked
  Defect what = Defect::Folded;
  Vec3 at = Vec3::Zero();  ///< the face's centroid
  double value =
      0.0;  ///< folded: the corner's scaled Jacobian; collapsed: the metric length; curved: the Jacobian
};

/// The shortest metric length an edge off the CAD curves may have: 0.1 of the unit. Ten times
/// shorter than asked, a quad is a triangle with a doubled node to a solver, and its corner
/// angles (the scaled Jacobian) do not show it. The SMT's node moves keep to it too.
inline constexpr double kMinEdgeMetricLength = 0.1;

struct SurfaceCheckOptions {
  double min_edge_length = kMinEdgeMetricLength;
};

struct SurfaceCheck {
  std::vector<FaceDefect> defects;  ///< every defect found, by face then kind
  std::array<int, kDefectKinds> n_by_kind{};
  int n_faces = 0;
  int n_flat_geometry_corners = 0;  ///< straight corners between two curve segments
  int n_short_geometry_edges = 0;   ///< edges between CAD-curve nodes below the floor (the geometry's)
  double min_sj = 1.0;              ///< smallest corner scaled Jacobian on the surface (Euclidean)
  double p5_sj = 1.0;               ///< its 5th percentile over the faces
  /// Faces by their smallest corner scaled Jacobian on the surface: bin i holds [−1 + i/50,
  /// −1 + (i+1)/50) (the last one with 1), so reports over many patches combine.
  std::array<int, 100> sj_hist{};
  [[nodiscard]] bool ok() const { return defects.empty(); }
  [[nodiscard]] int count(Defect d) const { return n_by_kind[static_cast<std::size_t>(d)]; }
  /// Distinct faces with a defect.
  [[nodiscard]] int n_bad_faces() const;
  /// "3 folded, 2 duplicate" (empty when ok).
  [[nodiscard]] std::string summary() const;
};

/// The vector area of a polygon (half the sum of its fan's cross products): a quad's normal.
[[nodiscard]] Vec3 face_vector_area(std::span<const Vec3> p);
/// The sine of a corner (e1 to the next node, e2 to the previous) on the surface: the smaller
/// of its sines about the surface normal at the node and about the face's own vector area (a
/// quad whose corners disagree with each other by more than a right angle is twisted: a
/// solver's element normal turns over inside it); −1 for a degenerate corner.
[[nodiscard]] double corner_sine_on_surface(const Vec3& e1, const Vec3& e2, const Vec3& normal,
                                            const Vec3& face_area);

/// The surface normal r_u × r_v (not normalised) that face f's corner at node v must agree
/// with: at v, or where the chart collapses there (a pole), just inside the face.
[[nodiscard]] Vec3 corner_normal(const Mesh& m, const Surface& s, FaceH f, NodeH v);
/// corner_normal at a node where the chart collapses along (u,v) coordinate `free`.
[[nodiscard]] Vec3 normal_inside(const Mesh& m, const Surface& s, FaceH f, NodeH v, int free);

/// Checks every live face of a patch mesh on its surface. `surface` gives the normals (null:
/// the plane of the (u,v) chart, the nodes at (u, v, 0), normal +z). Node metrics (Mat2 in
/// (u,v)) give the edge lengths; an edge at a pole is measured from the pole seen along its own
/// (u,v) line. node_ids, when given (per allocated node, -1 for a node of its own), say which
/// nodes are one point of the surface (a plain mesh charted onto its CAD: a seam node's two
/// copies share its global id); without them the CAD classification says it (curve tag and t,
/// point tag), as the background stage classifies its nodes.
/// O(faces log faces) plus one surface evaluation per node.
[[nodiscard]] SurfaceCheck check_on_surface(const Mesh& m, const Surface* surface,
                                            const SurfaceCheckOptions& opt = {},
                                            std::span<const std::int64_t> node_ids = {});

}  // namespace aniquad
