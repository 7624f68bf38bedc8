#include <gmsh.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesher/gmsh/curve_ends.hpp"
#include "mesher/gmsh/detail.hpp"
#include "mesher/gmsh/gmsh_error.hpp"
#include "mesher/gmsh/load_geometry.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {
namespace fs = std::filesystem;

/// Removes the test files at the end of the run.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override;
};

fs::path scratch_dir() {
  const fs::path d = fs::temp_directory_path() / ("aniquad_gmsh_tests_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void ScratchCleanup::TearDown() {
  fs::remove_all(scratch_dir());
}
[[maybe_unused]] auto* const g_cleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

/// Builds an OCC model with `build`, writes it to `file` (OCC's STEP banner goes to stdout:
/// silenced) and removes the model.
template <class F>
std::string write_occ(const std::string& file, F build) {
  const std::string path = (scratch_dir() / file).string();
  gmsh::model::add("writer");
  build();
  gmsh::model::occ::synchronize();
  std::fflush(stdout);
  const int saved = ::dup(1);
  std::FILE* null = std::fopen("/dev/null", "w");
  ::dup2(::fileno(null), 1);
  gmsh::write(path);
  std::fflush(stdout);
  ::dup2(saved, 1);
  ::close(saved);
  std::fclose(null);
  gmsh::model::remove();
  return path;
}

std::string write_text(const std::string& file, const std::string& text) {
  const std::string path = (scratch_dir() / file).string();
  std::ofstream(path) << text;
  return path;
}

/// Signed (u,v) area of a loop, from 32 samples per curve use through CurveGeometry::uv_on.
double loop_area(const CadModel& m, int patch, const std::vector<CurveUse>& loop) {
  std::vector<Vec2> poly;
  for (const CurveUse& use : loop) {
    const auto [t0, t1] = m.curve(use.curve).geom->range();
    for (int k = 0; k < 32; ++k) {
      const double f = k / 32.0;
      const double t = use.forward ? t0 + f * (t1 - t0) : t1 - f * (t1 - t0);
      poly.push_back(m.curve(use.curve).geom->uv_on(patch, t, use.which));
    }
  }
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

/// Consecutive uses of a loop meet in (u,v), the last one closes on the first.
void expect_closed(const CadModel& m, int patch, const std::vector<CurveUse>& loop) {
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const CurveUse& a = loop[i];
    const CurveUse& b = loop[(i + 1) % loop.size()];
    const auto ra = m.curve(a.curve).geom->range();
    const auto rb = m.curve(b.curve).geom->range();
    const Vec2 end = m.curve(a.curve).geom->uv_on(patch, a.forward ? ra.second : ra.first, a.which);
    const Vec2 start = m.curve(b.curve).geom->uv_on(patch, b.forward ? rb.first : rb.second, b.which);
    EXPECT_LT((end - start).norm(), 1e-7)
        << "patch " << patch << ": use " << i << " (curve " << a.curve << ") -> curve " << b.curve;
  }
}

class LoadCylinder : public ::testing::TestWithParam<std::string> {};

TEST_P(LoadCylinder, SeamLoopsAndDerivatives) {
  GmshSession session;
  const std::string path =
      write_occ("cyl" + GetParam(), [] { gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, 2, 1); });
  const CadModel m = load_geometry(path);
  EXPECT_EQ(m.source, path);
  ASSERT_EQ(m.patches.size(), 3u);
  ASSERT_EQ(m.curves.size(), 3u);
  int n_lateral = 0;
  for (const PatchInfo& p : m.patches) {
    ASSERT_EQ(p.loops.size(), 1u) << "patch " << p.tag;
    expect_closed(m, p.tag, p.loops[0]);
    EXPECT_GT(loop_area(m, p.tag, p.loops[0]), 0.0) << "patch " << p.tag << " outer loop not CCW";
    if (p.type != "Cylinder") continue;
    ++n_lateral;
    EXPECT_TRUE(p.periodic_u);
    EXPECT_FALSE(p.periodic_v);
    EXPECT_EQ(p.orientation, 1);  // outward = r_u x r_v on the lateral face
    ASSERT_EQ(p.loops[0].size(), 4u);
    std::map<int, std::vector<int>> which_by_curve;
    for (const CurveUse& u : p.loops[0]) which_by_curve[u.curve].push_back(u.which);
    int n_seams = 0;
    for (auto& [c, whiches] : which_by_curve)
      if (whiches.size() == 2) {
        ++n_seams;
        std::sort(whiches.begin(), whiches.end());
        EXPECT_EQ(whiches, (std::vector<int>{0, 1}));
        EXPECT_EQ(m.curve(c).patches, std::vector<int>{p.tag});
        const double tm = 0.5 * (m.curve(c).geom->range().first + m.curve(c).geom->range().second);
        EXPECT_NEAR(m.curve(c).geom->uv_on(p.tag, tm, 0).x(), p.uv_min.x(), 1e-9);
        EXPECT_NEAR(m.curve(c).geom->uv_on(p.tag, tm, 1).x(), p.uv_max.x(), 1e-9);
      } else {
        EXPECT_EQ(m.curve(c).patches.size(), 2u) << "circle " << c;
      }
    EXPECT_EQ(n_seams, 1);
    // Derivatives against the closed form r = (cos u, sin u, v).
    std::vector<Vec2> uv{{0.3, 0.2}, {2.0, 1.5}, {5.9, 1.9}};
    std::vector<Vec3> x(3), ru(3), rv(3);
    p.surface->evaluate(uv, x, ru, rv);
    for (std::size_t i = 0; i < uv.size(); ++i) {
      const double u = uv[i].x(), v = uv[i].y();
      EXPECT_LT((x[i] - Vec3(std::cos(u), std::sin(u), v)).norm(), 1e-12);
      EXPECT_LT((ru[i] - Vec3(-std::sin(u), std::cos(u), 0)).norm(), 1e-12);
      EXPECT_LT((rv[i] - Vec3(0, 0, 1)).norm(), 1e-12);
    }
  }
  EXPECT_EQ(n_lateral, 1);
  // The caps: the oriented normal orientation * (r_u x r_v) points away from the solid.
  for (const PatchInfo& p : m.patches) {
    if (p.type == "Cylinder") continue;
    const Vec2 uv = 0.5 * (p.uv_min + p.uv_max);
    Vec3 x, ru, rv;
    p.surface->evaluate({&uv, 1}, {&x, 1}, {&ru, 1}, {&rv, 1});
    const Vec3 n = p.orientation * ru.cross(rv);
    EXPECT_GT(n.z() * (x.z() - 1.0), 0.0) << "cap " << p.tag;
  }
  // Curve evaluation: the circles have radius 1.
  for (const CurveInfo& c : m.curves) {
    EXPECT_FALSE(c.is_degenerate);
    const auto [t0, t1] = c.geom->range();
    std::vector<double> t{t0, 0.5 * (t0 + t1), t1};
    std::vector<Vec3> x(3), dx(3);
    c.geom->evaluate(t, x, dx);
    if (c.patches.size() == 2)  // a circle: radius 1 in a plane z = const, |dx/dt| = 1
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(x[static_cast<std::size_t>(i)].head<2>().norm(), 1.0, 1e-12);
        EXPECT_NEAR(x[static_cast<std::size_t>(i)].z(), x[0].z(), 1e-12);
        EXPECT_NEAR(dx[static_cast<std::size_t>(i)].norm(), 1.0, 1e-12);
      }
  }
}

