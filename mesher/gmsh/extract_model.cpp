#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <tuple>
#include <vector>

#include "mesher/gmsh/boundary_loops.hpp"
#include "mesher/gmsh/curve_ends.hpp"
#include "mesher/gmsh/detail.hpp"
#include "mesher/gmsh/gmsh_entities.hpp"
#include "mesher/gmsh/gmsh_model.hpp"

namespace aniquad::gmsh_detail {
namespace {

double model_size(const std::string& ctx) {
  double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
  guarded(ctx + ": getBoundingBox", [&] { gmsh::model::getBoundingBox(-1, -1, x0, y0, z0, x1, y1, z1); });
  const double d = (Vec3(x1, y1, z1) - Vec3(x0, y0, z0)).norm();
  return std::isfinite(d) && d > 0.0 ? d : 1.0;
}

std::vector<PointInfo> read_points(const std::string& ctx) {
  gmsh::vectorpair ents;
  guarded(ctx + ": getEntities(0)", [&] { gmsh::model::getEntities(ents, 0); });
  std::vector<PointInfo> points;
  for (const auto& [dim, tag] : ents) {
    std::vector<double> xyz;
    guarded(ctx + ": point " + entity(0, tag) + ": getValue",
            [&] { gmsh::model::getValue(0, tag, {}, xyz); });
    if (xyz.size() != 3) throw GmshError(ctx + ": point " + entity(0, tag) + " has no coordinates");
    points.push_back({tag, Vec3(xyz[0], xyz[1], xyz[2])});
  }
  return points;
}

CurveInfo read_curve(const ModelPtr& model, int tag, const std::vector<PointInfo>& points, double size,
                     std::shared_ptr<GmshCurve>& geom) {
  const std::string ctx = model->source() + ": curve " + entity(1, tag);
  std::vector<double> lo, hi;
  std::vector<int> up, down;
  guarded(ctx, [&] {
    gmsh::model::getParametrizationBounds(1, tag, lo, hi);
    gmsh::model::getAdjacencies(1, tag, up, down);
  });
  if (lo.size() != 1 || hi.size() != 1) throw GmshError(ctx + ": has no parametrization bounds");
  geom = std::make_shared<GmshCurve>(model, tag, std::make_pair(lo[0], hi[0]));
  CurveInfo c;
  c.tag = tag;
  c.patches = up;
  std::sort(c.patches.begin(), c.patches.end());
  constexpr int n = 17;
  std::vector<double> ts(n);
  for (int k = 0; k < n; ++k) ts[static_cast<std::size_t>(k)] = lo[0] + (hi[0] - lo[0]) * k / (n - 1);
  std::vector<Vec3> x(n);
  geom->evaluate(ts, x, {});
  double length = 0.0;
  for (int k = 1; k < n; ++k)
    length += (x[static_cast<std::size_t>(k)] - x[static_cast<std::size_t>(k - 1)]).norm();
  // Its end points: the nearest of Gmsh's adjacent points within 1e-5 of the model, the
  // tolerance the loops are chained with (shell1.brep's curve 35 ends 8.8e-5 from its point,
  // 1.06e-6 of the model: with 1e-6 it had one end point and not the other, and its end node
  // took the number of another curve's node).
  std::tie(c.start_point, c.end_point) =
      curve_end_points(points, down, x.front(), x.back(), 1e-5 * size, ctx);
  // Degenerate: no length (1e-9 of the model), or under 1e-6 of it from a CAD point back to
  // the same point (shell1.brep, model 83: 1.5e-6, 9.1e-6 and 1.3e-5 along collapsed sides of
  // BSpline faces; as curves, their segments put several nodes at one 3D point and the quads
  // on them folded). A tiny curve between two CAD points stays a curve: making it one pole
  // would give those points one node in this patch and two in the patches that meet them
  // through other curves.
  c.is_degenerate = length <= 1e-9 * size || (length <= 1e-6 * size && c.start_point == c.end_point);
  return c;
}

/// Whether r(a[k]) = r(b[k]) within tol at every k.
bool same_points(const Surface& s, const std::vector<Vec2>& a, const std::vector<Vec2>& b, double tol) {
  std::vector<Vec3> xa(a.size()), xb(b.size());
  s.evaluate(a, xa, {}, {});
  s.evaluate(b, xb, {}, {});
  for (std::size_t k = 0; k < xa.size(); ++k)
    if (!((xa[k] - xb[k]).norm() <= tol)) return false;
  return true;
}

bool is_periodic(const Surface& s, const Vec2& lo, const Vec2& hi, int d, double tol) {
  if (!(hi[d] > lo[d])) return false;
  std::vector<Vec2> a, b;
  for (int k = 0; k < 5; ++k) {
    const double other = lo[1 - d] + (hi[1 - d] - lo[1 - d]) * (0.1 + 0.2 * k);
    Vec2 p, q;
    p[d] = lo[d], q[d] = hi[d], p[1 - d] = q[1 - d] = other;
    a.push_back(p), b.push_back(q);
  }
  return same_points(s, a, b, tol);
}

/// The surface's period along d: the patch's extent where the patch spans it (is_periodic),
/// else 2π where r(u + 2π e_d) = r(u) inside the patch (the angle of OCC's cylinders, cones,
/// spheres, tori and surfaces of revolution, trimmed to a part of the turn), else 0.
double surface_period(const Surface& s, const Vec2& lo, const Vec2& hi, int d, bool spans, double tol) {
  if (spans) return hi[d] - lo[d];
  constexpr double kTurn = 2.0 * std::numbers::pi;
  std::vector<Vec2> a, b;
  for (int k = 0; k < 5; ++k) {
    const Vec2 p = lo + (hi - lo) * (0.1 + 0.2 * k);
    Vec2 q = p;
    q[d] += kTurn;
    a.push_back(p), b.push_back(q);
  }
  return same_points(s, a, b, tol) ? kTurn : 0.0;
}

int orientation(const ModelHandle& model, const Surface& s, int tag, const Vec2& lo, const Vec2& hi) {
  const std::string ctx = model.source() + ": surface " + entity(2, tag);
  for (double f : {0.5, 0.3, 0.7, 0.1, 0.9}) {
    const Vec2 uv = lo + f * (hi - lo);
    Vec3 ru, rv;
    s.evaluate({&uv, 1}, {}, {&ru, 1}, {&rv, 1});
    const Vec3 n_uv = ru.cross(rv);
    if (n_uv.norm() <= 1e-12 * ru.norm() * rv.norm()) continue;
    std::vector<double> n;
    model.make_current();
    guarded(ctx + ": getNormal", [&] { gmsh::model::getNormal(tag, {uv.x(), uv.y()}, n); });
    if (n.size() != 3) throw GmshError(ctx + ": getNormal returned " + std::to_string(n.size()) + " values");
    return n_uv.dot(Vec3(n[0], n[1], n[2])) >= 0.0 ? 1 : -1;
  }
  throw GmshError(ctx + ": r_u x r_v vanishes at every sample point, orientation unknown");
}

}  // namespace

CadModel extract_model(const ModelPtr& model) {
  const std::string& src = model->source();
  model->make_current();
  CadModel out;
  out.source = src;
  gmsh::vectorpair surfaces, curve_ents;
  guarded(src + ": getEntities", [&] {
    gmsh::model::getEntities(surfaces, 2);
    gmsh::model::getEntities(curve_ents, 1);
  });
  if (surfaces.empty()) {
    gmsh::vectorpair any;
    guarded(src + ": getEntities", [&] { gmsh::model::getEntities(any, -1); });
    if (any.empty()) {
      std::string ext = std::filesystem::path(src).extension().string();
      if (!ext.empty()) ext.erase(0, 1);
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
      throw GmshError(src + ": no geometry could be read from it (not a valid " + ext +
                      " file, or an empty one)");
    }
    const auto points = std::count_if(any.begin(), any.end(), [](const auto& e) { return e.first == 0; });
    const auto curves = static_cast<std::ptrdiff_t>(any.size()) - points;
    auto count = [](std::ptrdiff_t n, const std::string& what) {
      return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
    };
    throw GmshError(src + ": the model has no surface (" + count(points, "point") + ", " +
                    count(curves, "curve") + ")");
  }
  const double size = model_size(src);
  out.points = read_points(src);
  std::map<int, std::shared_ptr<GmshCurve>> curves;
  for (const auto& [dim, tag] : curve_ents)
    out.curves.push_back(read_curve(model, tag, out.points, size, curves[tag]));

  int next_tag = 1;
  for (const auto& c : out.curves) next_tag = std::max(next_tag, c.tag + 1);
  std::vector<PoleSide> poles;
  for (const auto& [dim, tag] : surfaces) {
    const std::string ctx = src + ": surface " + entity(2, tag);
    PatchInfo p;
    p.tag = tag;
    std::vector<double> lo, hi;
    guarded(ctx, [&] {
      gmsh::model::getType(2, tag, p.type);
      gmsh::model::getParametrizationBounds(2, tag, lo, hi);
    });
    if (lo.size() != 2 || hi.size() != 2) throw GmshError(ctx + ": has no (u,v) bounds");
    p.uv_min = Vec2(lo[0], lo[1]);
    p.uv_max = Vec2(hi[0], hi[1]);
    auto surface = std::make_shared<GmshSurface>(model, tag);
    p.periodic_u = is_periodic(*surface, p.uv_min, p.uv_max, 0, 1e-9 * size);
    p.periodic_v = is_periodic(*surface, p.uv_min, p.uv_max, 1, 1e-9 * size);
    for (int d = 0; d < 2; ++d)
      p.period[d] =
          surface_period(*surface, p.uv_min, p.uv_max, d, d == 0 ? p.periodic_u : p.periodic_v, 1e-9 * size);
    p.orientation = orientation(*model, *surface, tag, p.uv_min, p.uv_max);
    p.surface = surface;
    // 1e-5 of the model: OCC's sample Bottom.brep has edges 1e-3 apart at a vertex (5e-6 of it).
    p.loops = derive_loops(*model, p, curves, 1e-5 * size, next_tag, poles);
    out.patches.push_back(std::move(p));
  }
  // The evaluators are complete (seam sides recorded): share them read-only.
  for (auto& c : out.curves) c.geom = curves.at(c.tag);
  // Collapsed sides without a curve in the file: degenerate curves on their CAD point.
  for (std::size_t k = 0; k < poles.size(); ++k) {
    CurveInfo c;
    c.tag = poles[k].tag;
    c.geom = std::make_shared<PoleCurve>(poles[k].patch, poles[k].a, poles[k].b, poles[k].x);
    c.patches = {poles[k].patch};
    double best = 1e-5 * size;
    for (const auto& pt : out.points)
      if ((pt.xyz - poles[k].x).norm() <= best) best = (pt.xyz - poles[k].x).norm(), c.start_point = pt.tag;
    c.end_point = c.start_point;
    c.is_degenerate = true;
    out.curves.push_back(std::move(c));
  }
  out.names = gmsh_detail::read_names(src);
  return out;
}

}  // namespace aniquad::gmsh_detail
