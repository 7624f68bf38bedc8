#pragma once
// Internal to the Gmsh adapter: Surface and CurveGeometry evaluated through Gmsh's API.
#include <map>
#include <utility>

#include "mesher/core/cad_model.hpp"
#include "mesher/core/surface.hpp"
#include "mesher/gmsh/gmsh_model.hpp"

namespace aniquad::gmsh_detail {

/// r(u,v), r_u, r_v of Gmsh surface `tag` (batched getValue / getDerivative; the face
/// orientation is ignored, as in Gmsh).
class GmshSurface final : public Surface {
 public:
  GmshSurface(ModelPtr model, int tag) : model_(std::move(model)), tag_(tag) {}
  void evaluate(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Vec3> ru,
                std::span<Vec3> rv) const override;
  [[nodiscard]] int tag() const { return tag_; }

 private:
  ModelPtr model_;
  int tag_;
};

/// How a curve lies on one adjacent patch.
struct CurveOnPatch {
  bool is_seam = false;     ///< the curve is used twice by the patch (both sides of a seam)
  bool swap_which = false;  ///< Gmsh's which = 0 gives the u_max (v_max) side: swap it
  /// Shift added to Gmsh's (u,v) to make the curve continuous in (u,v) on a periodic patch
  /// where Gmsh returns an end point on the wrong side of the period (0 mostly).
  Vec2 start_shift = Vec2::Zero();
  Vec2 end_shift = Vec2::Zero();
  /// Whole periods added to all of the curve's (u,v) (not a seam's): where Gmsh gives the
  /// curve one period away from the curves it joins in the patch's loop.
  Vec2 shift = Vec2::Zero();
};

class GmshCurve final : public CurveGeometry {
 public:
  GmshCurve(ModelPtr model, int tag, std::pair<double, double> range)
      : model_(std::move(model)), tag_(tag), range_(range) {}
  [[nodiscard]] std::pair<double, double> range() const override { return range_; }
  void evaluate(std::span<const double> t, std::span<Vec3> xyz, std::span<Vec3> dxdt) const override;
  [[nodiscard]] Vec2 uv_on(int patch, double t, int which) const override;

  /// Gmsh's reparametrizeOnSurface, raw (no seam or end-point correction).
  [[nodiscard]] std::vector<Vec2> raw_uv(int patch, const std::vector<double>& t, int gmsh_which) const;
  /// Set while the model is extracted (before the curve is shared).
  void set_on_patch(int patch, const CurveOnPatch& info) { on_patch_[patch] = info; }
  [[nodiscard]] int tag() const { return tag_; }

 private:
  ModelPtr model_;
  int tag_;
  std::pair<double, double> range_;
  std::map<int, CurveOnPatch> on_patch_;
};

/// A collapsed side of a patch's (u,v) domain that the file has no curve for (a sphere whose
/// pole edges were dropped: OCC's Axis_of_bearing.brep, read with its faces sewn): a degenerate
/// curve made by the loader, t ∈ [0, 1], r(t) the one 3D point, (u,v) the straight side from
/// a to b on its one patch.
class PoleCurve final : public CurveGeometry {
 public:
  PoleCurve(int patch, const Vec2& a, const Vec2& b, const Vec3& x) : patch_(patch), a_(a), b_(b), x_(x) {}
  [[nodiscard]] std::pair<double, double> range() const override { return {0.0, 1.0}; }
  void evaluate(std::span<const double> t, std::span<Vec3> xyz, std::span<Vec3> dxdt) const override;
  [[nodiscard]] Vec2 uv_on(int patch, double t, int which) const override;

 private:
  int patch_;
  Vec2 a_, b_;
  Vec3 x_;
};

}  // namespace aniquad::gmsh_detail
