#include "mesher/cases/case_geometry.hpp"

#include <numbers>

#include "mesher/gmsh/occ_builder.hpp"

namespace aniquad::cases {

CadModel plate_geometry() {
  OccBuilder b("case plate");
  b.rectangle(Vec3(0, 0, 0), 1.0, 1.0);
  return b.finish();
}

CadModel wing_geometry() {
  OccBuilder b("case wing");
  const int p0 = b.point(Vec3(0, 0, 0));
  const int p1 = b.point(Vec3(1, 0, 0));
  const int p2 = b.point(Vec3(0.9, 2, 0));
  const int p3 = b.point(Vec3(0.5, 2, 0));
  const int loop = b.curve_loop({b.line(p0, p1), b.line(p1, p2), b.line(p2, p3), b.line(p3, p0)});
  b.plane_surface({loop});
  return b.finish();
}

CadModel nozzle_geometry() {
  OccBuilder b("case nozzle");
  // The profile in the xz half-plane, swept once around z; removing duplicates makes the
  // swept circles at z = 30 and z = 60 shared by the neighbouring patches.
  const int a = b.point(Vec3(20, 0, 0));
  const int c = b.point(Vec3(20, 0, 30));
  const int d = b.point(Vec3(10, 0, 60));
  const int e = b.point(Vec3(10, 0, 100));
  const std::vector<int> profile{b.line(a, c), b.line(c, d), b.line(d, e)};
  b.revolve(profile, Vec3::Zero(), Vec3::UnitZ(), 2.0 * std::numbers::pi);
  b.remove_all_duplicates();
  return b.finish();
}

CadModel cylinder_geometry() {
  OccBuilder b("case cylinder");
  const int arc = b.circle(Vec3::Zero(), 1.0, 0.0, 0.5 * std::numbers::pi);
  b.extrude({arc}, Vec3(0, 0, 2));
  return b.finish();
}

}  // namespace aniquad::cases