INSTANTIATE_TEST_SUITE_P(LoadGeometry, LoadCylinder, ::testing::Values(".brep", ".step"),
                         [](const auto& param_info) { return param_info.param.substr(1); });

TEST(LoadGeometry, BoxStepEveryCurveSharedByTwoPatches) {
  GmshSession session;
  const std::string path = write_occ("box.step", [] { gmsh::model::occ::addBox(0, 0, 0, 1, 2, 3); });
  const CadModel m = load_geometry(path);
  ASSERT_EQ(m.patches.size(), 6u);
  ASSERT_EQ(m.curves.size(), 12u);
  ASSERT_EQ(m.points.size(), 8u);
  for (const CurveInfo& c : m.curves) {
    EXPECT_EQ(c.patches.size(), 2u) << "curve " << c.tag;
    EXPECT_NE(c.start_point, c.end_point);
    const auto [t0, t1] = c.geom->range();
    std::vector<double> t{t0, t1};
    std::vector<Vec3> x(2);
    c.geom->evaluate(t, x, {});
    EXPECT_LT((m.point(c.start_point).xyz - x[0]).norm(), 1e-9) << "curve " << c.tag;
    EXPECT_LT((m.point(c.end_point).xyz - x[1]).norm(), 1e-9) << "curve " << c.tag;
  }
  for (const PatchInfo& p : m.patches) {
    EXPECT_EQ(p.type, "Plane");
    EXPECT_FALSE(p.periodic_u || p.periodic_v);
    ASSERT_EQ(p.loops.size(), 1u);
    ASSERT_EQ(p.loops[0].size(), 4u);
    expect_closed(m, p.tag, p.loops[0]);
    EXPECT_GT(loop_area(m, p.tag, p.loops[0]), 0.0) << "patch " << p.tag;
  }
}

