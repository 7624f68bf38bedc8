// Validity on the surface, end to end: closed surfaces with poles, apexes and seams (written as
// OpenCASCADE .geo files here) either mesh valid on the surface with exit 0, or end with exit 2
// naming each bad face; never exit 0 with a folded, duplicate or collapsed quad.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "io/read_mesh.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/core/metric.hpp"
#include "tests/fe_bridge/cli_util.hpp"

namespace aniquad {
namespace {
using namespace test;

const std::map<std::string, std::string>& families() {
  static const std::map<std::string, std::string> f{
      {"sphere", "Sphere(1) = {0, 0, 0, 1};"},
      {"ellipsoid", "Sphere(1) = {0, 0, 0, 1};\nDilate {{0, 0, 0}, {1, 0.6, 0.4}} { Volume{1}; }"},
      {"cone", "Cone(1) = {0, 0, 0, 0, 0, 1.5, 1, 0};"},
      {"torus", "Torus(1) = {0, 0, 0, 2, 0.5};"},
      {"hemisphere", "Sphere(1) = {0, 0, 0, 1, 0, Pi/2};"},
      {"capped_cylinder", "Cylinder(1) = {0, 0, 0, 0, 0, 2, 0.5};"}};
  return f;
}

std::string write_geo(const std::filesystem::path& dir, const std::string& name) {
  const auto p = dir / (name + ".geo");
  std::ofstream(p) << "SetFactory(\"OpenCASCADE\");\n" << families().at(name) << "\n";
  return p.string();
}

// Every edge of the file's quads is used by two quads in opposite directions (a closed solid),
// no two quads have the same nodes, no interior node has two quads.
void expect_closed_manifold(const OutputMesh& m) {
  std::map<std::pair<std::int64_t, std::int64_t>, int> dir;  // (a, b) → uses a→b
  std::set<std::array<std::int64_t, 4>> seen;
  std::map<std::int64_t, int> faces_at;
  for (const auto& q : m.quads) {
    std::array<std::int64_t, 4> k = q;
    std::sort(k.begin(), k.end());
    EXPECT_TRUE(seen.insert(k).second) << "duplicate quad";
    for (int i = 0; i < 4; ++i) {
      ++dir[{q[i], q[(i + 1) % 4]}];
      ++faces_at[q[i]];
    }
  }
  for (const auto& [e, n] : dir) {
    EXPECT_EQ(n, 1) << "edge " << e.first << "-" << e.second << " twice in one direction";
    EXPECT_EQ(dir.count({e.second, e.first}), 1u) << "open edge " << e.first << "-" << e.second;
  }
  for (const auto& [v, n] : faces_at) EXPECT_GT(n, 2) << "doublet at node " << v;
}

struct SurfaceRun {
  std::string family;
  std::string metric;  // the metric options
  bool valid;          // as measured: the others end with exit 2 and their bad faces named
};

// Each family at four sizes, from about six segments round its smallest circle (the torus tube
// at 0.5) to fine, and
// with two anisotropic constant metrics (sizes 0.25 / 0.5 / 0.125 and half that along x, y, z):
// all valid; one run without the last repair is partial, named and said in every output form.
TEST(CliSurface, ClosedSurfacesAreValidOrPartialNeverSilent) {
  const auto dir = test_dir();
  std::vector<SurfaceRun> runs;
  for (const auto& [family, geo] : families())
    for (const char* m : {"--metric-iso 0.5", "--metric-iso 0.25", "--metric-iso 0.12", "--metric-iso 0.06",
                          "--metric-const 16,4,64,0,0,0", "--metric-const 64,16,256,0,0,0"})
      runs.push_back({family, m, true});
  // The cone under the stronger anisotropy folds at its apex at the sizes asked; the repair's
  // refinement makes it valid in its fourth round. Without the refinement it ends partial.
  runs.push_back({"cone", "--metric-const 64,16,256,0,0,0 --surface-refinements 0", false});
  for (const SurfaceRun& r : runs) {
    SCOPED_TRACE(r.family + " " + r.metric);
    const std::string geo = write_geo(dir, r.family);
    const CliResult c = run_aniquad("mesh " + geo + " " + r.metric + " -o out.h5", dir);
    if (r.valid) {
      ASSERT_EQ(c.rc, 0) << c.out << c.err;
      EXPECT_EQ(c.out.find("invalid on the surface"), std::string::npos);
      expect_closed_manifold(io::read_h5_mesh((dir / "out.h5").string()));
    } else {
      ASSERT_EQ(c.rc, 2) << c.out << c.err;
      EXPECT_NE(c.out.find("PARTIAL: patch 1: "), std::string::npos) << c.out;
      EXPECT_NE(c.out.find("invalid on the surface: patch 1 face "), std::string::npos) << c.out;
      const CliResult j = run_aniquad("--json mesh " + geo + " " + r.metric + " -o out.h5", dir);
      ASSERT_EQ(j.rc, 2);
      const nlohmann::json rep = nlohmann::json::parse(j.out);
      EXPECT_EQ(rep["status"], "partial");
      ASSERT_FALSE(rep["invalid_on_surface"].empty());
      EXPECT_EQ(rep["invalid_on_surface"][0]["patch"], 1);
      // --quiet still says why the exit is 2, on stderr.
      const CliResult q = run_aniquad("-q mesh " + geo + " " + r.metric + " -o out.h5", dir);
      ASSERT_EQ(q.rc, 2);
      EXPECT_EQ(q.out, "");
      EXPECT_EQ(q.err.rfind("PARTIAL: patch 1: ", 0), 0u) << q.err;
    }
  }
}

// The bench behind the README's surface figures: its families (the corpus is the slow part)
// report every run, none silent, all valid (the cone under the stronger anisotropy by the
// repair's fourth round); with two rounds that cone is the one partial; its
// --surface-refinements is the mesh option's, with its range.
TEST(CliSurface, BenchSurfacesFamiliesNoneSilent) {
  const auto dir = test_dir();
  for (const int rounds : {-1, 2}) {  // the default (4), then two rounds
    SCOPED_TRACE(rounds);
    const CliResult r =
        run_aniquad("--json bench --surfaces --corpus none" +
                        (rounds < 0 ? std::string() : " --surface-refinements " + std::to_string(rounds)),
                    dir);
    ASSERT_EQ(r.rc, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["runs"].size(), 36u);
    int valid = 0;
    for (const auto& run : j["runs"]) {
      EXPECT_FALSE(run["silent"].get<bool>()) << run.dump();
      if (run["status"] == "valid") {
        ++valid;
        EXPECT_TRUE(run["watertight"].get<bool>()) << run.dump();
        EXPECT_GT(run["min_sj"].get<double>(), 0.0) << run.dump();
      } else {
        EXPECT_EQ(run["status"], "partial") << run.dump();
        EXPECT_EQ(run["case"], "cone") << run.dump();
        EXPECT_EQ(run["size"], "M 64,16,256") << run.dump();
      }
    }
    EXPECT_EQ(valid, rounds < 0 ? 36 : 35);
  }
  const CliResult bad = run_aniquad("bench --surfaces --corpus none --surface-refinements 9", dir);
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.err.find("--surface-refinements"), std::string::npos) << bad.err;
}

// Quality as distributions: every pipeline on every perturbed parameter set, each parameter
// within ±4 % of the case's default, aniquad all-quad and uninverted everywhere, the summary's
// worst ≤ mean ≤ best; the same figures twice (deterministic).
TEST(CliBench, DistributionsOverPerturbedInputs) {
  const auto dir = test_dir();
  const CliResult r = run_aniquad("--json bench --distributions --samples 3 --case nozzle wing", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out)["distributions"];
  ASSERT_EQ(j["cases"].size(), 2u);
  for (const auto& c : j["cases"]) {
    ASSERT_EQ(c["params"].size(), 3u);
    const auto defaults = aniquad::case_parameters(c["case"].get<std::string>());
    for (const auto& p : c["params"])
      for (const auto& [k, v] : p.items())
        EXPECT_LE(std::abs(v.get<double>() / defaults.at(k) - 1.0), 0.04 + 1e-12) << c["case"] << " " << k;
    EXPECT_NE(c["params"][0]["scale"], c["params"][2]["scale"]);
    ASSERT_EQ(c["methods"].size(), 5u);
    EXPECT_EQ(c["methods"][0]["method"], "aniquad");
    for (const auto& m : c["methods"]) {
      ASSERT_EQ(m["samples"].size(), 3u);
      for (const auto& s : m["samples"]) {
        EXPECT_TRUE(s["ran"].get<bool>()) << m["method"] << s.dump();
        EXPECT_GT(s["quads"].get<long>(), 0);
        if (m["method"] == "aniquad") {
          EXPECT_EQ(s["triangles"], 0);
          EXPECT_EQ(s["inverted"], 0);
          EXPECT_GT(s["min_sj"].get<double>(), 0.3);
        }
      }
      for (const char* key : {"unit_edges", "angles_45_135", "min_sj"}) {
        const auto& f = m["summary"][key];
        EXPECT_LE(f["worst"].get<double>(), f["mean"].get<double>()) << key;
        EXPECT_LE(f["mean"].get<double>(), f["best"].get<double>()) << key;
      }
    }
  }
  EXPECT_EQ(run_aniquad("--json bench --distributions --samples 3 --case nozzle wing", dir).out, r.out);
  const CliResult table = run_aniquad("bench --distributions --samples 2 --case nozzle", dir);
  ASSERT_EQ(table.rc, 0) << table.err;
  EXPECT_NE(table.out.find("gmsh-blossom+sub"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("aniquad against the best Gmsh pipeline"), std::string::npos) << table.out;
}

// The sphere at 0.1 had two quads on the same four nodes at each pole (one folded), edges in
// four quads and doublets, and exited 0: now a fan of quads round each pole.
TEST(CliSurface, SpherePolesGetAFanOfQuads) {
  const auto dir = test_dir();
  const CliResult c = run_aniquad("mesh " + write_geo(dir, "sphere") + " --metric-iso 0.1 -o s.h5", dir);
  ASSERT_EQ(c.rc, 0) << c.out << c.err;
  const OutputMesh m = io::read_h5_mesh((dir / "s.h5").string());
  expect_closed_manifold(m);
  // Each pole (the CAD points of the sphere's degenerate curves, at z = ±1) has 3 or more quads.
  for (const double z : {1.0, -1.0}) {
    std::int64_t pole = -1;
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      if (std::abs(m.nodes[i].z() - z) < 1e-9) pole = static_cast<std::int64_t>(i);
    ASSERT_GE(pole, 0);
    int n = 0;
    for (const auto& q : m.quads) n += std::count(q.begin(), q.end(), pole) > 0 ? 1 : 0;
    EXPECT_GE(n, 3) << "pole at z = " << z;
  }
}

// Distance of each quad edge's midpoint from the unit sphere (the chord's sagitta), sorted.
std::vector<double> sagittas(const OutputMesh& m) {
  std::vector<double> d;
  for (const auto& q : m.quads)
    for (int i = 0; i < 4; ++i) {
      const Vec3 mid =
          0.5 * (m.nodes[static_cast<std::size_t>(q[i])] + m.nodes[static_cast<std::size_t>(q[(i + 1) % 4])]);
      d.push_back(std::abs(1.0 - mid.norm()));
    }
  std::sort(d.begin(), d.end());
  return d;
}

// A CAD file with no metric gets the geometry's own: sizes from curvature under a chord
// tolerance (--hausd D), so the quads' chords stay within a few D of the surface; a smaller D
// gives more quads; with another metric the two are intersected; bad values are refused.
TEST(CliGeometryMetric, SphereFollowsTheChordTolerance) {
  const auto dir = test_dir();
  const std::string geo = write_geo(dir, "sphere");
  const CliResult none = run_aniquad("mesh " + geo + " -o a.h5", dir);
  ASSERT_EQ(none.rc, 0) << none.out << none.err;
  EXPECT_NE(none.err.find("metric: PointMetricField 'geometry: hausd"), std::string::npos) << none.err;
  long n_quads[2] = {0, 0};
  int k = 0;
  for (const double D : {0.002, 0.0005}) {
    SCOPED_TRACE(D);
    const CliResult r = run_aniquad("mesh " + geo + " --hausd " + std::to_string(D) + " -o b.h5", dir);
    ASSERT_EQ(r.rc, 0) << r.out << r.err;
    const OutputMesh m = io::read_h5_mesh((dir / "b.h5").string());
    expect_closed_manifold(m);
    // The metric: both tangent sizes √(8 D / κ) everywhere (κ = 1, below h_max = diagonal / 20).
    ASSERT_EQ(m.node_metric.size(), m.nodes.size());
    for (const auto& v : m.node_metric) {
      const Eigen::SelfAdjointEigenSolver<Mat3> es(metric::from_voigt(v));
      for (int i = 1; i < 3; ++i)
        EXPECT_NEAR(1.0 / std::sqrt(es.eigenvalues()(i)), std::sqrt(8 * D), 0.02 * std::sqrt(8 * D));
    }
    // The chords: as far from the sphere as the quads' metric edge lengths allow (D at length
    // 1, 4 D at length 2). The SMT leaves a few edges up to 4 units long next to the poles (as
    // with an isotropic metric of the same size): the tail is not bounded here.
    const std::vector<double> s = sagittas(m);
    EXPECT_LE(s[s.size() / 2], 1.3 * D);
    EXPECT_LE(s[static_cast<std::size_t>(0.95 * static_cast<double>(s.size() - 1))], 6.0 * D);
    n_quads[k++] = static_cast<long>(m.quads.size());
  }
  EXPECT_GT(n_quads[1], 3 * n_quads[0]);  // sizes ∝ √D: four times the quads for D / 4
  const CliResult both = run_aniquad("mesh " + geo + " --hausd 0.002 --metric-iso 0.05 -o c.h5", dir);
  ASSERT_EQ(both.rc, 0) << both.out << both.err;
  EXPECT_GT(io::read_h5_mesh((dir / "c.h5").string()).quads.size(), static_cast<std::size_t>(2 * n_quads[0]));
  for (const char* bad : {"nan", "-1", "inf"}) {
    const CliResult r = run_aniquad("mesh " + geo + " --hausd " + bad + " -o d.h5", dir);
    EXPECT_EQ(r.rc, 1) << bad;
    EXPECT_NE(r.err.find("--hausd"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "d.h5")) << bad;
  }
}

// Thin features: a strip 10 long and 0.05 wide, narrower than the geometry metric's largest
// size (0.5): the metric across it is the width (so no quad spans it with a size it does not
// fit), along it the largest size; the quads are unit quads of that metric.
TEST(CliGeometryMetric, ThinStripGetsItsWidthAcross) {
  const auto dir = test_dir();
  const auto geo = dir / "strip.geo";
  std::ofstream(geo) << "SetFactory(\"OpenCASCADE\");\nRectangle(1) = {0, 0, 0, 10, 0.05};\n";
  const CliResult r = run_aniquad("--json mesh " + geo.string() + " -o s.h5", dir);
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const OutputMesh m = io::read_h5_mesh((dir / "s.h5").string());
  ASSERT_EQ(m.node_metric.size(), m.nodes.size());
  for (const auto& v : m.node_metric) {
    const Mat3 M = metric::from_voigt(v);
    EXPECT_LE(1.0 / std::sqrt(M(1, 1)), 1.3 * 0.05);   // across: the width (graded between samples)
    EXPECT_NEAR(1.0 / std::sqrt(M(0, 0)), 0.5, 0.01);  // along: h_max = diagonal / 20
  }
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["quality"]["total"]["metric_edge_length"]["fraction_in_sqrt2"].get<double>(), 0.9);
}

}  // namespace
}  // namespace aniquad
