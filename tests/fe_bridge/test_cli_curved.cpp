// `aniquad convert` and `aniquad quality` on curved patches (through the CAD (u,v) of a case),
// and the progress lines of long runs (per stage and patch, on stderr, --quiet, --json).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>

#include "io/read_mesh.hpp"
#include "tests/fe_bridge/cli_util.hpp"

namespace aniquad::test {
namespace {

using Edge = std::pair<std::int64_t, std::int64_t>;

/// How many faces use each edge.
std::map<Edge, int> edge_uses(const OutputMesh& m) {
  std::map<Edge, int> uses;
  auto add = [&](const auto& f) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::int64_t a = f[i], b = f[(i + 1) % f.size()];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  };
  for (const auto& q : m.quads) add(q);
  for (const auto& t : m.triangles) add(t);
  return uses;
}

/// The coordinates (rounded to 1e-9) of the nodes on open edges (used by one face).
std::set<std::array<long long, 3>> open_nodes(const OutputMesh& m) {
  std::set<std::array<long long, 3>> s;
  for (const auto& [e, n] : edge_uses(m))
    if (n == 1)
      for (std::int64_t v : {e.first, e.second}) {
        const Vec3& p = m.nodes[static_cast<std::size_t>(v)];
        s.insert({std::llround(p.x() * 1e9), std::llround(p.y() * 1e9), std::llround(p.z() * 1e9)});
      }
  return s;
}

/// Checks an all-quad, conforming mesh whose quads face away from the z axis with positive
/// area, every node on the surface of revolution of radius `radius(z)`.
void expect_on_revolution(const OutputMesh& m, double (*radius)(double), double tol) {
  ASSERT_GT(m.quads.size(), 20u);
  EXPECT_TRUE(m.triangles.empty());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const Vec3& p = m.nodes[i];
    ASSERT_NEAR(std::hypot(p.x(), p.y()), radius(p.z()), tol) << "node " << i << " z " << p.z();
  }
  for (std::size_t q = 0; q < m.quads.size(); ++q) {
    auto P = [&](int i) {
      return m.nodes[static_cast<std::size_t>(m.quads[q][static_cast<std::size_t>(i)])];
    };
    const Vec3 area = 0.5 * (P(2) - P(0)).cross(P(3) - P(1));
    const Vec3 c = 0.25 * (P(0) + P(1) + P(2) + P(3));
    ASSERT_GT(area.norm(), 0.0) << "quad " << q;
    ASSERT_GT(area.dot(Vec3(c.x(), c.y(), 0.0)), 0.0) << "quad " << q << " faces the axis";
  }
  for (const auto& [e, n] : edge_uses(m)) ASSERT_LE(n, 2) << "edge " << e.first << "-" << e.second;
}

double cylinder_radius(double) {
  return 1.0;
}

double nozzle_radius(double z) {
  return z <= 30 ? 20.0 : z >= 60 ? 10.0 : 20.0 - (z - 30.0) / 3.0;
}

TEST(CliConvertCurved, CylinderTrianglesThroughCadUv) {
  const auto dir = test_dir();
  ASSERT_EQ(
      run_in_process({"-q", "mesh", "--case", "cylinder", "--stage", "background", "-o", "t.msh"}, dir).rc,
      0);
  ASSERT_EQ(
      run_in_process({"-q", "mesh", "--case", "cylinder", "--stage", "background", "-o", "t.h5"}, dir).rc, 0);
  const OutputMesh tri = io::read_h5_mesh((dir / "t.h5").string());
  const CliResult r = run_in_process({"-q", "convert", "t.msh", "--case", "cylinder", "-o", "q.h5"}, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const OutputMesh q = io::read_h5_mesh((dir / "q.h5").string());
  expect_on_revolution(q, cylinder_radius, 1e-9);
  // On the quarter: θ in [0, π/2], z in [0, 2].
  for (const Vec3& p : q.nodes) {
    ASSERT_GE(std::atan2(p.y(), p.x()), -1e-9);
    ASSERT_LE(std::atan2(p.y(), p.x()), 0.5 * std::numbers::pi + 1e-9);
    ASSERT_TRUE(p.z() > -1e-9 && p.z() < 2 + 1e-9);
  }
  // The boundary nodes are the background's, untouched.
  EXPECT_EQ(open_nodes(q), open_nodes(tri));
  // Without the geometry the curved patch is refused, naming it and its deviation.
  const CliResult flat = run_in_process({"convert", "t.msh", "--metric-iso", "0.2", "-o", "f.h5"}, dir);
  EXPECT_EQ(flat.rc, 1);
  EXPECT_NE(flat.err.find("error: patch 1 is not planar (off its best-fit plane by 0.2"), std::string::npos)
      << flat.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "f.h5"));
}

