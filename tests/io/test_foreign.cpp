// Interoperability: meshio reads our XDMF; we read meshio-written and dolfinx-layout files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "io/io_error.hpp"
#include "io/read_mesh.hpp"
#include "io/write_h5.hpp"
#include "tests/io/io_fixtures.hpp"

namespace aniquad::io {
namespace {
using test::TempDir;

TEST(IoForeign, MeshioReadsOurXdmf) {
  TempDir dir("meshio_ours");
  const OutputMesh m = test::sample_mesh();
  write_h5(m, dir.file("plate.h5"));
  std::string out;
  const int rc = test::run_python(dir, R"(
import json, meshio
m = meshio.read('plate.mesh.xdmf')
print(json.dumps({'types': [c.type for c in m.cells], 'n_points': len(m.points),
                  'points': m.points.tolist(), 'quads': m.cells[0].data.tolist(),
                  'point_data': sorted(m.point_data.keys()),
                  'metric_shape': list(m.point_data['metric'].shape),
                  'patch': m.cell_data['patch'][0].tolist()}))
b = meshio.read('plate.background.xdmf')
print(json.dumps({'types': [c.type for c in b.cells], 'tris': b.cells[0].data.tolist()}))
)",
                                  out);
  ASSERT_EQ(rc, 0) << out;
  const auto nl = out.find('\n');
  const auto j = nlohmann::json::parse(out.substr(0, nl));
  const auto bg = nlohmann::json::parse(out.substr(nl + 1));
  EXPECT_EQ(bg["types"], nlohmann::json::array({"triangle"}));
  ASSERT_EQ(bg["tris"].size(), m.triangles.size());
  EXPECT_EQ(bg["tris"][3].get<std::vector<std::int64_t>>(),
            std::vector<std::int64_t>(m.triangles[3].begin(), m.triangles[3].end()));
  EXPECT_EQ(j["types"], nlohmann::json::array({"quad"}));
  ASSERT_EQ(j["n_points"], m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(j["points"][i][k].get<double>(), m.nodes[i][k]);
  ASSERT_EQ(j["quads"].size(), m.quads.size());
  for (std::size_t c = 0; c < m.quads.size(); ++c)
    EXPECT_EQ(j["quads"][c].get<std::vector<std::int64_t>>(),
              std::vector<std::int64_t>(m.quads[c].begin(), m.quads[c].end()));
  EXPECT_EQ(j["point_data"], nlohmann::json::array({"metric", "u", "vel"}));
  EXPECT_EQ(j["metric_shape"], nlohmann::json::array({20, 6}));
  EXPECT_EQ(j["patch"].get<std::vector<int>>(), m.quad_patch);
}

TEST(IoForeign, ReadsMeshioWrittenQuads) {
  TempDir dir("meshio_quads");
  std::string out;
  // A 2x1 quad strip in the XY plane (2-D points), scalar and vector point data.
  const int rc = test::run_python(dir, R"(
import meshio, numpy as np
pts = np.array([[0, 0], [1, 0], [2, 0], [0, 1], [1, 1], [2, 1]], dtype=float)
cells = [('quad', np.array([[0, 1, 4, 3], [1, 2, 5, 4]]))]
u = pts[:, 0] ** 2 + 3 * pts[:, 1]
v = np.column_stack([pts[:, 1], -pts[:, 0], np.ones(6)])
meshio.write('m.xdmf', meshio.Mesh(pts, cells, point_data={'u': u, 'v': v}))
)",
                                  out);
  ASSERT_EQ(rc, 0) << out;
  const std::string x = test::read_bytes(dir.file("m.xdmf"));
  ASSERT_NE(x.find("Name=\"Grid\""), std::string::npos) << x;  // meshio's own layout
  ASSERT_NE(x.find("m.h5:/data"), std::string::npos) << x;
  const Solution s = read_solution(dir.file("m.xdmf"));
  ASSERT_EQ(s.mesh.n_nodes(), 6u);
  EXPECT_EQ(s.mesh.nodes[5], Vec3(2, 1, 0));
  ASSERT_EQ(s.mesh.n_cells(), 2u);
  EXPECT_EQ(s.mesh.cell_nodes, (std::vector<std::int64_t>{0, 1, 4, 3, 1, 2, 5, 4}));
  ASSERT_EQ(s.fields.size(), 2u);
  EXPECT_EQ(s.fields[0].name, "u");
  EXPECT_EQ(s.fields[0].n_components, 1);
  EXPECT_EQ(s.fields[0].at(4), 1.0 + 3.0);
  EXPECT_EQ(s.fields[1].name, "v");
  EXPECT_EQ(s.fields[1].n_components, 3);
  EXPECT_EQ(s.fields[1].at(2, 1), -2.0);
}

TEST(IoForeign, ReadsMeshioMixedTrianglesAndQuads) {
  TempDir dir("meshio_mixed");
  std::string out;
  const int rc = test::run_python(dir, R"(
import meshio, numpy as np
pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0]], dtype=float)
cells = [('quad', np.array([[0, 1, 2, 3]])), ('triangle', np.array([[1, 4, 2]]))]
meshio.write('x.xdmf', meshio.Mesh(pts, cells, point_data={'t': np.arange(5.0)}))
)",
                                  out);
  ASSERT_EQ(rc, 0) << out;
  const Solution s = read_solution(dir.file("x.xdmf"));
  ASSERT_EQ(s.mesh.n_cells(), 2u);
  EXPECT_EQ(s.mesh.cell_size(0), 4);
  EXPECT_EQ(s.mesh.cell_size(1), 3);
  EXPECT_EQ(s.mesh.cell_nodes, (std::vector<std::int64_t>{0, 1, 2, 3, 1, 4, 2}));
  EXPECT_EQ(s.fields.at(0).values, (std::vector<double>{0, 1, 2, 3, 4}));
}

