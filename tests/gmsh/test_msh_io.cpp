#include <gmsh.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "mesher/gmsh/gmsh_error.hpp"
#include "mesher/gmsh/msh_io.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {
namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("aniquad_msh_tests_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return (d / name).string();
}

/// Two quads on patch 7 and two triangles on patch 3 sharing the edge x = 2:
///   3---4---5---8
///   |   |   | / |
///   0---1---2---6       (node 7 is at (3,0.5): unused, still written)
OutputMesh sample_mesh() {
  OutputMesh m;
  m.nodes = {{0, 0, 0},   {1, 0, 0}, {2, 0, 0},   {0, 1, 0}, {1, 1, 0},
             {2, 1, 0.5}, {3, 0, 0}, {3, 0.5, 0}, {3, 1, 0}};
  m.nodes[5] = Vec3(2, 1, 0);
  m.nodes[6] = Vec3(3, 0, 0);
  m.nodes.erase(m.nodes.begin() + 7);  // 8 nodes: 0..5, 6 = (3,0), 7 = (3,1)
  m.quads = {{0, 1, 4, 3}, {1, 2, 5, 4}};
  m.quad_patch = {7, 7};
  m.triangles = {{2, 6, 7}, {2, 7, 5}};
  m.triangle_patch = {3, 3};
  m.boundary_edges = {{0, 1}, {1, 2}, {2, 6}};
  m.edge_curve = {11, 11, 11};
  NodalField u{"u", 1, {}};
  NodalField g{"grad", 3, {}};
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    u.values.push_back(1.0 + m.nodes[i].x() * m.nodes[i].x() + 0.125 * static_cast<double>(i));
    g.values.insert(g.values.end(), {2 * m.nodes[i].x(), 0.0, -static_cast<double>(i)});
  }
  m.node_fields = {u, g};
  return m;
}

TEST(MshIo, RoundTripMeshAndFields) {
  GmshSession session;
  OutputMesh m = sample_mesh();
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    m.node_metric.push_back({1.0 + static_cast<double>(i), 2.0, 3.0, 0.25, 0.5, 0.125});  // xx yy zz xy yz xz
  const std::string path = temp_path("round.msh");
  write_msh(m, path);
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp.msh"));
  std::ifstream in(path);
  std::string first, version;
  in >> first >> version;
  EXPECT_EQ(first, "$MeshFormat");
  EXPECT_EQ(version, "4.1");

  const MshSolution s = read_msh_solution(path);
  ASSERT_EQ(s.mesh.n_nodes(), m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    EXPECT_EQ(s.node_tags[i], i + 1);
    EXPECT_EQ(s.mesh.nodes[i], m.nodes[i]) << "node " << i;
  }
  // Cells come back grouped by entity (ascending tag): triangles of patch 3, quads of patch 7.
  ASSERT_EQ(s.mesh.n_cells(), 4u);
  std::vector<std::vector<std::int64_t>> cells;
  for (std::size_t c = 0; c < s.mesh.n_cells(); ++c)
    cells.emplace_back(s.mesh.cell_nodes.begin() + s.mesh.cell_offsets[c],
                       s.mesh.cell_nodes.begin() + s.mesh.cell_offsets[c + 1]);
  EXPECT_EQ(cells,
            (std::vector<std::vector<std::int64_t>>{{2, 6, 7}, {2, 7, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}}));
  EXPECT_EQ(s.mesh.cell_tags, (std::vector<int>{3, 3, 7, 7}));
  ASSERT_EQ(s.fields.size(), 3u);
  EXPECT_EQ(s.fields[0].name, "u");
  EXPECT_EQ(s.fields[0].n_components, 1);
  EXPECT_EQ(s.fields[0].values, m.node_fields[0].values);
  EXPECT_EQ(s.fields[1].name, "grad");
  EXPECT_EQ(s.fields[1].n_components, 3);
  EXPECT_EQ(s.fields[1].values, m.node_fields[1].values);
  EXPECT_EQ(s.fields[2].name, "metric");
  ASSERT_EQ(s.fields[2].n_components, 9);
  EXPECT_EQ(std::vector<double>(s.fields[2].values.begin() + 45, s.fields[2].values.begin() + 54),
            (std::vector<double>{6.0, 0.25, 0.125, 0.25, 2.0, 0.5, 0.125, 0.5, 3.0}));  // node 5, row-major
  fs::remove_all(fs::path(path).parent_path());
}

