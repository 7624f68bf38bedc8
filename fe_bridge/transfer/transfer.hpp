#pragma once
// Field transfer: nodal fields of a prior mesh interpolated at the nodes of a new mesh
// (linear on triangles, bilinear on quads), located with the error estimator's search
// structure (adapt::MeshMetricField's kd-tree and cell search).
#include <memory>
#include <span>
#include <vector>

#include "mesher/core/fe_mesh.hpp"

namespace aniquad {

class FieldTransfer {
 public:
  /// Builds the search structure over the prior mesh. O(n log n).
  explicit FieldTransfer(const FeMesh& prior);
  ~FieldTransfer();
  /// The fields interpolated at `points` (outside the prior mesh: at the closest point of the
  /// nearest cell). Throws std::invalid_argument when a field's size does not match the mesh.
  [[nodiscard]] std::vector<NodalField> transfer(std::span<const NodalField> fields,
                                                 std::span<const Vec3> points) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aniquad
