// Round trips through our own files: write_h5 -> read_h5_mesh / read_solution.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "io/io_error.hpp"
#include "io/read_mesh.hpp"
#include "io/write_h5.hpp"
#include "tests/io/io_fixtures.hpp"

namespace aniquad::io {
namespace {
using test::TempDir;

void expect_same(const OutputMesh& a, const OutputMesh& b) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) EXPECT_EQ(a.nodes[i], b.nodes[i]) << "node " << i;
  EXPECT_EQ(a.node_metric, b.node_metric);
  EXPECT_EQ(a.quads, b.quads);
  EXPECT_EQ(a.quad_patch, b.quad_patch);
  EXPECT_EQ(a.quad_quality, b.quad_quality);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_patch, b.triangle_patch);
  EXPECT_EQ(a.boundary_edges, b.boundary_edges);
  EXPECT_EQ(a.edge_curve, b.edge_curve);
  EXPECT_EQ(a.quad_high, b.quad_high);
  EXPECT_EQ(a.edge_middle, b.edge_middle);
  ASSERT_EQ(a.node_fields.size(), b.node_fields.size());
  for (std::size_t i = 0; i < a.node_fields.size(); ++i) {
    EXPECT_EQ(a.node_fields[i].name, b.node_fields[i].name);
    EXPECT_EQ(a.node_fields[i].n_components, b.node_fields[i].n_components);
    EXPECT_EQ(a.node_fields[i].values, b.node_fields[i].values);
  }
  EXPECT_EQ(a.attributes, b.attributes);
  ASSERT_EQ(a.names.size(), b.names.size());
  for (std::size_t i = 0; i < a.names.size(); ++i) {
    EXPECT_EQ(a.names[i].dim, b.names[i].dim);
    EXPECT_EQ(a.names[i].tag, b.names[i].tag);
    EXPECT_EQ(a.names[i].physical, b.names[i].physical);
    EXPECT_EQ(a.names[i].name, b.names[i].name);
    EXPECT_EQ(a.names[i].entities, b.names[i].entities);
  }
}

TEST(IoRoundTrip, NamesAndPhysicalTagsComeBack) {
  TempDir dir("names");
  OutputMesh m = test::sample_mesh();
  ASSERT_FALSE(m.edge_curve.empty());
  const int patch = m.quad_patch.front(), curve = m.edge_curve.front();
  m.names = {{2, patch, false, "wall", {patch}}, {1, curve, false, "inlet \xc3\xa9", {curve}},  // UTF-8 kept
             {2, 7, true, "", {patch, 99}},   // an unnamed group, a member the mesh lacks
             {2, 5, true, "fluid", {patch}},  // the lowest group wins per element
             {1, 30, true, "bc", {curve}},       {3, 1, false, "part", {patch}}};
  write_h5(m, dir.file("n.h5"));
  const OutputMesh r = read_h5_mesh(dir.file("n.h5"));
  expect_same(m, r);
  // The per-element physical tags and the tag grids of the solver's XDMF.
  std::string out;
  ASSERT_EQ(test::run_python(dir, R"(
import h5py, json, xml.etree.ElementTree as ET
f = h5py.File('n.h5', 'r')
grids = [g.get('Name') for g in ET.parse('n.xdmf').getroot().iter('Grid')]
mesh_only = [g.get('Name') for g in ET.parse('n.mesh.xdmf').getroot().iter('Grid')]
print(json.dumps({'quads': sorted(set(f['/Mesh/physical'][:].tolist())), 'edges': sorted(set(f['/Boundary/physical'][:].tolist())),
                  'grids': grids, 'mesh_only': mesh_only}))
)",
                             out),
            0)
      << out;
  const auto j = nlohmann::json::parse(out);
  // Quads of `patch` are in groups 5 and 7: 5; edges of `curve` in 30, the others in none (0).
  std::set<int> patches(m.quad_patch.begin(), m.quad_patch.end());
  const std::vector<int> want_quads = patches.size() == 1 ? std::vector<int>{5} : std::vector<int>{0, 5};
  EXPECT_EQ(j["quads"].get<std::vector<int>>(), want_quads);
  std::set<int> curves(m.edge_curve.begin(), m.edge_curve.end());
  const std::vector<int> want_edges = curves.size() == 1 ? std::vector<int>{30} : std::vector<int>{0, 30};
  EXPECT_EQ(j["edges"].get<std::vector<int>>(), want_edges);
  EXPECT_EQ(j["grids"],
            nlohmann::json::array({"mesh", "patches", "physical_surfaces", "curves", "physical_curves"}));
  EXPECT_EQ(j["mesh_only"], nlohmann::json::array({"mesh"}));
}

