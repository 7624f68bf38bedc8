#pragma once
// validate(mesh): a report of every broken invariant. Production code; tests end with it.
#include <string>
#include <vector>

#include "mesher/core/mesh.hpp"

namespace aniquad {

enum class Invariant : std::uint8_t {
  Reciprocity,     ///< next/prev, face/halfedge, node/halfedge links disagree
  FaceSize,        ///< a face with other than 3 or 4 sides, or a loop that does not close
  Manifold,        ///< a node whose faces form several fans, an edge with a face twice
  Dangling,        ///< a live entity refers to a deleted or out-of-range one
  Classification,  ///< a boundary node classified as Surface, or an interior one on a curve
  Orientation,     ///< a face with non-positive (u,v) area / an inverted corner
  Counts,          ///< the live counters disagree with the flags
};

[[nodiscard]] const char* to_string(Invariant i);

struct Violation {
  Invariant what;
  std::string detail;  ///< names the entity and the value
};

struct ValidationReport {
  std::vector<Violation> violations;
  [[nodiscard]] bool ok() const { return violations.empty(); }
  [[nodiscard]] std::string summary() const;  ///< one line per violation (first 20)
};

struct ValidateOptions {
  bool check_orientation = true;     ///< faces CCW with positive area in (u,v)
  bool check_classification = true;  ///< boundary nodes on curves / vertices
  bool strict_quads = true;          ///< quads strictly convex (no inverted corner)
};

/// Checks every invariant of mesh.hpp. O(size of the mesh).
[[nodiscard]] ValidationReport validate(const Mesh& m, const ValidateOptions& opt = {});

}  // namespace aniquad
