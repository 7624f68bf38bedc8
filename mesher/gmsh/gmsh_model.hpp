#pragma once
// Internal to the Gmsh adapter: a Gmsh model kept alive by the Surface/CurveGeometry objects
// that evaluate it, and the extraction of a CadModel from it. No gmsh.h here.
#include <map>
#include <memory>
#include <string>

#include "mesher/core/cad_model.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad::gmsh_detail {

/// Owns one named Gmsh model (and a GmshSession, so Gmsh outlives every evaluator). Removed
/// from Gmsh when the last evaluator releases it.
class ModelHandle {
 public:
  /// Creates a fresh, empty model and makes it current. `source` names it in messages.
  explicit ModelHandle(std::string source);
  ~ModelHandle();
  ModelHandle(const ModelHandle&) = delete;
  ModelHandle& operator=(const ModelHandle&) = delete;
  /// Makes this model Gmsh's current one (every evaluation does it first).
  void make_current() const;
  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  GmshSession session_;
  std::string source_;
  std::string name_;
};

using ModelPtr = std::shared_ptr<const ModelHandle>;

/// Reads points, curves (with their patches and degeneracy) and surface patches (type,
/// bounds, periodicity, orientation, boundary loops) of the synchronised model. Throws
/// GmshError naming the source and the entity; also when the model has no surface.
[[nodiscard]] CadModel extract_model(const ModelPtr& model);

}  // namespace aniquad::gmsh_detail
