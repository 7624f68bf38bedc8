// The XDMF3 sidecars: Uniform Grids whose DataItems point into the HDF5 file. Built with
// pugixml so names are escaped properly; the layouts are the ones verified with meshio and
// dolfinx 0.5 (tests/fe_bridge/dolfinx_area.py and dolfinx_tags.py read them). The solver's file
// has the mesh grid and, beside it, one grid per set of tags as dolfinx's read_meshtags wants
// them (the entities as node lists into the same geometry, the tag as the first attribute);
// meshio reads one grid per file, so the mesh alone is also in `<stem>.mesh.xdmf`.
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
/// A grid of tags for dolfinx's read_meshtags: the cells (or edges) and one Int attribute.
void tag_grid(pugi::xml_node domain, const std::string& name, const char* topology_type, std::int64_t n,
              int nv, const std::string& cells, const std::string& values, const std::string& h5,
              const Layout& g) {
  pugi::xml_node grid = domain.append_child("Grid");
  grid.append_attribute("Name") = name.c_str();
  grid.append_attribute("GridType") = "Uniform";
  pugi::xml_node topo = grid.append_child("Topology");
  topo.append_attribute("TopologyType") = topology_type;
  topo.append_attribute("NumberOfElements") = static_cast<long long>(n);
  topo.append_attribute("NodesPerElement") = nv;
  data_item(topo, fmt::format("{} {}", n, nv), true, 8, h5, cells);
  pugi::xml_node geom = grid.append_child("Geometry");
  geom.append_attribute("GeometryType") = "XYZ";
  data_item(geom, fmt::format("{} 3", g.n_nodes), false, 8, h5, "/Mesh/geometry");
  attribute(grid, name, "Scalar", "Cell", std::to_string(n), true, 4, h5, values);
}
}  // namespace

void write_xdmf(const std::string& path, const std::string& h5_name, const Layout& g, XdmfKind kind,
                const std::string& error_name) {
  const bool background = kind == XdmfKind::Background;
  // The triangles make the main grid only when there are no quads (a partial result).
  const bool tris = background || (g.n_quads == 0 && g.n_triangles > 0);
  const std::int64_t n_cells = tris ? g.n_triangles : g.n_quads;
  const int nv = tris ? 3 : g.order2 ? 9 : 4;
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
  const char* cell_type = tris ? "Triangle" : g.order2 ? "Quadrilateral_9" : "Quadrilateral";
  topo.append_attribute("TopologyType") = cell_type;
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

  if (kind == XdmfKind::Solver) {
    pugi::xml_node domain = xdmf.child("Domain");
    const std::string cells = group + (tris ? "/triangles" : "/topology");
    tag_grid(domain, "patches", cell_type, n_cells, nv, cells, group + "/patch", h5_name, g);
    if (!tris && g.has_physical_surfaces)
      tag_grid(domain, "physical_surfaces", cell_type, n_cells, nv, cells, "/Mesh/physical", h5_name, g);
    if (g.n_edges > 0) {
      // dolfinx matches a facet by all its nodes: 3-node edges on a second-order mesh.
      const char* edge_type = g.order2 ? "Edge_3" : "PolyLine";
      const int ne = g.order2 ? 3 : 2;
      tag_grid(domain, "curves", edge_type, g.n_edges, ne, "/Boundary/edges", "/Boundary/curve", h5_name, g);
      if (g.has_physical_curves)
        tag_grid(domain, "physical_curves", edge_type, g.n_edges, ne, "/Boundary/edges", "/Boundary/physical",
                 h5_name, g);
    }
  }

  if (!doc.save_file(path.c_str(), "  "))
    throw IoError(fmt::format("{}: cannot write the XDMF file", error_name));
}

}  // namespace aniquad::io::detail
