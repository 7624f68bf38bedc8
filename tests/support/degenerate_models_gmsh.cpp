#include "tests/support/degenerate_models_gmsh.hpp"

#include <numbers>
#include <sstream>

#include "mesher/gmsh/occ_builder.hpp"

namespace aniquad::test {

CadModel occ_cone(double R, double H, double angle, bool apex_first) {
  OccBuilder b("occ cone");
  const int apex = b.point(Vec3(0, 0, H));
  const int rim = b.point(Vec3(R, 0, 0));
  b.revolve({apex_first ? b.line(apex, rim) : b.line(rim, apex)}, Vec3::Zero(), Vec3::UnitZ(), angle);
  return b.finish();
}

CadModel occ_sphere(double R, double angle) {
  OccBuilder b("occ sphere");
  const int north = b.point(Vec3(0, 0, R));
  const int centre = b.point(Vec3::Zero());
  const int equator = b.point(Vec3(R, 0, 0));
  const int south = b.point(Vec3(0, 0, -R));
  b.revolve({b.circle_arc(north, centre, equator), b.circle_arc(equator, centre, south)}, Vec3::Zero(),
            Vec3::UnitZ(), angle);
  b.remove_all_duplicates();
  return b.finish();
}

std::string cone_geo(double R, double H) {
  std::ostringstream s;
  s.precision(17);
  s << "SetFactory(\"OpenCASCADE\");\nCone(1) = {0, 0, 0, 0, 0, " << H << ", " << R << ", 0, 2*Pi};\n";
  return s.str();
}

}  // namespace aniquad::test