TEST(CliConvertCurved, NozzleSeamsAndSharedCircles) {
  const auto dir = test_dir();
  ASSERT_EQ(
      run_in_process({"-q", "mesh", "--case", "nozzle", "--stage", "background", "-o", "t.msh"}, dir).rc, 0);
  ASSERT_EQ(run_in_process({"-q", "mesh", "--case", "nozzle", "--stage", "background", "-o", "t.h5"}, dir).rc,
            0);
  const OutputMesh tri = io::read_h5_mesh((dir / "t.h5").string());
  const CliResult r = run_in_process({"-q", "convert", "t.msh", "--case", "nozzle", "-o", "q.h5"}, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const OutputMesh q = io::read_h5_mesh((dir / "q.h5").string());
  expect_on_revolution(q, nozzle_radius, 1e-7);
  EXPECT_EQ(std::set<int>(q.quad_patch.begin(), q.quad_patch.end()), (std::set<int>{1, 2, 3}));
  // One closed surface across the seams and the shared circles: open edges only at the ends.
  for (const auto& [e, n] : edge_uses(q))
    if (n == 1) {
      const double z = q.nodes[static_cast<std::size_t>(e.first)].z();
      ASSERT_TRUE(std::abs(z) < 1e-9 || std::abs(z - 100) < 1e-9) << "open edge at z " << z;
    }
  EXPECT_EQ(open_nodes(q), open_nodes(tri));
  // The nodes on the seam (y = 0, x > 0) and on the circles are the background's.
  auto fixed = [](const OutputMesh& m) {
    std::set<std::array<long long, 3>> s;
    for (const Vec3& p : m.nodes)
      if ((std::abs(p.y()) < 1e-9 && p.x() > 0) || std::abs(p.z() - 30) < 1e-9 || std::abs(p.z() - 60) < 1e-9)
        s.insert({std::llround(p.x() * 1e6), std::llround(p.y() * 1e6), std::llround(p.z() * 1e6)});
    return s;
  };
  EXPECT_EQ(fixed(q), fixed(tri));
  EXPECT_GT(fixed(q).size(), 10u);
}

/// Every number of `got` equals `want`'s to a relative 1e-9 (counts exactly), same keys.
void expect_same_json(const nlohmann::json& got, const nlohmann::json& want, const std::string& path) {
  ASSERT_EQ(got.type(), want.type()) << path;
  if (want.is_object()) {
    ASSERT_EQ(got.size(), want.size()) << path;
    for (auto it = want.begin(); it != want.end(); ++it) {
      ASSERT_TRUE(got.contains(it.key())) << path << "/" << it.key();
      expect_same_json(got[it.key()], it.value(), path + "/" + it.key());
    }
  } else if (want.is_array()) {
    ASSERT_EQ(got.size(), want.size()) << path;
    for (std::size_t i = 0; i < want.size(); ++i)
      expect_same_json(got[i], want[i], path + "/" + std::to_string(i));
  } else if (want.is_number_float()) {
    EXPECT_NEAR(got.get<double>(), want.get<double>(), 1e-9 * std::max(1.0, std::abs(want.get<double>())))
        << path;
  } else {
    EXPECT_EQ(got, want) << path;
  }
}

// The mesh command's report is measured on the surface as `aniquad quality OUT.h5` measures the
// file (tangent planes, no geometry): the same figures. With the geometry `quality` measures in
// the CAD's (u,v): the same counts, the measures to first order in h·curvature (here h ≈ 0.1 to
// 0.2 on R = 1). The file's /Mesh/quality is the same measure, per quad.
TEST(CliQualityCurved, CylinderReportEqualsTheMeshCommands) {
  const auto dir = test_dir();
  ASSERT_EQ(run_in_process({"-q", "mesh", "--case", "cylinder", "--param", "c=0.7", "-o", "out.h5"}, dir).rc,
            0);
  const nlohmann::json want = nlohmann::json::parse(slurp(dir / "out.quality.json"));
  ASSERT_GT(want["total"]["counts"]["quads"].get<int>(), 50);
  const CliResult tp = run_in_process({"--json", "quality", "out.h5"}, dir);
  ASSERT_EQ(tp.rc, 0) << tp.err;
  expect_same_json(nlohmann::json::parse(tp.out), want, "");
  const CliResult r =
      run_in_process({"--json", "quality", "out.h5", "--case", "cylinder", "--param", "c=0.7"}, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::json t = nlohmann::json::parse(r.out)["total"];
  const nlohmann::json& w = want["total"];
  EXPECT_EQ(t["counts"], w["counts"]);
  auto near = [&](const char* a, const char* b, double tol) {
    EXPECT_NEAR(t[a][b].get<double>(), w[a][b].get<double>(), tol) << a << "/" << b;
  };
  near("metric_edge_length", "fraction_in_sqrt2", 0.03);
  near("metric_angle_deg", "fraction_quads_45_135", 0.03);
  near("scaled_jacobian", "mean", 0.01);
  // The worst element: in its own plane (the tangent measure) against the CAD's (u,v), h·κ ≈ 0.2.
  near("scaled_jacobian", "min", 0.04);
  EXPECT_NEAR(t["metric_edge_length"]["stats"]["mean"].get<double>(),
              w["metric_edge_length"]["stats"]["mean"].get<double>(), 0.01);
  EXPECT_NE(t["metric_edge_length"]["stats"]["mean"].get<double>(),
            w["metric_edge_length"]["stats"]["mean"].get<double>());  // not the same path by accident
  const OutputMesh m = io::read_h5_mesh((dir / "out.h5").string());
  ASSERT_EQ(m.quad_quality.size(), m.quads.size());
  const double lo = *std::min_element(m.quad_quality.begin(), m.quad_quality.end());
  EXPECT_NEAR(lo, w["scaled_jacobian"]["min"].get<double>(), 1e-12);
}

// A sphere's chart collapses at its poles: with the geometry its patch is measured in tangent
// planes too (in (u,v) the pole's fan read 2 inverted, min SJ -0.73, on a valid mesh).
TEST(CliQualityCurved, SphereWithItsGeometryCountsAsTheMeshCommand) {
  const auto dir = test_dir();
  std::ofstream(dir / "s.geo") << "SetFactory(\"OpenCASCADE\");\nSphere(1) = {0, 0, 0, 1};\n";
  ASSERT_EQ(run_in_process({"-q", "mesh", "s.geo", "--metric-iso", "0.1", "-o", "s.h5"}, dir).rc, 0);
  const nlohmann::json want = nlohmann::json::parse(slurp(dir / "s.quality.json"));
  const CliResult r = run_in_process({"--json", "quality", "s.h5", "--geometry", "s.geo"}, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  expect_same_json(nlohmann::json::parse(r.out), want, "");
}

TEST(CliQualityCurved, NozzleReportEqualsTheMeshCommands) {
  const auto dir = test_dir();
  ASSERT_EQ(run_in_process({"-q", "mesh", "--case", "nozzle", "-o", "out.h5"}, dir).rc, 0);
  const CliResult r = run_in_process({"--json", "quality", "out.h5"}, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  expect_same_json(nlohmann::json::parse(r.out), nlohmann::json::parse(slurp(dir / "out.quality.json")), "");
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// Index of the first line at or after `from` that starts with `prefix` (fails if none).
std::size_t find_line(const std::vector<std::string>& lines, const std::string& prefix, std::size_t from) {
  for (std::size_t i = from; i < lines.size(); ++i)
    if (lines[i].rfind(prefix, 0) == 0) return i;
  ADD_FAILURE() << "no line '" << prefix << "' after line " << from;
  return lines.size();
}

TEST(CliProgress, StagesAndPatchesInOrderOnStderr) {
  const auto dir = test_dir();
  const CliResult r = run_in_process({"mesh", "--case", "nozzle", "-o", "n.h5"}, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto lines = lines_of(r.err);
  std::size_t at = 0;
  for (const char* p :
       {"model      start",      "model      done",       "curves     start",      "curves     done",
        "background start",      "background patch    1", "background patch    2", "background patch    3",
        "background done",       "quads      start",      "quads      patch    1", "post       patch    1",
        "quads      patch    2", "post       patch    2", "quads      patch    3", "post       patch    3",
        "quads      done",       "post       done",       "write      start",      "write      done"})
    at = find_line(lines, p, at) + 1;
  EXPECT_EQ(r.out.find("background patch"), std::string::npos) << "progress on stdout";
  EXPECT_NE(r.out.find("total"), std::string::npos) << r.out;  // the summary stays on stdout

  EXPECT_EQ(run_in_process({"-q", "mesh", "--case", "nozzle", "-o", "n.h5"}, dir).err, "");

  // --json: one JSON object per line on stderr, the summary as JSON on stdout.
  const CliResult bg =
      run_in_process({"-q", "mesh", "--case", "nozzle", "--stage", "background", "-o", "t.h5"}, dir);
  ASSERT_EQ(bg.rc, 0);
  const CliResult c = run_in_process({"--json", "convert", "t.h5", "--case", "nozzle", "-o", "q.h5"}, dir);
  ASSERT_EQ(c.rc, 0) << c.err;
  std::vector<std::string> seen;
  for (const std::string& l : lines_of(c.err)) {
    const nlohmann::json e = nlohmann::json::parse(l);
    std::ostringstream s;
    s << e["progress"].get<std::string>();
    if (e.contains("patch")) s << ' ' << e["patch"].get<int>();
    if (e["event"] == "start") s << " start";
    seen.push_back(s.str());
  }
  const std::vector<std::string> want{
      "chart start", "chart 1", "chart 2", "chart 3", "chart", "quads start", "quads 1",     "post 1",
      "quads 2",     "post 2",  "quads 3", "post 3",  "quads", "post",        "write start", "write"};
  EXPECT_EQ(seen, want);
  EXPECT_EQ(nlohmann::json::parse(c.out)["status"], "done");
}

}  // namespace
}  // namespace aniquad::test