// The layout dolfinx 0.5 writes with XDMFFile.write_mesh + write_function at two times.
constexpr const char* kDolfinxXdmf = R"XDMF(<?xml version="1.0"?>
<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>
<Xdmf Version="3.0" xmlns:xi="http://www.w3.org/2001/XInclude">
  <Domain>
    <Grid Name="mesh" GridType="Uniform">
      <Topology TopologyType="Quadrilateral" NumberOfElements="4" NodesPerElement="4">
        <DataItem Dimensions="4 4" NumberType="Int" Format="HDF">sol.h5:/Mesh/mesh/topology</DataItem>
      </Topology>
      <Geometry GeometryType="XY">
        <DataItem Dimensions="9 2" Format="HDF">sol.h5:/Mesh/mesh/geometry</DataItem>
      </Geometry>
    </Grid>
    <Grid Name="u" GridType="Collection" CollectionType="Temporal">
      <Grid Name="u" GridType="Uniform">
        <xi:include xpointer="xpointer(/Xdmf/Domain/Grid[@GridType='Uniform'][1]/*[self::Topology or self::Geometry])" />
        <Time Value="0" />
        <Attribute Name="u" AttributeType="Scalar" Center="Node">
          <DataItem Dimensions="9 1" Format="HDF">sol.h5:/Function/u/0</DataItem>
        </Attribute>
      </Grid>
      <Grid Name="u" GridType="Uniform">
        <xi:include xpointer="xpointer(/Xdmf/Domain/Grid[@GridType='Uniform'][1]/*[self::Topology or self::Geometry])" />
        <Time Value="1" />
        <Attribute Name="u" AttributeType="Scalar" Center="Node">
          <DataItem Dimensions="9 1" Format="HDF">sol.h5:/Function/u/1</DataItem>
        </Attribute>
      </Grid>
    </Grid>
  </Domain>
</Xdmf>
)XDMF";

TEST(IoForeign, ReadsDolfinxLayoutLastTimeStep) {
  TempDir dir("dolfinx");
  std::string out;
  const int rc = test::run_python(dir, R"(
import h5py, numpy as np
x, y = np.meshgrid([0.0, 0.5, 1.0], [0.0, 0.5, 1.0])
geo = np.column_stack([x.ravel(), y.ravel()])
topo = np.array([[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]], dtype=np.int64)
with h5py.File('sol.h5', 'w') as f:
    f['/Mesh/mesh/geometry'] = geo
    f['/Mesh/mesh/topology'] = topo
    f['/Function/u/0'] = np.zeros((9, 1))
    f['/Function/u/1'] = (1 + geo[:, 0] ** 2 + 2 * geo[:, 1] ** 2).reshape(9, 1)
)",
                                  out);
  ASSERT_EQ(rc, 0) << out;
  test::write_bytes(dir.file("sol.xdmf"), kDolfinxXdmf);
  const Solution s = read_solution(dir.file("sol.xdmf"));
  ASSERT_EQ(s.mesh.n_nodes(), 9u);
  EXPECT_EQ(s.mesh.nodes[5], Vec3(1.0, 0.5, 0.0));
  ASSERT_EQ(s.mesh.n_cells(), 4u);
  EXPECT_EQ(s.mesh.cell_nodes[8], 3);
  ASSERT_EQ(s.fields.size(), 1u);
  EXPECT_EQ(s.fields[0].name, "u");
  EXPECT_EQ(s.fields[0].n_components, 1);
  for (std::size_t i = 0; i < 9; ++i) {
    const Vec3& p = s.mesh.nodes[i];
    EXPECT_DOUBLE_EQ(s.fields[0].at(i), 1 + p.x() * p.x() + 2 * p.y() * p.y()) << "node " << i;
  }
}

TEST(IoForeign, DolfinxFieldWithWrongSizeIsNamed) {
  TempDir dir("dolfinx_bad");
  std::string out;
  const int rc = test::run_python(dir, R"(
import h5py, numpy as np
with h5py.File('sol.h5', 'w') as f:
    f['/Mesh/mesh/geometry'] = np.random.default_rng(1).random((9, 2))
    f['/Mesh/mesh/topology'] = np.array([[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]])
    f['/Function/u/0'] = np.zeros((9, 1))
    f['/Function/u/1'] = np.zeros((8, 1))
)",
                                  out);
  ASSERT_EQ(rc, 0) << out;
  std::string x = kDolfinxXdmf;
  x.replace(x.rfind("Dimensions=\"9 1\""), 16, "Dimensions=\"8 1\"");
  test::write_bytes(dir.file("sol.xdmf"), x);
  try {
    (void)read_solution(dir.file("sol.xdmf"));
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("sol.xdmf") + ": field 'u' has 8 values, mesh has 9 nodes");
  }
}

}  // namespace
}  // namespace aniquad::io
