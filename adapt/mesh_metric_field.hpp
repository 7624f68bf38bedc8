#pragma once
// A metric field stored at the nodes of a prior FE mesh: what the adaptive loop hands to the
// background mesher. at(x) locates x (nanoflann kd-tree over the nodes, the cells around the
// nearest nodes, then a straight walk across cells by edge adjacency, so a stretched prior's
// long cells are found too; barycentric weights on triangles, inverse bilinear ones on quads) and
// interpolates log-Euclidean, exp(Σ wᵢ log Mᵢ). A point outside the mesh (or off a curved surface) takes the
// nearest cell's closest point. Queries are const and thread-safe (no caches, no mutable state).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/metric_field.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::adapt {

class MeshMetricField final : public MetricField {
 public:
  /// Where a point falls: the cell, the weights of its nodes (cell order) and whether it is
  /// inside (its projection on the cell's plane lies in the cell).
  struct Location {
    int cell = -1;
    std::array<double, 4> w{};
    bool inside = false;
    double distance = 0.0;  ///< from x to the cell (its plane when inside)
  };

  /// Takes ownership of the mesh and one SPD metric per node. Throws AdaptError on an
  /// invalid mesh (see build_graph), "metric has 3 values, mesh has 4 nodes", or
  /// "metric is not SPD at node 7". O(n log n).
  MeshMetricField(FeMesh mesh, std::vector<Mat3> metrics, std::string name = "adapt");
  ~MeshMetricField() override;
  MeshMetricField(const MeshMetricField&) = delete;
  MeshMetricField& operator=(const MeshMetricField&) = delete;

  /// The interpolated metric; exactly the stored one at a node. O(log n) expected.
  [[nodiscard]] Mat3 at(const Vec3& x) const override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] Location locate(const Vec3& x) const;

  [[nodiscard]] const FeMesh& mesh() const;
  [[nodiscard]] const std::vector<Mat3>& metrics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aniquad::adapt