TEST(LoadGeometry, PlateWithHoleOuterCcwHoleCw) {
  GmshSession session;
  const std::string path = write_occ("plate.brep", [] {
    const int r = gmsh::model::occ::addRectangle(0, 0, 0, 4, 2);
    const int d = gmsh::model::occ::addDisk(2, 1, 0, 0.5, 0.5);
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> map;
    gmsh::model::occ::cut({{2, r}}, {{2, d}}, out, map);
  });
  const CadModel m = load_geometry(path);
  ASSERT_EQ(m.patches.size(), 1u);
  const PatchInfo& p = m.patches[0];
  ASSERT_EQ(p.loops.size(), 2u);
  ASSERT_EQ(p.loops[0].size(), 4u);
  ASSERT_EQ(p.loops[1].size(), 1u);
  expect_closed(m, p.tag, p.loops[0]);
  expect_closed(m, p.tag, p.loops[1]);
  EXPECT_NEAR(loop_area(m, p.tag, p.loops[0]), 8.0, 1e-9);
  EXPECT_NEAR(loop_area(m, p.tag, p.loops[1]), -std::numbers::pi * 0.25, 0.01);
}

TEST(LoadGeometry, GeoFileBuiltInKernelWithHole) {
  GmshSession session;
  const std::string path =
      write_text("square.geo",
                 "Point(1) = {0,0,0}; Point(2) = {2,0,0}; Point(3) = {2,2,0}; Point(4) = {0,2,0};\n"
                 "Point(5) = {0.5,0.5,0}; Point(6) = {1,0.5,0}; Point(7) = {1,1,0};\n"
                 "Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,1};\n"
                 "Line(5) = {5,6}; Line(6) = {6,7}; Line(7) = {7,5};\n"
                 "Curve Loop(1) = {1,2,3,4}; Curve Loop(2) = {5,6,7};\n"
                 "Plane Surface(1) = {1,2};\n");
  const CadModel m = load_geometry(path);
  ASSERT_EQ(m.patches.size(), 1u);
  const PatchInfo& p = m.patches[0];
  ASSERT_EQ(p.loops.size(), 2u);
  EXPECT_EQ(p.loops[0].size(), 4u);
  EXPECT_EQ(p.loops[1].size(), 3u);
  expect_closed(m, p.tag, p.loops[0]);
  expect_closed(m, p.tag, p.loops[1]);
  const double outer = loop_area(m, p.tag, p.loops[0]);
  const double hole = loop_area(m, p.tag, p.loops[1]);
  EXPECT_GT(outer, 0.0);
  EXPECT_LT(hole, 0.0);
  EXPECT_NEAR(hole / outer, -0.125 / 4.0, 1e-9);  // areas scale alike under the plane's map
}