TEST(IoRoundTrip, SecondOrderQuadsComeBack) {
  TempDir dir("order2");
  OutputMesh m = test::sample_mesh();
  // Extra nodes after the corners: 5 per quad (edge middles need not be shared for the format),
  // one per edge.
  const auto n0 = static_cast<std::int64_t>(m.nodes.size());
  for (std::size_t q = 0; q < m.quads.size(); ++q) {
    std::array<std::int64_t, 5> h{};
    for (int i = 0; i < 5; ++i) {
      h[i] = static_cast<std::int64_t>(m.nodes.size());
      m.nodes.push_back(m.nodes[static_cast<std::size_t>(m.quads[q][i % 4])] + Vec3(0, 0, 0.01 * (i + 1)));
      if (!m.node_metric.empty()) m.node_metric.push_back(m.node_metric.front());
    }
    m.quad_high.push_back(h);
  }
  for (std::size_t e = 0; e < m.boundary_edges.size(); ++e)
    m.edge_middle.push_back(n0 + static_cast<std::int64_t>(e));
  for (NodalField& f : m.node_fields)
    f.values.resize(m.nodes.size() * static_cast<std::size_t>(f.n_components), 1.0);
  write_h5(m, dir.file("q9.h5"));
  expect_same(m, read_h5_mesh(dir.file("q9.h5")));
  const std::string x = test::read_bytes(dir.file("q9.xdmf"));
  EXPECT_NE(x.find("TopologyType=\"Quadrilateral_9\""), std::string::npos) << x;
  EXPECT_NE(x.find("TopologyType=\"Edge_3\""), std::string::npos) << x;
  EXPECT_NE(x.find(std::to_string(m.quads.size()) + " 9"), std::string::npos) << x;
  // A rank's rows must carry the edge nodes of every quad.
  m.quad_high.pop_back();
  EXPECT_THROW(write_h5(m, dir.file("bad.h5")), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.h5")));
}

TEST(IoRoundTrip, NamesInAnotherEncodingAreReplacedNotRefused) {
  TempDir dir("latin1");
  OutputMesh m = test::sample_mesh();
  m.names = {{2, m.quad_patch.front(), false, "caf\xe9", {m.quad_patch.front()}}};  // Latin-1 é
  write_h5(m, dir.file("l.h5"));
  EXPECT_EQ(read_h5_mesh(dir.file("l.h5")).names.at(0).name, "caf\xef\xbf\xbd");  // U+FFFD
}

TEST(IoRoundTrip, ReadH5MeshGivesIdenticalArrays) {
  TempDir dir("rt");
  const OutputMesh m = test::sample_mesh();
  write_h5(m, dir.file("plate.h5"));
  expect_same(m, read_h5_mesh(dir.file("plate.h5")));
  EXPECT_FALSE(test::has_tmp_files(dir));
}

TEST(IoRoundTrip, FieldsComeBackInWrittenOrder) {
  TempDir dir("order");
  OutputMesh m = test::sample_mesh(2, 2);
  std::swap(m.node_fields[0], m.node_fields[1]);  // "vel" before "u": not name order
  write_h5(m, dir.file("o.h5"));
  const OutputMesh r = read_h5_mesh(dir.file("o.h5"));
  ASSERT_EQ(r.node_fields.size(), 2u);
  EXPECT_EQ(r.node_fields[0].name, "vel");
  EXPECT_EQ(r.node_fields[1].name, "u");
}

TEST(IoRoundTrip, MinimalMeshWithoutOptionalData) {
  TempDir dir("min");
  OutputMesh m;
  m.nodes = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  m.quads = {{0, 1, 2, 3}};
  m.quad_patch = {5};
  write_h5(m, dir.file("min.h5"));
  expect_same(m, read_h5_mesh(dir.file("min.h5")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("min.background.xdmf")));
}

TEST(IoRoundTrip, XdmfSidecarSharesTheStem) {
  TempDir dir("xdmf");
  write_h5(test::sample_mesh(), dir.file("plate.h5"));
  const std::string x = test::read_bytes(dir.file("plate.xdmf"));
  EXPECT_NE(x.find("<Grid Name=\"mesh\" GridType=\"Uniform\">"), std::string::npos) << x;
  EXPECT_NE(x.find("TopologyType=\"Quadrilateral\" NumberOfElements=\"12\""), std::string::npos) << x;
  EXPECT_NE(x.find("plate.h5:/Mesh/topology"), std::string::npos) << x;
  EXPECT_NE(x.find("GeometryType=\"XYZ\""), std::string::npos) << x;
  EXPECT_NE(x.find("AttributeType=\"Tensor6\" Center=\"Node\""), std::string::npos) << x;
  EXPECT_NE(x.find("Name=\"quality\" AttributeType=\"Scalar\" Center=\"Cell\""), std::string::npos) << x;
  const std::string b = test::read_bytes(dir.file("plate.background.xdmf"));
  EXPECT_NE(b.find("TopologyType=\"Triangle\" NumberOfElements=\"8\""), std::string::npos) << b;
  EXPECT_NE(b.find("plate.h5:/Background/triangles"), std::string::npos) << b;
}

TEST(IoRoundTrip, ReadSolutionFromOwnXdmf) {
  TempDir dir("sol");
  const OutputMesh m = test::sample_mesh();
  write_h5(m, dir.file("plate.h5"));
  const Solution s = read_solution(dir.file("plate.xdmf"));
  ASSERT_EQ(s.mesh.n_nodes(), m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) EXPECT_EQ(s.mesh.nodes[i], m.nodes[i]);
  ASSERT_EQ(s.mesh.n_cells(), m.quads.size());
  for (std::size_t c = 0; c < m.quads.size(); ++c) {
    ASSERT_EQ(s.mesh.cell_size(c), 4);
    for (int k = 0; k < 4; ++k)
      EXPECT_EQ(s.mesh.cell_nodes[static_cast<std::size_t>(s.mesh.cell_offsets[c] + k)],
                m.quads[c][static_cast<std::size_t>(k)]);
  }
  EXPECT_EQ(s.mesh.cell_tags, m.quad_patch);
  ASSERT_EQ(s.fields.size(), 3u);  // metric, u, vel
  EXPECT_EQ(s.fields[0].name, "metric");
  EXPECT_EQ(s.fields[0].n_components, 6);
  EXPECT_EQ(s.fields[0].at(5, 3), m.node_metric[5][3]);
  EXPECT_EQ(s.fields[1].name, "u");
  EXPECT_EQ(s.fields[1].values, m.node_fields[0].values);
  EXPECT_EQ(s.fields[2].name, "vel");
  EXPECT_EQ(s.fields[2].n_components, 3);
  EXPECT_EQ(s.fields[2].values, m.node_fields[1].values);
}

TEST(IoRoundTrip, ReadSolutionFromOwnH5) {
  TempDir dir("solh5");
  const OutputMesh m = test::sample_mesh();
  write_h5(m, dir.file("plate.h5"));
  const Solution s = read_solution(dir.file("plate.h5"));
  EXPECT_EQ(s.mesh.n_cells(), m.quads.size());
  EXPECT_EQ(s.mesh.cell_tags, m.quad_patch);
  ASSERT_EQ(s.fields.size(), 2u);
  EXPECT_EQ(s.fields[1].values, m.node_fields[1].values);
}

TEST(IoRoundTrip, TrianglesOnlyMakeTheMainGrid) {
  TempDir dir("tri");
  OutputMesh m = test::sample_mesh(2, 2);
  m.quads.clear(), m.quad_patch.clear(), m.quad_quality.clear();
  write_h5(m, dir.file("bg.h5"));
  EXPECT_NE(test::read_bytes(dir.file("bg.xdmf")).find("TopologyType=\"Triangle\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bg.background.xdmf")));
  const Solution s = read_solution(dir.file("bg.xdmf"));
  ASSERT_EQ(s.mesh.n_cells(), m.triangles.size());
  EXPECT_EQ(s.mesh.cell_size(1), 3);
  EXPECT_EQ(s.mesh.cell_nodes[3], m.triangles[1][0]);
  EXPECT_EQ(s.mesh.cell_tags, m.triangle_patch);
}

