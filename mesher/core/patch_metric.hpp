#pragma once
// Geometry + metric of one patch, evaluated in its (u,v) space: what the remesher and the SMT
// call when a node moves, to update its xyz and its parametric metric M = Jᵀ M3D J.
#include "mesher/core/types.hpp"

namespace aniquad {

class PatchMetric {
 public:
  virtual ~PatchMetric() = default;
  /// r(u,v) and M(u,v) at one point. Either output pointer may be null.
  virtual void eval(const Vec2& uv, Vec3* xyz, Mat2* M) const = 0;
};

}  // namespace aniquad