TEST(LoadGeometry, GeoFileOccCylinder) {
  GmshSession session;
  const std::string path =
      write_text("cyl.geo", "SetFactory(\"OpenCASCADE\");\nCylinder(1) = {0,0,0, 0,0,2, 1};\n");
  const CadModel m = load_geometry(path);
  EXPECT_EQ(m.patches.size(), 3u);
}

TEST(LoadGeometry, DegenerateCurvesConeApexAndSpherePoles) {
  GmshSession session;
  const std::string cone = write_occ("cone.brep", [] { gmsh::model::occ::addCone(0, 0, 0, 0, 0, 1, 1, 0); });
  const std::string sphere = write_occ("sphere.brep", [] { gmsh::model::occ::addSphere(0, 0, 0, 1); });
  for (const auto& [path, n_degenerate] : {std::pair{cone, 1}, std::pair{sphere, 2}}) {
    const CadModel m = load_geometry(path);
    int n = 0;
    for (const CurveInfo& c : m.curves) {
      if (!c.is_degenerate) continue;
      ++n;
      EXPECT_EQ(c.start_point, c.end_point) << path << ": curve " << c.tag;
    }
    EXPECT_EQ(n, n_degenerate) << path;
    for (const PatchInfo& p : m.patches) {
      if (p.type == "Plane") continue;
      EXPECT_TRUE(p.periodic_u) << path;
      ASSERT_EQ(p.loops.size(), 1u) << path;
      ASSERT_EQ(p.loops[0].size(), 4u) << path;  // seam twice, circle and/or degenerate edges
      expect_closed(m, p.tag, p.loops[0]);
      EXPECT_NEAR(loop_area(m, p.tag, p.loops[0]), (p.uv_max - p.uv_min).prod(), 1e-9) << path;
    }
  }
}

// A curve's end points: the nearest of its adjacent CAD points within the tolerance; a curve
// with a point at one end only is refused (its last node would take another curve's number).
TEST(CurveEndPoints, NearestAdjacentPointWithinTheToleranceOrOneClearError) {
  using gmsh_detail::curve_end_points;
  const std::vector<PointInfo> pts{{1, Vec3(0, 0, 0)}, {2, Vec3(1, 0, 0)}, {3, Vec3(1e-6, 0, 0)}};
  const Vec3 a(0, 0, 0), b(1, 0, 0);
  EXPECT_EQ(curve_end_points(pts, {1, 2}, a, b, 1e-4, "c"), std::make_pair(1, 2));
  EXPECT_EQ(curve_end_points(pts, {2, 1}, b, a, 1e-4, "c"), std::make_pair(2, 1));
  // Only the adjacent points count (3 is nearer to a but not on the curve), within tol.
  EXPECT_EQ(curve_end_points(pts, {1, 2}, Vec3(1e-6, 0, 0), Vec3(1, 5e-5, 0), 1e-4, "c"),
            std::make_pair(1, 2));
  // A tiny curve: both ends nearest the same point (made one pole when it is short enough).
  EXPECT_EQ(curve_end_points(pts, {1, 3}, a, Vec3(2e-7, 0, 0), 1e-4, "c"), std::make_pair(1, 1));
  // A closed curve without points.
  EXPECT_EQ(curve_end_points(pts, {}, a, a, 1e-4, "c"), std::make_pair(-1, -1));
  try {
    (void)curve_end_points(pts, {1, 2}, a, Vec3(1, 2e-4, 0), 1e-4, "m.brep: curve (1, 7)");
    FAIL() << "no throw";
  } catch (const GmshError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "m.brep: curve (1, 7): its end is on none of its CAD points (the nearest is 0.0002 away, tolerance "
        "0.0001)");
  }
  try {
    (void)curve_end_points(pts, {2}, Vec3(0.5, 0, 0), b, 1e-4, "c");
    FAIL() << "no throw";
  } catch (const GmshError& e) {
    EXPECT_NE(
        std::string(e.what()).find("c: its start is on none of its CAD points (the nearest is 0.5 away"),
        std::string::npos)
        << e.what();
  }
}

