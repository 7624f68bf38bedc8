#pragma once
// Assembles the per-patch meshes into the solver's global arrays (OutputMesh).
//
// Global numbering, the same whatever the number of MPI ranks:
//   [boundary nodes, NodeNumbering's order] [surface nodes of patch 0] [of patch 1] …
// For a CAD model (BoundaryNumbering) the boundary is [CAD vertices in model order]
// [curve-interior nodes, curve by curve in model order, along t]; for given triangles
// (convert.cpp) the nodes on patch boundaries in input order. A node shared by several patches
// (on a curve, a CAD vertex, a patch boundary) appears once.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "fe_bridge/driver/order2.hpp"
#include "mesher/background/curves.hpp"
#include "mesher/core/cad_model.hpp"
#include "mesher/core/mesh.hpp"
#include "mesher/core/metric_field.hpp"
#include "mesher/core/output_mesh.hpp"

namespace aniquad {

/// Global ids of the nodes on patch boundaries, which several patches share: the first rows
/// of the output, with the boundary edges.
class NodeNumbering {
 public:
  virtual ~NodeNumbering() = default;
  /// Global id of a boundary node from its classification; throws std::logic_error when the
  /// node is not one of the numbered boundary nodes.
  [[nodiscard]] virtual std::int64_t id(const Classification& c) const = 0;
  [[nodiscard]] virtual std::int64_t size() const = 0;
  /// Coordinates of every boundary node, in global order.
  [[nodiscard]] virtual std::vector<Vec3> coordinates() const = 0;
  /// The boundary edges, each once, with the curve (or patch) that tags it.
  struct CurveEdge {
    std::int64_t a, b;
    int curve;
  };
  [[nodiscard]] virtual std::vector<CurveEdge> edges() const = 0;
};

/// A CAD model's boundary nodes: CAD vertices, then the curves' nodes (see above).
class BoundaryNumbering final : public NodeNumbering {
 public:
  BoundaryNumbering(const CadModel& model, std::span<const CurveDiscretisation> curves);
  [[nodiscard]] std::int64_t id(const Classification& c) const override;
  [[nodiscard]] std::int64_t size() const override { return n_; }
  [[nodiscard]] std::vector<Vec3> coordinates() const override;
  /// Every segment of every non-degenerate curve, curve by curve along t.
  [[nodiscard]] std::vector<CurveEdge> edges() const override;
  /// The point halfway along each of edges() on its curve (by arc length).
  [[nodiscard]] std::vector<Vec3> edge_midpoints() const;

 private:
  struct Entry {
    int curve;
    std::int64_t first;  ///< global id of t[1]
    std::vector<double> t;
    int start_point, end_point;
  };
  [[nodiscard]] std::int64_t point_id(int tag) const;
  [[nodiscard]] std::int64_t id_at(const Entry& e, std::size_t i) const;

  const CadModel& model_;
  std::vector<int> point_tags_;  ///< model order
  std::vector<Entry> curves_;    ///< model order
  std::int64_t n_ = 0;
};

/// One converted patch.
struct PatchOutput {
  int patch = -1;
  int orientation = 1;  ///< PatchInfo::orientation: −1 reverses the quads so they face outward
  const Mesh* mesh = nullptr;
  /// Per face of mesh (for_each_face order): its scaled Jacobian on the surface as the report
  /// measured it (PatchWork::face_sj); null or of another size: measured here.
  const std::vector<double>* face_sj = nullptr;
};

struct AssembleOptions {
  bool with_metric = true;   ///< per-node 3D metric (needs the field)
  bool with_quality = true;  ///< per-quad scaled Jacobian in the metric, on the surface
  /// 2: 9-node quads (order2.hpp); needs a BoundaryNumbering and the model. The global numbering
  /// then is [boundary nodes][a node at the middle of every curve edge, edges() order] and, per
  /// patch, [surface nodes][the middle of every inner edge of a quad][quad centres].
  int order = 1;
  const CadModel* model = nullptr;
  /// With order 2: the quads whose curved geometry stays folded (filled when given).
  std::vector<CurvedDefect>* curved_defects = nullptr;
  /// With order 2: curve edges (edges() indices) to straighten, every rank the same (input), and
  /// the ones this rank's patches ask to straighten (output, when given): order2.hpp.
  std::vector<std::size_t> straight_curve_edges;
  std::vector<std::size_t>* want_straight = nullptr;
};

/// Builds the OutputMesh of the given patches (in model order). `surface_offset` is the
/// global id of the first surface node of patches[0] (the boundary count plus the surface
/// nodes of the patches before them). With include_boundary the boundary nodes and the curve
/// edges are emitted first (the rank that writes global rows [0, boundary size) does this).
/// The caller sets the row offsets (quad_offset, …) of an MPI run.
OutputMesh assemble(std::span<const PatchOutput> patches, const NodeNumbering& numbering,
                    const MetricField* metric, std::int64_t surface_offset, bool include_boundary,
                    const AssembleOptions& opt = {});

/// The global id of a CAD model's first surface node: after the boundary nodes and, with order
/// 2, one middle node per curve edge.
[[nodiscard]] std::int64_t first_surface_id(const BoundaryNumbering& numbering, int order);

/// assemble() of a CAD model's patches at `order`; with order 2 also its second pass
/// (order2.hpp): the curve edges the patches ask to straighten, united over the ranks by
/// `unite` (every rank the same; serially the identity), straightened on every patch, and
/// everything assembled again. `curved` gets the defects (merge_passes'; the straightened curve
/// edges counted by the rank that includes the boundary).
OutputMesh assemble_model(
    std::span<const PatchOutput> patches, const BoundaryNumbering& numbering, const MetricField* metric,
    std::int64_t surface_offset, bool include_boundary, int order, const CadModel& model,
    const std::function<std::vector<std::size_t>(const std::vector<std::size_t>&)>& unite,
    std::vector<CurvedDefect>& curved);

/// Counts what assemble() will emit for one patch: surface nodes, quads, triangles, and with
/// order 2 its own extra nodes (inner edges of a quad, quad centres).
struct PatchCounts {
  std::int64_t surface_nodes = 0, quads = 0, triangles = 0, order2_nodes = 0;
};
[[nodiscard]] PatchCounts count_patch(const Mesh& m);

}  // namespace aniquad
