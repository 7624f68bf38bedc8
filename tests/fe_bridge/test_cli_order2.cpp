// aniquad mesh --order 2 on CAD files: curved quads that fold are straightened (inner edges,
// then curve edges on both patches) and said so; one still folded is named, exit 2; the file's
// second-order nodes are shared across patches exactly as the corners are.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "io/read_mesh.hpp"
#include "tests/fe_bridge/cli_util.hpp"

namespace aniquad::test {
namespace {

/// Every edge (by its corner pair) has one middle node, whichever quad or curve edge names it:
/// shared curves and seams conform in their second-order nodes too.
void expect_one_middle_per_edge(const OutputMesh& m) {
  ASSERT_EQ(m.quad_high.size(), m.quads.size());
  std::map<std::pair<std::int64_t, std::int64_t>, std::set<std::int64_t>> middles;
  for (std::size_t q = 0; q < m.quads.size(); ++q)
    for (int i = 0; i < 4; ++i) {
      const std::int64_t a = m.quads[q][i], b = m.quads[q][(i + 1) % 4];
      middles[{std::min(a, b), std::max(a, b)}].insert(m.quad_high[q][i]);
    }
  ASSERT_EQ(m.edge_middle.size(), m.boundary_edges.size());
  for (std::size_t e = 0; e < m.boundary_edges.size(); ++e) {
    const auto [a, b] = m.boundary_edges[e];
    auto it = middles.find({std::min(a, b), std::max(a, b)});
    if (it != middles.end()) it->second.insert(m.edge_middle[e]);
  }
  std::set<std::int64_t> all;
  for (const auto& [edge, ids] : middles) {
    EXPECT_EQ(ids.size(), 1u) << "edge " << edge.first << "-" << edge.second;
    all.insert(ids.begin(), ids.end());
  }
  // Centres are the quads' own, and no node is left unused.
  std::set<std::int64_t> used(all);
  for (std::size_t q = 0; q < m.quads.size(); ++q) {
    EXPECT_TRUE(used.insert(m.quad_high[q][4]).second) << "centre of quad " << q << " shared";
    used.insert(m.quads[q].begin(), m.quads[q].end());
  }
  for (const auto& e : m.boundary_edges) used.insert(e.begin(), e.end());
  EXPECT_EQ(used.size(), m.nodes.size());
}

TEST(CliOrder2, ThinQuadsGetTheirEdgesStraightened) {
  const auto dir = test_dir();
  // OCC's Bottom.brep with its default metric: quads fold when their curve edge bulges
  // across them (planar faces one or two tenths of a unit thin).
  const CliResult r = run_aniquad("mesh /usr/share/opencascade/data/occ/Bottom.brep --order 2 -o b.h5", dir);
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const std::size_t at = r.err.find("order 2: ");
  ASSERT_NE(at, std::string::npos) << r.err;
  EXPECT_GE(std::stoi(r.err.substr(at + 9)), 1) << r.err;
  EXPECT_NE(r.err.find(" quads were folded", at), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("curve edges were straightened"), std::string::npos) << r.err;
  const OutputMesh m = io::read_h5_mesh((dir / "b.h5").string());
  expect_one_middle_per_edge(m);
}

TEST(CliOrder2, AQuadStillFoldedIsNamedAndTheRunPartial) {
  const auto dir = test_dir();
  const CliResult r = run_aniquad("mesh /usr/share/opencascade/data/occ/Top.brep --order 2 -o t.h5", dir);
  EXPECT_EQ(r.rc, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("PARTIAL: patch 295: 1 faces invalid on the surface (1 folded when curved)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("invalid on the surface: patch 295 face "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("folded when curved (-"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "t.h5"));  // partial: written for inspection
}

TEST(CliOrder2, SharedCurvesAndSeamsConform) {
  const auto dir = test_dir();
  // Three patches on shared circles, and a sphere's seam and poles.
  ASSERT_EQ(run_aniquad("-q mesh --case nozzle --order 2 -o n.h5", dir).rc, 0);
  expect_one_middle_per_edge(io::read_h5_mesh((dir / "n.h5").string()));
  std::ofstream(dir / "s.geo") << "SetFactory(\"OpenCASCADE\");\nSphere(1) = {0, 0, 0, 1};\n";
  ASSERT_EQ(run_aniquad("-q mesh s.geo --metric-iso 0.2 --order 2 -o s.h5", dir).rc, 0);
  const OutputMesh s = io::read_h5_mesh((dir / "s.h5").string());
  expect_one_middle_per_edge(s);
  for (const Vec3& x : s.nodes) EXPECT_NEAR(x.norm(), 1.0, 1e-12);
  // .msh: 9-node quads and 3-node lines.
  ASSERT_EQ(run_aniquad("-q mesh s.geo --metric-iso 0.2 --order 2 -o s.msh", dir).rc, 0);
  const CliResult py = run_shell(
      "/usr/bin/python3 -c \"import meshio; m = meshio.read('s.msh'); "
      "print(sorted(c.type for c in m.cells))\"",
      dir);
  ASSERT_EQ(py.rc, 0) << py.err;
  EXPECT_NE(py.out.find("['line3', 'quad9']"), std::string::npos) << py.out;
}

TEST(CliOrder2, AdaptWritesTheFieldsAtEveryNode) {
  const auto dir = test_dir();
  // u makes the metric; v = x + 2y, which the prior's quads hold exactly, is transferred too.
  ASSERT_EQ(run_aniquad("-q mesh --case plate -o prior.h5", dir).rc, 0);
  ASSERT_EQ(run_shell("/usr/bin/python3 -c \"import h5py, numpy as np; f = h5py.File('prior.h5', 'r+'); "
                      "x = f['/Mesh/geometry'][:]; g = f.require_group('/Fields'); "
                      "g['u'] = np.tanh((x[:, 0] - 0.5) / 0.1); g['v'] = x[:, 0] + 2 * x[:, 1]\"",
                      dir)
                .rc,
            0);
  const CliResult r = run_aniquad("-q adapt prior.h5 --field u --complexity 400 --order 2 -o next.h5", dir);
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const OutputMesh m = io::read_h5_mesh((dir / "next.h5").string());
  expect_one_middle_per_edge(m);
  ASSERT_EQ(m.node_fields.size(), 2u);
  const NodalField& v = m.node_fields[1];
  ASSERT_EQ(v.name, "v");
  ASSERT_EQ(v.values.size(), m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i)  // edge and centre nodes too
    EXPECT_NEAR(v.values[i], m.nodes[i].x() + 2 * m.nodes[i].y(), 1e-9) << "node " << i;
}

// A second-order file is a prior too (a Q1-on-curved-geometry or Q2 solution written at its
// nine nodes a quad, as examples/07 does on the cylinder): read as the four bilinear quads of
// every quad, every node used, the patch tags repeated; adapt takes it from the .h5 and the .xdmf.
TEST(CliOrder2, ASecondOrderFileIsAPrior) {
  const auto dir = test_dir();
  ASSERT_EQ(run_aniquad("-q mesh --case nozzle --order 2 -o o2.h5", dir).rc, 0);
  const OutputMesh m = io::read_h5_mesh((dir / "o2.h5").string());
  ASSERT_EQ(m.quad_high.size(), m.quads.size());
  for (const std::string file : {"o2.h5", "o2.xdmf"}) {
    SCOPED_TRACE(file);
    const io::Solution s = io::read_solution((dir / file).string());
    ASSERT_EQ(s.mesh.n_nodes(), m.nodes.size());
    ASSERT_EQ(s.mesh.n_cells(), 4 * m.quads.size());
    ASSERT_EQ(s.mesh.cell_tags.size(), 4 * m.quads.size());
    std::vector<int> used(m.nodes.size(), 0);
    for (const auto k : s.mesh.cell_nodes) ++used[static_cast<std::size_t>(k)];
    EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
    for (std::size_t c = 0; c < m.quads.size(); ++c) {
      const auto& q = m.quads[c];
      const auto& h = m.quad_high[c];
      // the first sub-quad: corner 0, middle of 01, centre, middle of 30; all four keep the tag
      const auto b = static_cast<std::size_t>(s.mesh.cell_offsets[4 * c]);
      EXPECT_EQ(s.mesh.cell_nodes[b], q[0]);
      EXPECT_EQ(s.mesh.cell_nodes[b + 1], h[0]);
      EXPECT_EQ(s.mesh.cell_nodes[b + 2], h[4]);
      EXPECT_EQ(s.mesh.cell_nodes[b + 3], h[3]);
      for (std::size_t k = 0; k < 4; ++k)
        ASSERT_EQ(s.mesh.cell_tags[4 * c + k], m.quad_patch[c]) << "quad " << c;
      // the sub-quads turn as the quad does: their vector areas add up to that of the quad's
      // outline through its eight boundary nodes (the inner edges, run both ways, cancel)
      auto area = [&](const std::vector<std::int64_t>& ids) {
        Vec3 a = Vec3::Zero();
        for (std::size_t i = 0; i < ids.size(); ++i)
          a += 0.5 * s.mesh.nodes[static_cast<std::size_t>(ids[i])].cross(
                         s.mesh.nodes[static_cast<std::size_t>(ids[(i + 1) % ids.size()])]);
        return a;
      };
      Vec3 sub = Vec3::Zero();
      for (std::size_t k = 0; k < 4; ++k) {
        const auto o = static_cast<std::size_t>(s.mesh.cell_offsets[4 * c + k]);
        sub += area({s.mesh.cell_nodes.begin() + static_cast<std::ptrdiff_t>(o),
                     s.mesh.cell_nodes.begin() + static_cast<std::ptrdiff_t>(o + 4)});
      }
      const Vec3 outline = area({q[0], h[0], q[1], h[1], q[2], h[2], q[3], h[3]});
      ASSERT_LE((sub - outline).norm(), 1e-9 * (1.0 + outline.norm())) << "quad " << c;
    }
  }
  // adapt from a planar one: the field u at all nine nodes a quad makes the metric
  ASSERT_EQ(run_aniquad("-q mesh --case plate --order 2 -o p2.h5", dir).rc, 0);
  ASSERT_EQ(
      run_shell(
          "/usr/bin/python3 -c \"import h5py, numpy as np; f = h5py.File('p2.h5', 'r+'); "
          "x = f['/Mesh/geometry'][:]; f.require_group('/Fields')['u'] = np.tanh((x[:, 0] - 0.5) / 0.1)\"",
          dir)
          .rc,
      0);
  const CliResult r = run_aniquad("-q adapt p2.h5 --field u --complexity 400 -o next.h5", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_FALSE(io::read_h5_mesh((dir / "next.h5").string()).quads.empty());
}

}  // namespace
}  // namespace aniquad::test