// OCC's shell1.brep: seven curves of 1.5e-6 to 1.3e-5 (model 83) along collapsed sides of
// BSpline faces come back to their CAD point: degenerate, one pole each (82 and 160, of 9.1e-6
// and 1.3e-5, were curves: their segments put nodes at one 3D point and the quads on them
// folded); curve 35 ends 8.8e-5 from its CAD
// point (1.06e-6 of the model), within the loops' tolerance: both its ends are on points.
TEST(LoadGeometry, Shell1TinyCollapsedSidesAreDegenerateAndEveryOpenCurveEndsOnPoints) {
  GmshSession session;
  const std::string f = "/usr/share/opencascade/data/occ/shell1.brep";
  ASSERT_TRUE(fs::exists(f)) << f << " (package occt-misc)";
  const CadModel m = load_geometry(f);
  for (const int tag : {73, 82, 95, 102, 108, 160, 183}) {
    EXPECT_TRUE(m.curve(tag).is_degenerate) << "curve " << tag;
    EXPECT_EQ(m.curve(tag).start_point, m.curve(tag).end_point) << "curve " << tag;
  }
  EXPECT_GE(m.curve(35).start_point, 0);
  EXPECT_GE(m.curve(35).end_point, 0);
  EXPECT_NE(m.curve(35).start_point, m.curve(35).end_point);
  int degenerate = 0;
  for (const CurveInfo& c : m.curves) {
    degenerate += c.is_degenerate ? 1 : 0;
    EXPECT_EQ(c.start_point < 0, c.end_point < 0) << "curve " << c.tag;
  }
  EXPECT_EQ(degenerate, 7);
}

// OCC's Axis_of_bearing.brep: OpenCASCADE fails on it as it is (Standard_ConstructionError in
// Gmsh's OCCRegion::bounds); read again with its faces sewn it loads, with a note saying so.
// Its sphere (surface 24) then has its seam alone as boundary: the two collapsed sides at the
// poles get a degenerate curve each, made by the loader (tags after the file's), on the
// seam's CAD points, and the loop closes over the whole (u,v) box.
TEST(LoadGeometry, SewnWhereOpenCascadeFailsAndPoleSidesWithoutCurves) {
  GmshSession session;
  const std::string f = "/usr/share/opencascade/data/occ/Axis_of_bearing.brep";
  ASSERT_TRUE(fs::exists(f)) << f << " (package occt-misc)";
  const CadModel m = load_geometry(f);
  EXPECT_EQ(m.patches.size(), 63u);
  ASSERT_EQ(m.notes.size(), 1u);
  EXPECT_EQ(m.notes[0],
            f + ": read with OpenCASCADE's faces sewn and small and degenerate edges repaired (as it "
                "is: Gmsh failed with an OpenCASCADE exception (Standard_ConstructionError))");
  const PatchInfo& sphere = m.patch(24);
  ASSERT_EQ(sphere.loops.size(), 1u);
  ASSERT_EQ(sphere.loops[0].size(), 4u);  // seam, pole, seam, pole
  int file_tags = 0;
  for (const CurveInfo& c : m.curves) file_tags = std::max(file_tags, c.is_degenerate ? 0 : c.tag);
  int poles = 0;
  for (const CurveUse& u : sphere.loops[0]) {
    const CurveInfo& c = m.curve(u.curve);
    if (!c.is_degenerate) continue;
    ++poles;
    EXPECT_GT(c.tag, file_tags);
    EXPECT_EQ(c.patches, std::vector<int>{24});
    ASSERT_GE(c.start_point, 0);
    EXPECT_EQ(c.start_point, c.end_point);
    Vec3 x;
    const double t = 0.5;
    c.geom->evaluate({&t, 1}, {&x, 1}, {});
    EXPECT_LT((x - m.point(c.start_point).xyz).norm(), 1e-6);
  }
  EXPECT_EQ(poles, 2);
  expect_closed(m, 24, sphere.loops[0]);
  EXPECT_NEAR(loop_area(m, 24, sphere.loops[0]), (sphere.uv_max - sphere.uv_min).prod(), 1e-6);
  // A file OpenCASCADE fails on either way: one error naming both tries. Its first 2000 bytes.
  std::ifstream in(f, std::ios::binary);
  std::string head(2000, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  const std::string cut = write_text("cut.brep", head);
  try {
    (void)load_geometry(cut);
    FAIL() << "no throw";
  } catch (const GmshError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(cut + ": reading: ", 0), 0u) << what;
    EXPECT_NE(what.find("OpenCASCADE"), std::string::npos) << what;
    EXPECT_NE(what.find("; also with OpenCASCADE's sewing and repair"), std::string::npos) << what;
  }
}

