// `aniquad adapt` on a prior solution with a layer, and FieldTransfer's accuracy.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "fe_bridge/solver/grid.hpp"
#include "fe_bridge/transfer/transfer.hpp"
#include "io/read_mesh.hpp"
#include "io/write_h5.hpp"
#include "tests/fe_bridge/cli_util.hpp"

namespace aniquad::test {
namespace {

double layer(double x, double y) {
  return std::tanh((x + y - 1.0) / 0.05);
}

TEST(CliAdapt, LayerIsRefinedAndFieldTransferred) {
  const auto dir = test_dir();
  io::write_h5(grid_with_field(40, layer), (dir / "prior.h5").string());
  const CliResult r = run_aniquad("-q adapt prior.h5 --field u --complexity 300 -o next.h5", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const OutputMesh m = io::read_h5_mesh((dir / "next.h5").string());
  ASSERT_GT(m.quads.size(), 50u);
  EXPECT_TRUE(m.triangles.empty());
  const auto it = std::find_if(m.node_fields.begin(), m.node_fields.end(),
                               [](const NodalField& f) { return f.name == "u"; });
  ASSERT_NE(it, m.node_fields.end()) << "field u not transferred";
  ASSERT_EQ(it->values.size(), m.nodes.size());
  // Bilinear interpolation of the prior (h = 1/40) against the exact layer: the layer's
  // width is 2 prior cells, so errors of a few per cent are the interpolation's own.
  double max_err = 0.0;
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const Vec3& p = m.nodes[i];
    ASSERT_TRUE(p.x() > -1e-9 && p.x() < 1 + 1e-9 && p.y() > -1e-9 && p.y() < 1 + 1e-9) << "node " << i;
    max_err = std::max(max_err, std::abs(it->values[i] - layer(p.x(), p.y())));
  }
  EXPECT_LT(max_err, 0.15);
  // Quads are smaller near the layer x + y = 1 than far from it.
  double near_sum = 0, far_sum = 0;
  int n_near = 0, n_far = 0;
  for (const auto& q : m.quads) {
    Vec3 c = Vec3::Zero();
    double a = 0;
    for (int i = 0; i < 4; ++i) {
      const Vec3& p = m.nodes[static_cast<std::size_t>(q[static_cast<std::size_t>(i)])];
      const Vec3& s = m.nodes[static_cast<std::size_t>(q[static_cast<std::size_t>((i + 1) % 4)])];
      c += p / 4.0;
      a += 0.5 * (p.x() * s.y() - s.x() * p.y());
    }
    ASSERT_GT(a, 0.0);
    const double d = std::abs(c.x() + c.y() - 1.0) / std::sqrt(2.0);
    if (d < 0.05) near_sum += a, ++n_near;
    if (d > 0.3) far_sum += a, ++n_far;
  }
  ASSERT_GT(n_near, 0);
  ASSERT_GT(n_far, 0);
  EXPECT_LT(near_sum / n_near, 0.25 * far_sum / n_far);
}

// The report says what the complexity asked gave: quads and nodes of the file, as counted there.
TEST(CliAdapt, ReportsTheComplexityAskedAndWhatItGave) {
  const auto dir = test_dir();
  io::write_h5(grid_with_field(40, layer), (dir / "prior.h5").string());
  const CliResult r = run_aniquad("--json adapt prior.h5 --field u --complexity 300 -o next.h5", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const OutputMesh m = io::read_h5_mesh((dir / "next.h5").string());
  EXPECT_EQ(j["complexity"]["asked"].get<double>(), 300.0);
  EXPECT_EQ(j["complexity"]["quads"].get<std::size_t>(), m.quads.size());
  EXPECT_EQ(j["complexity"]["nodes"].get<std::size_t>(), m.nodes.size());
  const CliResult t = run_aniquad("adapt prior.h5 --field u --complexity 300 -o next.h5", dir);
  ASSERT_EQ(t.rc, 0) << t.err;
  EXPECT_NE(t.out.find(fmt::format("complexity: asked N = 300, obtained {} quads", m.quads.size())),
            std::string::npos)
      << t.out;
  // A metric not from a solution has no complexity to report.
  const CliResult c = run_aniquad("--json mesh --case plate -o p.h5", dir);
  ASSERT_EQ(c.rc, 0) << c.err;
  EXPECT_FALSE(nlohmann::json::parse(c.out).contains("complexity"));
}

// --complexity N asks for N quads: on a layer rotated by 30° (the adaptive-loop issue's case)
// the quads obtained are within 10 % of N; off by more than --complexity-tol the job ran
// again (a third time when the second is off too) and the report says so; --complexity-tol 0
// meshes once.
TEST(CliAdapt, QuadsObtainedAreWithinTenPerCentOfTheComplexity) {
  const auto dir = test_dir();
  io::write_h5(
      grid_with_field(60,
                      [](double x, double y) {
                        return std::tanh((x * std::cos(M_PI / 6) + y * std::sin(M_PI / 6) - 0.6) / 0.02);
                      }),
      (dir / "prior.h5").string());
  for (const double N : {1000.0, 3000.0}) {
    SCOPED_TRACE(fmt::format("N = {}", N));
    const CliResult r =
        run_aniquad(fmt::format("--json adapt prior.h5 --field u --complexity {} -o next.h5", N), dir);
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto c = nlohmann::json::parse(r.out)["complexity"];
    const auto quads = c["quads"].get<double>(), first = c["quads_first"].get<double>();
    EXPECT_NEAR(quads / N, 1.0, 0.10) << c.dump();
    EXPECT_NEAR(c["nodes"].get<double>() / N, 1.0, 0.15) << c.dump();
    const double scale = c["scale"].get<double>();
    if (std::abs(first / N - 1.0) > 0.05) {  // meshed again: the factor is N / first
      EXPECT_NEAR(scale, N / first, 1e-9 * scale);
      const auto second = c["quads_scaled"].get<double>(), third = c["quads_third"].get<double>();
      // a third time only when the second is off too; the mesh written is the nearest N
      EXPECT_EQ(third > 0, std::abs(second / N - 1.0) > 0.05) << c.dump();
      if (third > 0) {
        EXPECT_GT(c["scale_third"].get<double>(), 0.0);
      }
      const int kept = c["kept"].get<int>();
      EXPECT_EQ(quads, kept == 1 ? first : kept == 2 ? second : third) << c.dump();
      for (const double q : {first, second, third})
        if (q > 0) {
          EXPECT_LE(std::abs(quads - N), std::abs(q - N)) << c.dump();
        }
      EXPECT_EQ(c["scaled_kept"].get<bool>(), kept > 1);
    } else {
      EXPECT_EQ(scale, 1.0);
      EXPECT_EQ(first, quads);
    }
    const CliResult once = run_aniquad(
        fmt::format("--json adapt prior.h5 --field u --complexity {} --complexity-tol 0 -o once.h5", N), dir);
    ASSERT_EQ(once.rc, 0) << once.err;
    const auto o = nlohmann::json::parse(once.out)["complexity"];
    EXPECT_EQ(o["scale"].get<double>(), 1.0);
    EXPECT_EQ(o["quads"].get<double>(), first);  // the first mesh of the run above
  }
  // A prior solution on a curved CAD surface: a layer on the unit sphere.
  {
    std::ofstream(dir / "sphere.geo") << "SetFactory(\"OpenCASCADE\");\nSphere(1) = {0, 0, 0, 1};\n";
    const CliResult p = run_aniquad("-q mesh sphere.geo --metric-iso 0.06 -o sp.h5", dir);
    ASSERT_EQ(p.rc, 0) << p.err;
    OutputMesh prior = io::read_h5_mesh((dir / "sp.h5").string());
    NodalField u{"u", 1, {}};
    for (const Vec3& x : prior.nodes) u.values.push_back(std::tanh((x.z() + 0.5 * x.x() - 0.3) / 0.05));
    prior.node_fields = {u};
    io::write_h5(prior, (dir / "sp.h5").string());
    const CliResult r =
        run_aniquad("--json adapt sp.h5 --geometry sphere.geo --field u --complexity 2000 -o spa.h5", dir);
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto c = nlohmann::json::parse(r.out)["complexity"];
    EXPECT_NEAR(c["quads"].get<double>() / 2000.0, 1.0, 0.10) << c.dump();
    EXPECT_FALSE(c["with_geometry"].get<bool>());
    // --hausd adds the curvature sizes (h = sqrt(8 D / k) = 0.04 here, finer than the layer's
    // metric away from the layer): many more quads, and N is not corrected, so as to keep them.
    const CliResult g = run_aniquad(
        "--json adapt sp.h5 --geometry sphere.geo --field u --complexity 2000 --hausd 0.0002 -o spg.h5", dir);
    ASSERT_EQ(g.rc, 0) << g.err;
    const auto cg = nlohmann::json::parse(g.out)["complexity"];
    EXPECT_TRUE(cg["with_geometry"].get<bool>()) << cg.dump();
    EXPECT_EQ(cg["scale"].get<double>(), 1.0);
    EXPECT_GT(cg["quads"].get<double>(), 2.0 * c["quads"].get<double>()) << cg.dump();
  }
  // An estimator option with a metric that is not from a solution is refused, this one too.
  const CliResult bad = run_aniquad("mesh --case plate --complexity-tol 0.1 -o p.h5", dir);
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.err.find("--complexity-tol applies to a metric built from a solution"), std::string::npos)
      << bad.err;
}

// The second mesh of the complexity's correction can only help: when it cannot be made (here its
// finer sizes ask for more than --max-quads, which the first's do not) the first mesh stands,
// exit 0, and a warning says why.
TEST(CliAdapt, ASecondMeshThatFailsKeepsTheFirst) {
  const auto dir = test_dir();
  std::ofstream(dir / "sphere.geo") << "SetFactory(\"OpenCASCADE\");\nSphere(1) = {0, 0, 0, 1};\n";
  ASSERT_EQ(run_aniquad("-q mesh sphere.geo --metric-iso 0.03 -o sp.h5", dir).rc, 0);
  OutputMesh prior = io::read_h5_mesh((dir / "sp.h5").string());
  NodalField u{"u", 1, {}};
  for (const Vec3& x : prior.nodes) u.values.push_back(std::tanh((x.z() + 0.5 * x.x() - 0.3) / 0.03));
  prior.node_fields = {u};
  io::write_h5(prior, (dir / "sp.h5").string());
  const std::string cmd = "--json adapt sp.h5 --geometry sphere.geo --field u --complexity 10000 -o a.h5";
  const CliResult free = run_aniquad(cmd, dir);
  ASSERT_EQ(free.rc, 0) << free.err;
  const auto c = nlohmann::json::parse(free.out)["complexity"];
  ASSERT_GT(c["scale"].get<double>(), 1.05) << c.dump();  // the first mesh was short of N
  ASSERT_TRUE(c["scaled_kept"].get<bool>()) << c.dump();
  // The estimate of the first metric is about 1.01e4 quads, of the scaled one 1.1e4.
  const CliResult r = run_aniquad(cmd + " --max-quads 10500", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto k = j["complexity"];
  EXPECT_FALSE(k["scaled_kept"].get<bool>()) << k.dump();
  EXPECT_EQ(k["quads_scaled"].get<long>(), 0);
  EXPECT_EQ(k["quads"].get<long>(), c["quads_first"].get<long>());  // the first mesh, written
  EXPECT_EQ(static_cast<long>(io::read_h5_mesh((dir / "a.h5").string()).quads.size()),
            k["quads"].get<long>());
  ASSERT_EQ(j["warnings"].size(), 1u) << j.dump();
  const std::string w = j["warnings"][0].get<std::string>();
  EXPECT_NE(w.find("the job again in the metric scaled by"), std::string::npos) << w;
  EXPECT_NE(w.find("--max-quads"), std::string::npos) << w;
  EXPECT_NE(w.find("is kept"), std::string::npos) << w;
}

FeMesh tri_mesh(int n) {
  return fe::tri_grid(n, n);
}

TEST(FieldTransfer, LinearFieldExactAtRandomPoints) {
  for (const bool quads : {false, true}) {
    const unsigned seed = 20261213u + quads;
    SCOPED_TRACE("seed " + std::to_string(seed) + (quads ? " quads" : " triangles"));
    const FeMesh prior = quads ? fe::quad_grid(7, 5) : tri_mesh(6);
    NodalField f{"f", 2, {}};
    for (const Vec3& p : prior.nodes) {
      f.values.push_back(1.5 + 2.0 * p.x() - 3.0 * p.y());
      f.values.push_back(-0.5 * p.x() + 0.25 * p.y());
    }
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::vector<Vec3> pts;
    for (int i = 0; i < 500; ++i) pts.emplace_back(U(rng), U(rng), 0.0);
    const FieldTransfer t(prior);
    const std::vector<NodalField> out = t.transfer(std::span<const NodalField>(&f, 1), pts);
    ASSERT_EQ(out.size(), 1u);
    ASSERT_EQ(out[0].n_components, 2);
    ASSERT_EQ(out[0].values.size(), 2 * pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      EXPECT_NEAR(out[0].at(i, 0), 1.5 + 2.0 * pts[i].x() - 3.0 * pts[i].y(), 1e-12) << "point " << i;
      EXPECT_NEAR(out[0].at(i, 1), -0.5 * pts[i].x() + 0.25 * pts[i].y(), 1e-12) << "point " << i;
    }
  }
}

TEST(FieldTransfer, SmoothFieldErrorShrinksWithH) {
  auto g = [](const Vec3& p) { return std::sin(3.0 * p.x()) * std::cos(2.0 * p.y()); };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < 400; ++i) pts.emplace_back(U(rng), U(rng), 0.0);
  std::vector<double> errs;
  for (int n : {8, 16, 32}) {
    const FeMesh prior = fe::quad_grid(n, n);
    NodalField f{"g", 1, {}};
    for (const Vec3& p : prior.nodes) f.values.push_back(g(p));
    const auto out = FieldTransfer(prior).transfer(std::span<const NodalField>(&f, 1), pts);
    double e = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) e = std::max(e, std::abs(out[0].values[i] - g(pts[i])));
    errs.push_back(e);
  }
  // Second order: halving h divides the error by about 4.
  EXPECT_LT(errs[1], errs[0] / 3.0) << errs[0] << " " << errs[1];
  EXPECT_LT(errs[2], errs[1] / 3.0) << errs[1] << " " << errs[2];
}

TEST(FieldTransfer, WrongFieldSizeThrows) {
  const FeMesh prior = fe::quad_grid(2, 2);
  NodalField f{"short", 1, {1.0, 2.0}};
  const std::vector<Vec3> pts{Vec3(0.5, 0.5, 0)};
  EXPECT_THROW((void)FieldTransfer(prior).transfer(std::span<const NodalField>(&f, 1), pts),
               std::invalid_argument);
}

}  // namespace
}  // namespace aniquad::test
