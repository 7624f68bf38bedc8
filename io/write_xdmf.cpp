// The XDMF3 sidecar: one Uniform Grid whose DataItems point into the HDF5 file. Built with
// pugixml so names are escaped properly; the layout is the one verified with meshio and
// dolfinx 0.5 (tests/fe_bridge/dolfinx_area.py reads it).
#include <fmt/format.h>

#include <pugixml.hpp>

#include "io/io_error.hpp"
#include "io/write_detail.hpp"

namespace aniquad::io::detail {

namespace {
void data_item(pugi::xml_node parent, const std::string& dims, bool is_int, int precision,
               const std::string& h5_name, const std::string& dataset) {
  pugi::xml_node d = parent.append_child("DataItem");
  d.append_attribute("Dimensions") = dims.c_str();
  d.append_attribute("NumberType") = is_int ? "Int" : "Float";
  d.append_attribute("Precision") = precision;
  d.append_attribute("Format") = "HDF";
  d.append_child(pugi::node_pcdata).set_value((h5_name + ":" + dataset).c_str());
}

void attribute(pugi::xml_node grid, const std::string& name, const char* type, const char* center,
               const std::string& dims, bool is_int, int precision, const std::string& h5_name,
               const std::string& dataset) {
  pugi::xml_node a = grid.append_child("Attribute");
  a.append_attribute("Name") = name.c_str();
  a.append_attribute("AttributeType") = type;
  a.append_attribute("Center") = center;
  data_item(a, dims, is_int, precision, h5_name, dataset);
}

const char* attribute_type(int n_components) {
  switch (n_components) {
    case 1:
      return "Scalar";
    case 3:
      return "Vector";
    case 6:
      return "Tensor6";
    case 9:
      return "Tensor";
    default:
      return "Matrix";
  }
}

void node_attributes(pugi::xml_node grid, const std::string& h5, const Layout& g) {
  const std::string n = std::to_string(g.n_nodes);
  if (g.has_metric) attribute(grid, "metric", "Tensor6", "Node", n + " 6", false, 8, h5, "/Mesh/metric");
  for (const FieldInfo& f : g.fields) {
    const std::string dims = f.n_components == 1 ? n : fmt::format("{} {}", n, f.n_components);
    attribute(grid, f.name, attribute_type(f.n_components), "Node", dims, false, 8, h5, "/Fields/" + f.name);
  }
}
}  // namespace

void write_xdmf(const std::string& path, const std::string& h5_name, const Layout& g, bool background,
                const std::string& error_name) {
  // The triangles make the main grid only when there are no quads (a partial result).
  const bool tris = background || (g.n_quads == 0 && g.n_triangles > 0);
  const std::int64_t n_cells = tris ? g.n_triangles : g.n_quads;
  const int nv = tris ? 3 : 4;
  const std::string group = tris ? "/Background" : "/Mesh";

  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  pugi::xml_node xdmf = doc.append_child("Xdmf");
  xdmf.append_attribute("Version") = "3.0";
  xdmf.append_attribute("xmlns:xi") = "http://www.w3.org/2001/XInclude";
  pugi::xml_node grid = xdmf.append_child("Domain").append_child("Grid");
  grid.append_attribute("Name") = background ? "background" : "mesh";
  grid.append_attribute("GridType") = "Uniform";

  pugi::xml_node topo = grid.append_child("Topology");
  topo.append_attribute("TopologyType") = tris ? "Triangle" : "Quadrilateral";
  topo.append_attribute("NumberOfElements") = static_cast<long long>(n_cells);
  topo.append_attribute("NodesPerElement") = nv;
  data_item(topo, fmt::format("{} {}", n_cells, nv), true, 8, h5_name,
            group + (tris ? "/triangles" : "/topology"));
  pugi::xml_node geom = grid.append_child("Geometry");
  geom.append_attribute("GeometryType") = "XYZ";
  data_item(geom, fmt::format("{} 3", g.n_nodes), false, 8, h5_name, "/Mesh/geometry");

  attribute(grid, "patch", "Scalar", "Cell", std::to_string(n_cells), true, 4, h5_name, group + "/patch");
  if (!tris && g.has_quality)
    attribute(grid, "quality", "Scalar", "Cell", std::to_string(n_cells), false, 8, h5_name, "/Mesh/quality");
  node_attributes(grid, h5_name, g);

  if (!doc.save_file(path.c_str(), "  "))
    throw IoError(fmt::format("{}: cannot write the XDMF file", error_name));
}

}  // namespace aniquad::io::detail