struct Standard_ConstructionError {};  // as OpenCASCADE throws: not a std::exception

// What Gmsh 4.8 lets through its API from OpenCASCADE becomes one GmshError naming the context
// and the exception's type; Gmsh's own string errors too; std::exceptions pass unchanged.
TEST(GmshGuarded, ForeignExceptionsBecomeOneLineGmshErrors) {
  try {
    gmsh_detail::guarded("m.brep: reading", [] { throw Standard_ConstructionError{}; });
    FAIL() << "no throw";
  } catch (const GmshError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("m.brep: reading: Gmsh failed with an OpenCASCADE exception (", 0), 0u) << what;
    EXPECT_NE(what.find("Standard_ConstructionError)"), std::string::npos) << what;
  }
  try {
    gmsh_detail::guarded("m.brep: reading", [] { throw std::string("unknown entity"); });
    FAIL() << "no throw";
  } catch (const GmshError& e) {
    EXPECT_EQ(std::string(e.what()), "m.brep: reading: unknown entity");
  }
  EXPECT_THROW(gmsh_detail::guarded("x", [] { throw std::out_of_range("y"); }), std::out_of_range);
  EXPECT_EQ(gmsh_detail::guarded("x", [] { return 7; }), 7);
}

TEST(LoadGeometry, ErrorsNameTheFile) {
  GmshSession session;
  const std::string missing = (scratch_dir() / "nothere.step").string();
  try {
    (void)load_geometry(missing);
    FAIL() << "no throw";
  } catch (const GmshError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": no such file");
  }
  const std::string points =
      write_text("points.geo", "Point(1) = {0,0,0}; Point(2) = {1,0,0}; Line(1) = {1,2};\n");
  try {
    (void)load_geometry(points);
    FAIL() << "no throw";
  } catch (const GmshError& e) {
    EXPECT_EQ(std::string(e.what()), points + ": the model has no surface (2 points, 1 curve)");
  }
  try {
    (void)load_geometry("model.stl");
    FAIL() << "no throw";
  } catch (const GmshError& e) {
    EXPECT_NE(std::string(e.what()).find("model.stl: unsupported geometry format '.stl'"), std::string::npos)
        << e.what();
  }
}

TEST(LoadGeometry, ModelRemovedWhenLastEvaluatorDies) {
  GmshSession session;
  const std::string path = write_occ("cyl2.brep", [] { gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, 2, 1); });
  std::vector<std::string> before;
  gmsh::model::list(before);
  std::shared_ptr<const Surface> kept;
  {
    const CadModel m = load_geometry(path);
    kept = m.patches[0].surface;
  }
  std::vector<std::string> during;
  gmsh::model::list(during);
  EXPECT_EQ(during.size(), before.size() + 1);
  EXPECT_TRUE(kept->point(Vec2(0.1, 0.1)).allFinite());
  kept.reset();
  std::vector<std::string> after;
  gmsh::model::list(after);
  EXPECT_EQ(after, before);
}

}  // namespace
}  // namespace aniquad