TEST(MshIo, WriteErrorsNameTheFileAndLeaveNothing) {
  GmshSession session;
  OutputMesh m = sample_mesh();
  m.node_fields[0].values.pop_back();
  const std::string path = temp_path("bad.msh");
  try {
    write_msh(m, path);
    FAIL();
  } catch (const GmshError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": field 'u' has 7 values, mesh has 8 nodes x 1 components");
  }
  m = sample_mesh();
  m.quads[1][2] = 99;
  EXPECT_THROW(write_msh(m, path), GmshError);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp.msh"));
  const std::string nodir = temp_path("no/such/dir/x.msh");
  EXPECT_THROW(write_msh(sample_mesh(), nodir), GmshError);
  fs::remove_all(fs::path(path).parent_path());
}

/// A hand-written msh 2.2 file: 4 nodes, 2 triangles, one NodeData view with `values`.
std::string hand_msh(const std::string& name, const std::vector<std::string>& values,
                     bool with_elements = true) {
  std::ostringstream s;
  s << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n$EndNodes\n";
  if (with_elements) s << "$Elements\n2\n1 2 2 0 1 1 2 3\n2 2 2 0 1 1 3 4\n$EndElements\n";
  s << "$NodeData\n1\n\"p\"\n1\n0.0\n3\n0\n1\n" << values.size() << "\n";
  for (std::size_t i = 0; i < values.size(); ++i) s << i + 1 << " " << values[i] << "\n";
  s << "$EndNodeData\n";
  const std::string path = temp_path(name);
  std::ofstream(path) << s.str();
  return path;
}

TEST(MshIo, ReadErrors) {
  GmshSession session;
  const std::string good = hand_msh("good.msh", {"1", "2", "3", "4"});
  const MshSolution s = read_msh_solution(good);
  ASSERT_EQ(s.fields.size(), 1u);
  EXPECT_EQ(s.fields[0].name, "p");
  EXPECT_EQ(s.fields[0].values, (std::vector<double>{1, 2, 3, 4}));
  auto message = [](const std::string& path) {
    try {
      (void)read_msh_solution(path);
    } catch (const GmshError& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  const std::string missing = temp_path("missing.msh");
  EXPECT_EQ(message(missing), missing + ": no such file");
  const std::string short_field = hand_msh("short.msh", {"1", "2", "3"});
  EXPECT_EQ(message(short_field), short_field + ": field 'p' has 3 values, mesh has 4 nodes");
  const std::string nan = hand_msh("nan.msh", {"1", "nan", "3", "4"});
  EXPECT_EQ(message(nan), nan + ": field 'p' has value nan at node 2");
  const std::string empty = temp_path("empty.msh");
  std::ofstream(empty) << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  EXPECT_EQ(message(empty), empty + ": no mesh (0 nodes)");
  fs::remove_all(fs::path(good).parent_path());
}

}  // namespace
}  // namespace aniquad

