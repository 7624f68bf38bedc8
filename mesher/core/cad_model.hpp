#pragma once
// The CAD model as the meshing stages see it: points, curves and surface patches with their
// topology and geometry evaluators. The Gmsh adapter (mesher/gmsh) builds it from a file or
// a built-in case; tests build it from analytic curves and surfaces. Tags are Gmsh's.
#include <algorithm>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "mesher/core/model_names.hpp"
#include "mesher/core/surface.hpp"
#include "mesher/core/types.hpp"

namespace aniquad {

/// Geometry of one CAD curve, parametrised by t ∈ [t_min, t_max].
class CurveGeometry {
 public:
  virtual ~CurveGeometry() = default;
  [[nodiscard]] virtual std::pair<double, double> range() const = 0;
  /// r(t) and dr/dt at every t (either output may be empty).
  virtual void evaluate(std::span<const double> t, std::span<Vec3> xyz, std::span<Vec3> dxdt) const = 0;
  /// (u,v) of the curve point t on surface patch `patch`. `which` picks the side of a seam
  /// (0: u = u_min side, 1: u = u_max side); ignored on ordinary curves.
  [[nodiscard]] virtual Vec2 uv_on(int patch, double t, int which) const = 0;
};

struct PointInfo {
  int tag = -1;
  Vec3 xyz = Vec3::Zero();
};

struct CurveInfo {
  int tag = -1;
  std::shared_ptr<const CurveGeometry> geom;
  int start_point = -1;        ///< point tag at t_min (-1 for a closed curve without a point)
  int end_point = -1;          ///< point tag at t_max
  std::vector<int> patches;    ///< surfaces using the curve, ascending tags
  bool is_degenerate = false;  ///< collapses to a point in 3D (cone apex, sphere pole)
};

/// One use of a curve in a patch boundary loop.
struct CurveUse {
  int curve = -1;
  bool forward = true;  ///< traversed from t_min to t_max
  int which = 0;        ///< seam side (see CurveGeometry::uv_on)
};

struct PatchInfo {
  int tag = -1;
  std::string type;  ///< Gmsh's surface type ("Plane", "Cylinder", …)
  std::shared_ptr<const Surface> surface;
  /// Boundary loops, each oriented so that the patch lies on its left in (u,v): the outer
  /// loop counter-clockwise, holes clockwise. loops[0] is the outer loop.
  std::vector<std::vector<CurveUse>> loops;
  Vec2 uv_min = Vec2::Zero();
  Vec2 uv_max = Vec2::Zero();
  bool periodic_u = false;  ///< the patch spans the surface's whole period in u (a seam)
  bool periodic_v = false;
  /// The surface's period in u and v (0: none), also where the patch covers a part of it only
  /// (its curves may then be given one period apart: the loops are chained modulo it).
  Vec2 period = Vec2::Zero();
  /// The patch's outward side: +1 when the outward normal is r_u × r_v, −1 otherwise.
  int orientation = 1;
};

/// How far apart in (u,v) two consecutive curve uses of a loop may end and still join: 1e-6
/// of the patch's (u,v) box (the loader chains the loops with it, the background checks them).
[[nodiscard]] inline double loop_closure_tolerance(const PatchInfo& p) {
  return 1e-6 * std::max((p.uv_max - p.uv_min).norm(), 1e-12);
}

struct CadModel {
  std::string source;  ///< file name or case name
  std::vector<PointInfo> points;
  std::vector<CurveInfo> curves;
  std::vector<PatchInfo> patches;
  std::vector<ModelName> names;  ///< entity names and physical groups of curves and surfaces
  /// What the loader had to repair to read the file (one line each, printed as warnings).
  std::vector<std::string> notes;

  [[nodiscard]] const CurveInfo& curve(int tag) const;  ///< throws std::out_of_range naming the tag
  [[nodiscard]] const PatchInfo& patch(int tag) const;
  [[nodiscard]] const PointInfo& point(int tag) const;
  /// The entity's own name, "" when it has none.
  [[nodiscard]] std::string name_of(int dim, int tag) const;
};

}  // namespace aniquad
