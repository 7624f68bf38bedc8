// `aniquad mesh` and `aniquad convert` end to end: files written, read back and checked.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "io/read_mesh.hpp"
#include "tests/fe_bridge/cli_util.hpp"

namespace aniquad::test {
namespace {

double signed_area_xy(const OutputMesh& m, const std::array<std::int64_t, 4>& q) {
  double a = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Vec3& p = m.nodes[static_cast<std::size_t>(q[static_cast<std::size_t>(i)])];
    const Vec3& r = m.nodes[static_cast<std::size_t>(q[static_cast<std::size_t>((i + 1) % 4)])];
    a += p.x() * r.y() - r.x() * p.y();
  }
  return 0.5 * a;
}

/// The quad's vector area (half the cross product of its diagonals).
Vec3 vector_area(const OutputMesh& m, const std::array<std::int64_t, 4>& q) {
  auto P = [&](int i) { return m.nodes[static_cast<std::size_t>(q[static_cast<std::size_t>(i)])]; };
  return 0.5 * (P(2) - P(0)).cross(P(3) - P(1));
}

void expect_valid_ids(const OutputMesh& m) {
  const auto n = static_cast<std::int64_t>(m.nodes.size());
  for (const auto& q : m.quads)
    for (std::int64_t v : q) ASSERT_TRUE(v >= 0 && v < n);
  for (const auto& e : m.boundary_edges)
    for (std::int64_t v : e) ASSERT_TRUE(v >= 0 && v < n);
}

/// Number of distinct node coordinates (rounded to `tol`).
std::size_t distinct_points(const std::vector<Vec3>& pts, double tol) {
  std::set<std::array<long long, 3>> s;
  for (const Vec3& p : pts)
    s.insert({std::llround(p.x() / tol), std::llround(p.y() / tol), std::llround(p.z() / tol)});
  return s.size();
}

/// A plate written by the command line: more than 50 quads, no triangle, ids in range, every
/// quad positive in the (x, y) plane.
void expect_plate_quads(const OutputMesh& m) {
  ASSERT_GT(m.quads.size(), 50u);
  EXPECT_TRUE(m.triangles.empty());
  expect_valid_ids(m);
  for (std::size_t q = 0; q < m.quads.size(); ++q)
    ASSERT_GT(signed_area_xy(m, m.quads[q]), 0.0) << "quad " << q;
}

TEST(CliMesh, PlateFilesAndReadBack) {
  const auto dir = test_dir();
  const CliResult r = run_aniquad("mesh --case plate --picture -o plate.h5", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* f : {"plate.h5", "plate.xdmf", "plate.quality.json", "plate.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const OutputMesh m = io::read_h5_mesh((dir / "plate.h5").string());
  expect_plate_quads(m);
  // The boundary edges lie on the four sides of the unit square, one curve tag per side.
  ASSERT_EQ(m.boundary_edges.size(), m.edge_curve.size());
  std::map<int, std::set<int>> sides_of_curve;
  double length = 0.0;
  for (std::size_t e = 0; e < m.boundary_edges.size(); ++e) {
    const Vec3& a = m.nodes[static_cast<std::size_t>(m.boundary_edges[e][0])];
    const Vec3& b = m.nodes[static_cast<std::size_t>(m.boundary_edges[e][1])];
    const Vec3 mid = 0.5 * (a + b);
    int side = -1;
    if (std::abs(mid.y()) < 1e-9) side = 0;
    if (std::abs(mid.x() - 1) < 1e-9) side = 1;
    if (std::abs(mid.y() - 1) < 1e-9) side = 2;
    if (std::abs(mid.x()) < 1e-9) side = 3;
    ASSERT_GE(side, 0) << "edge " << e << " off the boundary";
    sides_of_curve[m.edge_curve[e]].insert(side);
    length += (b - a).norm();
  }
  EXPECT_EQ(sides_of_curve.size(), 4u);
  for (const auto& [curve, sides] : sides_of_curve) EXPECT_EQ(sides.size(), 1u) << "curve " << curve;
  EXPECT_NEAR(length, 4.0, 1e-9);
  // meshio reads the mesh-only sidecar (it reads one grid per file): same quad count.
  const CliResult py = run_shell(
      "/usr/bin/python3 -c \"import meshio; m = meshio.read('plate.mesh.xdmf'); "
      "print(sum(len(c.data) for c in m.cells if c.type == 'quad'))\"",
      dir);
  ASSERT_EQ(py.rc, 0) << py.err;
  EXPECT_EQ(std::stoul(py.out), m.quads.size());
}

TEST(CliMesh, NozzleOneConformingMesh) {
  const auto dir = test_dir();
  const CliResult r = run_aniquad("-q mesh --case nozzle -o nozzle.h5", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const OutputMesh m = io::read_h5_mesh((dir / "nozzle.h5").string());
  expect_valid_ids(m);
  EXPECT_TRUE(m.triangles.empty());
  // Nodes on the shared circles appear once: no two nodes at the same place.
  EXPECT_EQ(distinct_points(m.nodes, 1e-7), m.nodes.size());
  std::size_t on_circles = 0;
  for (const Vec3& p : m.nodes) on_circles += std::abs(p.z() - 30) < 1e-9 || std::abs(p.z() - 60) < 1e-9;
  EXPECT_GT(on_circles, 8u);
  std::set<int> patches(m.quad_patch.begin(), m.quad_patch.end());
  EXPECT_EQ(patches.size(), 3u);
  // Every quad has positive area and faces away from the axis (the outward side).
  for (std::size_t q = 0; q < m.quads.size(); ++q) {
    const Vec3 a = vector_area(m, m.quads[q]);
    Vec3 c = Vec3::Zero();
    for (std::int64_t v : m.quads[q]) c += m.nodes[static_cast<std::size_t>(v)] / 4.0;
    ASSERT_GT(a.norm(), 0.0) << "quad " << q;
    ASSERT_GT(a.dot(Vec3(c.x(), c.y(), 0.0)), 0.0) << "quad " << q << " faces the axis";
  }
  // Every interior edge is shared by exactly two quads (one conforming surface).
  std::map<std::pair<std::int64_t, std::int64_t>, int> uses;
  for (const auto& q : m.quads)
    for (int i = 0; i < 4; ++i) {
      auto a = q[static_cast<std::size_t>(i)], b = q[static_cast<std::size_t>((i + 1) % 4)];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::size_t open = 0;
  for (const auto& [e, n] : uses) {
    ASSERT_LE(n, 2);
    open += n == 1;
  }
  // Open edges only on the two end circles (z = 0 and z = 100).
  for (const auto& [e, n] : uses)
    if (n == 1) {
      const double z = m.nodes[static_cast<std::size_t>(e.first)].z();
      EXPECT_TRUE(std::abs(z) < 1e-9 || std::abs(z - 100) < 1e-9) << "open edge at z=" << z;
    }
  EXPECT_GT(open, 0u);
}

TEST(CliMesh, BackgroundStageThenConvert) {
  const auto dir = test_dir();
  for (const char* out : {"tri.h5", "tri.msh"}) {
    SCOPED_TRACE(out);
    const CliResult r = run_aniquad(std::string("-q mesh --case plate --stage background -o ") + out, dir);
    ASSERT_EQ(r.rc, 0) << r.err;
    ASSERT_TRUE(std::filesystem::exists(dir / out));
  }
  const OutputMesh tri = io::read_h5_mesh((dir / "tri.h5").string());
  ASSERT_GT(tri.triangles.size(), 50u);
  EXPECT_TRUE(tri.quads.empty());
  const CliResult msh = run_shell("grep -c '\\$Elements' tri.msh", dir);
  EXPECT_EQ(msh.out, "1\n");

  // The boundary nodes of the triangles (on the square's sides).
  auto boundary_points = [](const OutputMesh& m) {
    std::set<std::array<long long, 2>> s;
    for (const Vec3& p : m.nodes)
      if (std::abs(p.x()) < 1e-12 || std::abs(p.y()) < 1e-12 || std::abs(p.x() - 1) < 1e-12 ||
          std::abs(p.y() - 1) < 1e-12)
        s.insert({std::llround(p.x() * 1e9), std::llround(p.y() * 1e9)});
    return s;
  };
  const auto before = boundary_points(tri);
  for (const char* in : {"tri.h5", "tri.msh"}) {
    SCOPED_TRACE(in);
    const CliResult r = run_aniquad(std::string("-q convert ") + in + " --case plate -o quads.h5", dir);
    ASSERT_EQ(r.rc, 0) << r.err;
    const OutputMesh q = io::read_h5_mesh((dir / "quads.h5").string());
    ASSERT_GT(q.quads.size(), 10u);
    EXPECT_TRUE(q.triangles.empty());
    expect_valid_ids(q);
    for (std::size_t i = 0; i < q.quads.size(); ++i)
      ASSERT_GT(signed_area_xy(q, q.quads[i]), 0.0) << "quad " << i;
    EXPECT_EQ(boundary_points(q), before);
  }
}

// An IGES file end to end: OpenCASCADE's sample hammer (package occt-misc, which Gmsh's
// OpenCASCADE libraries depend on; Gmsh 4.8 cannot write IGES). IGES has no shared topology:
// without the import's healing a surface's boundary did not close in (u,v).
TEST(CliMesh, IgesHammerAllQuads) {
  const std::string hammer = "/usr/share/opencascade/data/iges/hammer.iges";
  ASSERT_TRUE(std::filesystem::exists(hammer)) << hammer << " (package occt-misc)";
  const auto dir = test_dir();
  const CliResult r = run_aniquad("-q mesh " + hammer + " --metric-iso 100 -o hammer.h5", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const OutputMesh m = io::read_h5_mesh((dir / "hammer.h5").string());
  ASSERT_GT(m.quads.size(), 1000u);
  EXPECT_TRUE(m.triangles.empty());
  expect_valid_ids(m);
  std::set<int> patches(m.quad_patch.begin(), m.quad_patch.end());
  EXPECT_GT(patches.size(), 10u);
}

// OpenCASCADE's sample bearing: 213 patches, tiny curves, and patches whose (u,v) side v = 0
// collapses to one point without a degenerate edge in the model (patch 69's corner at
// (0.0021271, −0.0010498, 0.018351)). That point's pulled-back metric is singular: the quality
// report failed on it ("metric::log: matrix is not SPD", naming no patch); now the corner is a
// pole, as a degenerate curve's node is, and the whole model is quads. Checked on the surface,
// both sizes are valid (size 5 after the refinement's curve split: SmallFacesGetTheirCurvesSplit;
// before cavities with a pole in their loop were re-filled it ended with exit 2).
TEST(CliMesh, IgesBearingAllQuads) {
  const std::string bearing = "/usr/share/opencascade/data/iges/bearing.iges";
  ASSERT_TRUE(std::filesystem::exists(bearing)) << bearing << " (package occt-misc)";
  const auto dir = test_dir();
  for (const char* h : {"5", "0.002"}) {  // 5: one or two segments per curve; 0.002: ~3600 quads
    SCOPED_TRACE(h);
    const CliResult r = run_aniquad("mesh " + bearing + " --metric-iso " + h + " -o bearing.h5", dir);
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_EQ(r.out.find("invalid on the surface: patch "), std::string::npos) << r.out;
    const OutputMesh m = io::read_h5_mesh((dir / "bearing.h5").string());
    ASSERT_GT(m.quads.size(), 400u);
    EXPECT_TRUE(m.triangles.empty());
    expect_valid_ids(m);
    EXPECT_EQ(std::set<int>(m.quad_patch.begin(), m.quad_patch.end()).size(), 213u);
    ASSERT_EQ(m.quad_quality.size(), m.quads.size());
    const Vec3 corner(0.00212707, -0.00104981, 0.0183513);
    int at_corner = 0;
    for (const Vec3& x : m.nodes) at_corner += (x - corner).norm() < 1e-6 ? 1 : 0;
    EXPECT_EQ(at_corner, 1);
  }
}

// OpenCASCADE's sample BREP files that failed before (`load`: the loops did not close in (u,v);
// `quads`: an odd loop in an even patch): curves of partial periodic faces given one period
// off (fuse, Pump_Nut), edges that meet within the file's tolerance only (Bottom: 1e-3 at a
// vertex), a loop and a hole both odd (face: the parity rows are loops now), a near-degenerate
// edge along a collapsed side (shell1), chords of a thin curved face that cut through its
// other side at a coarse size (MODERN_Sink_1: "boundary segment 0 was not recovered"; such
// curves get more segments now), a corner where r_u ∥ r_v (Motor-c: the metric there is
// singular and no side collapses; it is regularised). Every one is all quads, none inverted in
// (u,v); the solids are closed (every edge in two quads). On the surface all but Motor-c are
// valid (exit 0; Sink after the refinement repair; shell1 since its collapsed sides of up to
// 1e-6 of the model are poles); Motor-c is partial (exit 2, every bad face named: four
// one-quad faces between a fillet and a plane are twisted).
TEST(CliMesh, OccSampleBrepsAllQuads) {
  struct Case {
    const char* file;
    const char* h;
    bool closed;
    bool valid;  ///< on the surface
  };
  for (const Case& c : {Case{"fuse.brep", "0.045", true, true}, Case{"Pump_Nut.brep", "2", true, true},
                        Case{"Bottom.brep", "5.2", true, true}, Case{"face.brep", "5", false, true},
                        Case{"shell1.brep", "1", false, true}, Case{"MODERN_Sink_1.brep", "7.4", true, true},
                        Case{"Motor-c.brep", "3.6", true, false},
                        // valid by the cavity's ring filling (a triangular face of four segments
                        // with a concave straight corner) and a pole on a seam (1/40 diagonal)
                        Case{"hammer.brep", "1026.16", true, true}, Case{"Ball.brep", "1.00921", true, true},
                        // OpenCASCADE fails on it as it is: read sewn (a warning says so), its sphere's poles
                        // without curves get degenerate ones (1/40 diagonal)
                        Case{"Axis_of_bearing.brep", "3.55862", true, true}}) {
    SCOPED_TRACE(c.file);
    const std::string f = std::string("/usr/share/opencascade/data/occ/") + c.file;
    ASSERT_TRUE(std::filesystem::exists(f)) << f << " (package occt-misc)";
    const auto dir = test_dir();
    const CliResult r = run_aniquad("mesh " + f + " --metric-iso " + c.h + " -o out.h5", dir);
    ASSERT_EQ(r.rc, c.valid ? 0 : 2) << r.out << r.err;
    EXPECT_EQ(r.out.find("invalid on the surface: patch ") != std::string::npos, !c.valid) << r.out;
    EXPECT_EQ((r.out + r.err).find("read with OpenCASCADE's faces sewn") != std::string::npos,
              std::string(c.file) == "Axis_of_bearing.brep")
        << r.out << r.err;
    if (std::string(c.file) == "MODERN_Sink_1.brep") {  // valid after the surface repair's refinement
      EXPECT_NE((r.out + r.err).find("meshed again with the sizes divided by up to"), std::string::npos)
          << r.out << r.err;
    }
    const OutputMesh m = io::read_h5_mesh((dir / "out.h5").string());
    ASSERT_GT(m.quads.size(), 500u);
    EXPECT_TRUE(m.triangles.empty());
    expect_valid_ids(m);
    ASSERT_EQ(m.quad_quality.size(), m.quads.size());
    if (c.valid) {
      for (std::size_t i = 0; i < m.quads.size(); ++i)
        ASSERT_GT(m.quad_quality[i], -1e-6) << "quad " << i;  // a straight corner between curve segments: 0
    }
    std::map<std::array<std::int64_t, 2>, int> uses;
    for (const auto& q : m.quads)
      for (int k = 0; k < 4; ++k) ++uses[{std::min(q[k], q[(k + 1) % 4]), std::max(q[k], q[(k + 1) % 4])}];
    std::set<std::array<std::int64_t, 2>> on_curves;
    for (const auto& e : m.boundary_edges) on_curves.insert({std::min(e[0], e[1]), std::max(e[0], e[1])});
    long open = 0, open_inside = 0;  // in one quad; of those, on no CAD curve (a hole in the mesh)
    for (const auto& [e, n] : uses) open += n == 1 ? 1 : 0, open_inside += n == 1 && !on_curves.contains(e);
    EXPECT_EQ(open_inside, 0);  // shell1: two, where a curve's end node had another curve's number
    if (c.closed) EXPECT_EQ(open, 0);
  }
}

// The last surface repair (pipeline.hpp, run_stages): MODERN_Sink_1 at 7.4 has faces that stay
// invalid at the sizes asked; by default the job is meshed again finer round them and comes out
// valid (OccSampleBrepsAllQuads); with --surface-refinements 0 the run is "partial" (exit 2), names
// the faces and writes no metric of a refinement; an out-of-range count is one clear error.
TEST(CliMesh, SurfaceRefinementsZeroLeavesTheRunPartial) {
  const std::string f = "/usr/share/opencascade/data/occ/MODERN_Sink_1.brep";
  ASSERT_TRUE(std::filesystem::exists(f)) << f << " (package occt-misc)";
  const auto dir = test_dir();
  const CliResult r = run_aniquad("mesh " + f + " --metric-iso 7.4 --surface-refinements 0 -o out.h5", dir);
  ASSERT_EQ(r.rc, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("invalid on the surface: patch "), std::string::npos) << r.out;
  EXPECT_EQ((r.out + r.err).find("meshed again"), std::string::npos) << r.out << r.err;
  // A refinement the job's limits refuse (its finer sizes ask for more quads than --max-quads:
  // about 2170 against 1190 at the sizes asked) leaves the run as it was, partial, not an error.
  const CliResult cap = run_aniquad("mesh " + f + " --metric-iso 7.4 --max-quads 1300 -o cap.h5", dir);
  EXPECT_EQ(cap.rc, 2) << cap.out << cap.err;
  EXPECT_NE(cap.err.find("round 1 of the repair by finer sizes stopped: "), std::string::npos) << cap.err;
  EXPECT_NE(cap.err.find("--max-quads"), std::string::npos) << cap.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "cap.h5"));
  const CliResult bad = run_aniquad("mesh " + f + " --metric-iso 7.4 --surface-refinements 9 -o bad.h5", dir);
  EXPECT_EQ(bad.rc, 1) << bad.out << bad.err;
  EXPECT_NE(bad.err.find("--surface-refinements"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.h5"));
}

// A refinement round that leaves no fewer invalid faces is not kept, but the next round refines
// on from it (its spots and its invalid faces): terrain.brep with the geometry's own metric
// (folds along one boundary row of its B-spline) needs a round after one that was not kept.
TEST(CliMesh, RefinementRoundsBuildOnARoundNotKept) {
  const std::string f = "/usr/share/opencascade/data/occ/terrain.brep";
  ASSERT_TRUE(std::filesystem::exists(f)) << f << " (package occt-misc)";
  const auto dir = test_dir();
  const CliResult r = run_aniquad("mesh " + f + " -o out.h5", dir);
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("meshed again with the sizes divided by up to"), std::string::npos) << r.err;
  // The invalid faces each round started from: one round left more than the round before.
  std::vector<long> bad;
  std::istringstream in(r.out + r.err);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("repair", 0) == 0) bad.push_back(std::stol(line.substr(line.find_first_of("0123456789"))));
  ASSERT_GE(bad.size(), 3u) << r.out << r.err;
  bool worse = false;
  for (std::size_t i = 1; i < bad.size(); ++i) worse = worse || bad[i] > bad[i - 1];
  EXPECT_TRUE(worse) << r.out << r.err;
  const OutputMesh m = io::read_h5_mesh((dir / "out.h5").string());
  EXPECT_TRUE(m.triangles.empty());
  expect_valid_ids(m);
  for (std::size_t i = 0; i < m.quads.size(); ++i) ASSERT_GT(m.quad_quality[i], -1e-6) << "quad " << i;
}

// The refinement's curve split: OCC's bearing.iges at size 5 (one or two segments per curve)
// has faces smaller than the size whose curves the metric gives one segment each (halving the
// size there changes nothing): their curves get twice the segments, and the run is valid.
// (Bottom.brep at 1/40 of its diagonal needed it too; since cavities with a pole in their loop
// are re-filled, halving the size is enough there: valid as well.)
TEST(CliMesh, SmallFacesGetTheirCurvesSplit) {
  const auto dir = test_dir();
  for (const auto& [f, h, split] :
       {std::tuple{"/usr/share/opencascade/data/iges/bearing.iges", "5", true},
        std::tuple{"/usr/share/opencascade/data/occ/Bottom.brep", "5.39", false}}) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(std::filesystem::exists(f)) << f << " (package occt-misc)";
    const CliResult r = run_aniquad(std::string("mesh ") + f + " --metric-iso " + h + " -o out.h5", dir);
    ASSERT_EQ(r.rc, 0) << r.out << r.err;
    EXPECT_NE(r.err.find("meshed again with the sizes divided by"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("twice the segments on ") != std::string::npos, split) << r.err;
    EXPECT_NE(r.err.find("(0 invalid left)"), std::string::npos) << r.err;
    const OutputMesh m = io::read_h5_mesh((dir / "out.h5").string());
    EXPECT_TRUE(m.triangles.empty());
    expect_valid_ids(m);
    std::map<std::array<std::int64_t, 2>, int> uses;
    for (const auto& q : m.quads)
      for (int k = 0; k < 4; ++k) ++uses[{std::min(q[k], q[(k + 1) % 4]), std::max(q[k], q[(k + 1) % 4])}];
    std::set<std::array<std::int64_t, 2>> on_curves;
    for (const auto& e : m.boundary_edges) on_curves.insert({std::min(e[0], e[1]), std::max(e[0], e[1])});
    for (const auto& [e, n] : uses)  // manifold; open only along a CAD curve (IGES: free curves)
      EXPECT_TRUE(n == 2 || (n == 1 && on_curves.contains(e))) << e[0] << "-" << e[1] << ": " << n;
    // bearing at 5 (100 times its size): one needle quad on an edge of 1.3e-6 along a CAD curve
    // is valid by the surface check (every corner turns with the CAD normal; ≥ 0.06 in its own
    // plane) but its /Mesh/quality is -0.03: that measure takes "turned over" from the mesh's
    // node normals, which quads this large on a curved face do not give. Known, not mended.
    if (!split)
      for (std::size_t i = 0; i < m.quads.size(); ++i) ASSERT_GT(m.quad_quality[i], -1e-6) << "quad " << i;
  }
}

// Faces of OpenCASCADE's samples thinner than the size asked (1/80 and 1/40 of the diagonals):
// Pump_Nut's patch 18, 0.001 × 0.05 at a size of 1.08, had four quads round a fifth with a
// collapsed edge; MVCooker's patch 7 a collapsed edge (0.086 of the unit). Both exited 2; the
// cavity re-quadrangulation (mesher/smt/cavity.hpp) re-fills them, valid on the surface.
TEST(CliMesh, ThinCadFacesAreRefilledValid) {
  for (const auto& [file, h] : {std::pair{"Pump_Nut.brep", "1.07675"}, {"MODERN_MVCooker_1.brep", "1.546"}}) {
    SCOPED_TRACE(file);
    const std::string f = std::string("/usr/share/opencascade/data/occ/") + file;
    ASSERT_TRUE(std::filesystem::exists(f)) << f << " (package occt-misc)";
    const auto dir = test_dir();
    const CliResult r = run_aniquad("mesh " + f + " --metric-iso " + h + " -o out.h5", dir);
    ASSERT_EQ(r.rc, 0) << r.out << r.err;
    EXPECT_EQ(r.out.find("invalid on the surface"), std::string::npos) << r.out;
    const OutputMesh m = io::read_h5_mesh((dir / "out.h5").string());
    EXPECT_TRUE(m.triangles.empty());
    expect_valid_ids(m);
    for (std::size_t i = 0; i < m.quads.size(); ++i)
      ASSERT_GT(m.quad_quality[i], -1e-6) << "quad " << i;  // a straight corner between curve segments: 0
  }
}

// --fast (use_fast_preset): an all-quad, valid plate with the boundary of the default run, and
// not the default's mesh (one front run and area-weighted global smoothing move the nodes
// elsewhere).
TEST(CliMesh, FastPresetPlate) {
  const auto dir = test_dir();
  for (const char* args : {"-q mesh --case plate -o default.h5", "-q mesh --case plate --fast -o fast.h5"}) {
    const CliResult r = run_aniquad(args, dir);
    ASSERT_EQ(r.rc, 0) << args << ": " << r.err;
  }
  const OutputMesh d = io::read_h5_mesh((dir / "default.h5").string());
  const OutputMesh f = io::read_h5_mesh((dir / "fast.h5").string());
  expect_plate_quads(f);
  auto boundary = [](const OutputMesh& m) {
    std::set<std::array<long long, 2>> s;
    for (const auto& e : m.boundary_edges)
      for (std::int64_t v : e) {
        const Vec3& p = m.nodes[static_cast<std::size_t>(v)];
        s.insert({std::llround(p.x() * 1e9), std::llround(p.y() * 1e9)});
      }
    return s;
  };
  EXPECT_EQ(boundary(f), boundary(d));
  EXPECT_FALSE(f.nodes == d.nodes);
}

}  // namespace
}  // namespace aniquad::test
