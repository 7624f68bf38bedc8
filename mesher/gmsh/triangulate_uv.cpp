#include "mesher/gmsh/triangulate_uv.hpp"

#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "mesher/gmsh/detail.hpp"

namespace aniquad {
namespace {
using gmsh_detail::guarded;

double signed_area(const std::vector<Vec2>& loop) {
  double a = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec2& p = loop[i];
    const Vec2& q = loop[(i + 1) % loop.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

void check_loops(const std::vector<std::vector<Vec2>>& loops) {
  if (loops.empty()) throw std::invalid_argument("triangulate_uv: no boundary loop given");
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    const std::string name = "triangulate_uv: loop " + std::to_string(l);
    if (loop.size() < 3)
      throw std::invalid_argument(name + " has " + std::to_string(loop.size()) + " points, needs >= 3");
    for (std::size_t i = 0; i < loop.size(); ++i) {
      if (!loop[i].allFinite())
        throw std::invalid_argument(name + ": point " + std::to_string(i) + " is not finite");
      if (loop[i] == loop[(i + 1) % loop.size()])
        throw std::invalid_argument(name + ": points " + std::to_string(i) + " and next coincide");
    }
    const double a = signed_area(loop);
    if ((l == 0) != (a > 0.0))
      throw std::invalid_argument(
          name + (l == 0 ? " (outer) must be counter-clockwise" : " (hole) must be clockwise") +
          ", signed area " + std::to_string(a));
  }
}

/// Builds points, 2-node transfinite lines, loops and the plane surface; returns the point
/// entity tags in input order.
std::vector<int> build_geometry(const std::vector<std::vector<Vec2>>& loops) {
  std::vector<int> point_tags;
  std::vector<int> wires;
  for (const auto& loop : loops) {
    std::vector<int> pts;
    for (const Vec2& p : loop) pts.push_back(gmsh::model::geo::addPoint(p.x(), p.y(), 0.0));
    std::vector<int> lines;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const int line = gmsh::model::geo::addLine(pts[i], pts[(i + 1) % pts.size()]);
      // Two nodes: the segment keeps exactly its end points, nothing in between.
      gmsh::model::geo::mesh::setTransfiniteCurve(line, 2);
      lines.push_back(line);
    }
    wires.push_back(gmsh::model::geo::addCurveLoop(lines));
    point_tags.insert(point_tags.end(), pts.begin(), pts.end());
  }
  gmsh::model::geo::addPlaneSurface(wires);
  gmsh::model::geo::synchronize();
  return point_tags;
}

/// Removes the global size callback even when meshing throws.
struct SizeCallbackGuard {
  ~SizeCallbackGuard() {
    try {
      gmsh::model::mesh::removeSizeCallback();
    } catch (...) {  // nothing to report from a destructor
    }
  }
};

/// Reads the mesh of the scratch model: loop points first (the input values), then Gmsh's
/// interior nodes; triangles made counter-clockwise.
UvTriangulation read_mesh(const std::vector<std::vector<Vec2>>& loops, const std::vector<int>& point_tags) {
  UvTriangulation out;
  std::unordered_map<std::size_t, int> node2index;
  std::size_t k = 0;
  for (const auto& loop : loops)
    for (const Vec2& p : loop) {
      std::vector<std::size_t> tags;
      std::vector<double> xyz, par;
      gmsh::model::mesh::getNodes(tags, xyz, par, 0, point_tags[k], false, false);
      if (tags.size() != 1) throw std::string("point " + std::to_string(k) + " has no mesh node");
      node2index.emplace(tags[0], static_cast<int>(out.points.size()));
      out.points.push_back(p);
      ++k;
    }
  out.n_boundary = static_cast<int>(out.points.size());
  std::vector<std::size_t> tags;
  std::vector<double> xyz, par;
  gmsh::model::mesh::getNodes(tags, xyz, par, 1, -1, false, false);
  if (!tags.empty()) throw std::string(std::to_string(tags.size()) + " nodes inside boundary segments");
  gmsh::model::mesh::getNodes(tags, xyz, par, 2, -1, false, false);
  for (std::size_t i = 0; i < tags.size(); ++i) {
    node2index.emplace(tags[i], static_cast<int>(out.points.size()));
    out.points.emplace_back(xyz[3 * i], xyz[3 * i + 1]);
  }
  std::vector<std::size_t> elem_tags, elem_nodes;
  gmsh::model::mesh::getElementsByType(2, elem_tags, elem_nodes, -1);
  double area = 0.0;
  for (std::size_t e = 0; e < elem_tags.size(); ++e) {
    std::array<int, 3> t{};
    for (std::size_t j = 0; j < 3; ++j) t[j] = node2index.at(elem_nodes[3 * e + j]);
    const Vec2 a = out.points[static_cast<std::size_t>(t[1])] - out.points[static_cast<std::size_t>(t[0])];
    const Vec2 b = out.points[static_cast<std::size_t>(t[2])] - out.points[static_cast<std::size_t>(t[0])];
    area += a.x() * b.y() - a.y() * b.x();
    out.triangles.push_back(t);
  }
  // Gmsh orients a plane surface's elements by its own normal, which may be −z.
  if (area < 0.0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

/// Gmsh 4.8's Frontal-Delaunay silently stops early when the boundary segments are much
/// longer than the target size (e.g. spacing 0.1, size 0.02: 126 triangles instead of
/// ~5800, no error logged). Detect it: the number of equilateral triangles of the target size
/// that fit in each triangle, summed, must not exceed the triangle count by much.
bool is_too_coarse(const UvTriangulation& t, const std::function<double(const Vec2&)>& size) {
  if (t.triangles.empty()) return true;
  double expected = 0.0;
  for (const auto& tri : t.triangles) {
    const Vec2& a = t.points[static_cast<std::size_t>(tri[0])];
    const Vec2& b = t.points[static_cast<std::size_t>(tri[1])];
    const Vec2& c = t.points[static_cast<std::size_t>(tri[2])];
    const double h = size((a + b + c) / 3.0);
    const double area = 0.5 * std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    expected += area / (0.25 * std::sqrt(3.0) * h * h);
  }
  return expected > 3.0 * static_cast<double>(t.triangles.size());
}

}  // namespace

UvTriangulation triangulate_uv(const std::vector<std::vector<Vec2>>& loops,
                               const std::function<double(const Vec2&)>& size) {
  check_loops(loops);
  gmsh_detail::ScratchModel scratch("uv");
  std::vector<int> point_tags =
      guarded("triangulate_uv: building the domain", [&] { return build_geometry(loops); });

  // Only the callback sets sizes: no size from points, boundary or curvature.
  gmsh_detail::ScopedOption algo("Mesh.Algorithm", 6);
  gmsh_detail::ScopedOption from_points("Mesh.MeshSizeFromPoints", 0);
  gmsh_detail::ScopedOption from_boundary("Mesh.MeshSizeExtendFromBoundary", 0);
  gmsh_detail::ScopedOption from_curvature("Mesh.MeshSizeFromCurvature", 0);
  gmsh_detail::ScopedOption recombine("Mesh.RecombineAll", 0);

  // An exception must not unwind through Gmsh's C++ frames: keep the first one and rethrow.
  std::string callback_error;
  SizeCallbackGuard cb_guard;
  guarded("triangulate_uv: meshing", [&] {
    gmsh::model::mesh::setSizeCallback([&](int, int, double x, double y, double) {
      const Vec2 uv(x, y);
      double h = 1e22;
      try {
        h = size(uv);
      } catch (const std::exception& e) {
        if (callback_error.empty()) callback_error = e.what();
        return 1e22;
      }
      if (!(h > 0.0) || !std::isfinite(h)) {
        if (callback_error.empty())
          callback_error =
              "size(" + std::to_string(x) + ", " + std::to_string(y) + ") = " + std::to_string(h);
        return 1e22;
      }
      return h;
    });
  });
  UvTriangulation out;
  for (int algorithm : {6, 5}) {  // Frontal-Delaunay, else plain Delaunay (see is_too_coarse)
    guarded("triangulate_uv: meshing (algorithm " + std::to_string(algorithm) + ")", [&] {
      gmsh::option::setNumber("Mesh.Algorithm", algorithm);
      gmsh::model::mesh::clear();
      gmsh::model::mesh::generate(2);
    });
    if (!callback_error.empty()) throw GmshError("triangulate_uv: size callback failed: " + callback_error);
    out = guarded("triangulate_uv: reading the mesh", [&] { return read_mesh(loops, point_tags); });
    out.algorithm = algorithm;
    if (!is_too_coarse(out, size)) break;
  }
  return out;
}

}  // namespace aniquad
