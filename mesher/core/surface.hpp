#pragma once
// The geometry of one surface patch, seen by the meshing algorithms: r(u,v) and its first
// derivatives. Implemented by the Gmsh adapter (mesher/gmsh) and by analytic surfaces in tests.
#include <span>

#include "mesher/core/types.hpp"

namespace aniquad {

class Surface {
 public:
  virtual ~Surface() = default;
  /// Evaluates r, ∂r/∂u and ∂r/∂v at every uv (any of the outputs may be empty spans).
  /// Preconditions: non-empty outputs have uv.size() entries.
  virtual void evaluate(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Vec3> ru,
                        std::span<Vec3> rv) const = 0;
  [[nodiscard]] Vec3 point(const Vec2& uv) const {
    Vec3 x;
    evaluate({&uv, 1}, {&x, 1}, {}, {});
    return x;
  }
};

/// The plane z = 0 with r(u,v) = (u, v, 0).
class PlaneXY final : public Surface {
 public:
  void evaluate(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Vec3> ru,
                std::span<Vec3> rv) const override {
    for (std::size_t i = 0; i < uv.size(); ++i) {
      if (!xyz.empty()) xyz[i] = Vec3(uv[i].x(), uv[i].y(), 0.0);
      if (!ru.empty()) ru[i] = Vec3::UnitX();
      if (!rv.empty()) rv[i] = Vec3::UnitY();
    }
  }
};

}  // namespace aniquad