TEST(IoRoundTrip, OverwriteReplacesFileAndStaleSidecar) {
  TempDir dir("over");
  write_h5(test::sample_mesh(4, 3), dir.file("a.h5"));
  ASSERT_TRUE(std::filesystem::exists(dir.file("a.background.xdmf")));
  OutputMesh m = test::sample_mesh(2, 2);
  m.triangles.clear(), m.triangle_patch.clear();
  write_h5(m, dir.file("a.h5"));
  EXPECT_EQ(read_h5_mesh(dir.file("a.h5")).quads.size(), 4u);
  EXPECT_FALSE(std::filesystem::exists(dir.file("a.background.xdmf")));
}

TEST(IoRoundTrip, MpiOverloadWithoutMpiInitWritesSerially) {
  TempDir dir("nompi");
  const OutputMesh m = test::sample_mesh(2, 1);
  write_h5(m, dir.file("s.h5"), MPI_COMM_WORLD);
  expect_same(m, read_h5_mesh(dir.file("s.h5")));
}

TEST(IoRoundTrip, DatasetsOfTheSchema) {
  TempDir dir("schema");
  std::vector<std::string> seen;
  WriteOptions o;
  o.after_dataset = [&](const std::string& ds) { seen.push_back(ds); };
  write_h5(test::sample_mesh(2, 2), dir.file("s.h5"), o);
  EXPECT_EQ(seen,
            (std::vector<std::string>{"/Mesh/geometry", "/Mesh/topology", "/Mesh/patch", "/Mesh/quality",
                                      "/Mesh/metric", "/Background/triangles", "/Background/patch",
                                      "/Boundary/edges", "/Boundary/curve", "/Fields/u", "/Fields/vel"}));
}

TEST(IoRoundTrip, NoXdmfWhenNotAsked) {
  TempDir dir("noxdmf");
  WriteOptions o;
  o.write_xdmf = false;
  write_h5(test::sample_mesh(2, 1), dir.file("n.h5"), o);
  EXPECT_TRUE(std::filesystem::exists(dir.file("n.h5")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("n.xdmf")));
}

}  // namespace
}  // namespace aniquad::io