namespace aniquad {
namespace {

/// A meshed unit square written by Gmsh itself in the format given (with a NodeData view "u"
/// in the msh 4.1 ones).
std::string gmsh_written(const std::string& name, double version, bool binary, bool parametric) {
  const std::string path = temp_path(name);
  GmshSession session;
  gmsh::model::add("scan_" + name);
  gmsh::model::occ::addRectangle(0, 0, 0, 1, 1);
  gmsh::model::occ::synchronize();
  gmsh::model::mesh::generate(2);
  gmsh::option::setNumber("Mesh.MshFileVersion", version);
  gmsh::option::setNumber("Mesh.Binary", binary ? 1 : 0);
  gmsh::option::setNumber("Mesh.SaveParametric", parametric ? 1 : 0);
  gmsh::write(path);
  if (version > 4.05) {
    std::vector<std::size_t> tags;
    std::vector<double> xyz, par;
    gmsh::model::mesh::getNodes(tags, xyz, par);
    std::vector<double> u(tags.size());
    for (std::size_t i = 0; i < tags.size(); ++i) u[i] = xyz[3 * i];
    std::string model;
    gmsh::model::getCurrent(model);
    const int v = gmsh::view::add("u");
    gmsh::view::addHomogeneousModelData(v, 0, model, "NodeData", tags, u, 0.0, 1);
    gmsh::option::setNumber("PostProcessing.SaveMesh", 0);
    gmsh::view::write(v, path, true);
    gmsh::option::setNumber("PostProcessing.SaveMesh", 1);
    gmsh::view::remove(v);
  }
  gmsh::model::remove();
  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::option::setNumber("Mesh.Binary", 0);
  gmsh::option::setNumber("Mesh.SaveParametric", 0);
  return path;
}

std::string scan_error(const std::string& path) {
  try {
    check_msh_file(path);
  } catch (const GmshError& e) {
    return e.what();
  }
  return "";
}

// What Gmsh writes passes the pre-scan in every format; what it would crash or stall on is
// refused with the file named ("… (a corrupt file)").
TEST(MshScan, GmshWrittenFilesPassAndCorruptReferencesAreRefused) {
  for (const auto& [name, version, binary, parametric] : {std::tuple{"a22.msh", 2.2, false, false},
                                                          {"b22.msh", 2.2, true, false},
                                                          {"a40.msh", 4.0, false, false},
                                                          {"a41.msh", 4.1, false, false},
                                                          {"b41.msh", 4.1, true, false},
                                                          {"a41p.msh", 4.1, false, true},
                                                          {"b41p.msh", 4.1, true, true}}) {
    SCOPED_TRACE(name);
    const std::string p = gmsh_written(name, version, binary, parametric);
    EXPECT_EQ(scan_error(p), "");
    if (version > 4.05) {
      GmshSession session;
      const MshSolution s = read_msh_solution(p);
      ASSERT_EQ(s.fields.size(), 1u);
      EXPECT_EQ(s.fields[0].values.size(), s.mesh.n_nodes());
    }
  }
  // ASCII 4.1 with one triangle's node replaced by -1, then by a tag past the largest.
  const std::string text = [] {
    std::ifstream in(gmsh_written("c41.msh", 4.1, false, false));
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  // The first element line of the first surface block of $Elements.
  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::size_t at = 0;
  while (at < lines.size() && lines[at] != "$Elements") ++at;
  ASSERT_LT(at + 2, lines.size());
  std::size_t k = at + 2;  // past the section header: a block header
  for (;;) {
    ASSERT_LT(k, lines.size());
    std::istringstream h(lines[k]);
    int dim = 0, tag = 0, type = 0;
    std::size_t count = 0;
    h >> dim >> tag >> type >> count;
    if (dim == 2) break;
    k += 1 + count;
  }
  const std::string line = lines[k + 1];
  const auto space = line.find_last_of(' ', line.find_last_not_of(' '));
  for (const std::string& bad : {std::string("-1"), std::string("99999")}) {
    std::vector<std::string> broken = lines;
    broken[k + 1] = line.substr(0, space + 1) + bad;
    const std::string p = temp_path("bad" + bad + ".msh");
    std::ofstream out(p);
    for (const std::string& l : broken) out << l << "\n";
    out.close();
    EXPECT_NE(scan_error(p).find("names node " + bad + ", not a node of the file (a corrupt file)"),
              std::string::npos)
        << scan_error(p) << "\n"
        << line;
  }
}

}  // namespace
}  // namespace aniquad
