// read_solution: XDMF3 parsed with pugixml, data from HDF5 (or inline XML). Handles the
// layouts of aniquad (Grid "mesh"), meshio (Grid "Grid", /data0…) and dolfinx (mesh grid plus
// temporal collections of grids that xi:include its topology and carry /Function/<u>/<t>).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <pugixml.hpp>
#include <sstream>

#include "io/h5_util.hpp"
#include "io/read_mesh.hpp"
#include "mesher/core/input_file.hpp"

namespace aniquad::io {

namespace {
namespace fs = std::filesystem;

bool iequals(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

struct Data {
  std::vector<hsize_t> dims;
  std::vector<double> values;
  [[nodiscard]] std::size_t rows() const { return dims.empty() ? 1 : dims[0]; }
};

class XdmfReader {
 public:
  explicit XdmfReader(std::string path) : path_(std::move(path)), dir_(fs::path(path_).parent_path()) {}

  Solution read();

 private:
  std::string path_;
  fs::path dir_;
  std::map<std::string, std::unique_ptr<h5::Hid>> files_;
  std::size_t split_ = 1;  ///< mesh cells per file cell: 4 for Quadrilateral_9

  [[noreturn]] void fail(const std::string& what) const { throw IoError(fmt::format("{}: {}", path_, what)); }
  Data item(pugi::xml_node parent, const std::string& what);
  std::vector<hsize_t> declared_dims(pugi::xml_node it, const std::string& what) const;
  hid_t open_h5(const std::string& file);
  void read_geometry(pugi::xml_node grid, FeMesh& mesh);
  void read_topology(pugi::xml_node grid, FeMesh& mesh);
  void read_attributes(pugi::xml_node grid, Solution& s, bool is_mesh_grid);
};

std::vector<hsize_t> XdmfReader::declared_dims(pugi::xml_node it, const std::string& what) const {
  std::vector<hsize_t> dims;
  std::istringstream in(it.attribute("Dimensions").value());
  long long d = 0;
  while (in >> d) {
    if (d < 0) fail(what + ": negative Dimensions");
    dims.push_back(static_cast<hsize_t>(d));
  }
  if (!in.eof()) fail(what + ": bad Dimensions '" + std::string(it.attribute("Dimensions").value()) + "'");
  return dims;
}

hid_t XdmfReader::open_h5(const std::string& file) {
  auto& slot = files_[file];
  if (!slot) slot = std::make_unique<h5::Hid>(h5::open_read(file));
  return slot->get();
}

Data XdmfReader::item(pugi::xml_node parent, const std::string& what) {
  pugi::xml_node it = parent.child("DataItem");
  if (!it) fail(what + ": no DataItem");
  if (it.attribute("Reference") ||
      (it.attribute("ItemType") && !iequals(it.attribute("ItemType").value(), "Uniform")))
    fail(what + ": DataItem type not supported (only plain HDF or XML data)");
  const std::vector<hsize_t> dims = declared_dims(it, what);
  const std::string format = it.attribute("Format") ? it.attribute("Format").value() : "XML";
  std::string text = it.text().get();
  text.erase(0, text.find_first_not_of(" \t\r\n"));
  text.erase(text.find_last_not_of(" \t\r\n") + 1);
  Data d;
  if (iequals(format, "HDF")) {
    const std::size_t colon = text.find(":/");
    if (colon == std::string::npos) fail(what + ": HDF DataItem '" + text + "' is not file.h5:/path");
    const fs::path h5 = fs::path(text.substr(0, colon));
    const std::string file = (h5.is_absolute() ? h5 : dir_ / h5).string();
    const std::string dataset = text.substr(colon + 1);
    h5::Array<double> a = h5::read_doubles(open_h5(file), file, dataset, {1, 2, 3});
    d.dims = a.dims;
    d.values = std::move(a.values);
    hsize_t want = 1;
    for (hsize_t x : dims) want *= x;
    if (!dims.empty() && (want != d.values.size() || dims[0] != d.rows()))
      throw IoError(fmt::format("{}: {}: shape {}, but {} declares Dimensions {}", file, dataset,
                                h5::shape_str(d.dims), path_, it.attribute("Dimensions").value()));
  } else if (iequals(format, "XML")) {
    if (dims.empty()) fail(what + ": inline DataItem without Dimensions");
    std::istringstream in(text);
    std::string tok;
    while (in >> tok) {
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (*end != '\0') fail(what + ": bad number '" + tok + "'");
      if (!std::isfinite(v))
        fail(fmt::format("{}: non-finite value {} at flat index {}", what, v, d.values.size()));
      d.values.push_back(v);
    }
    d.dims = dims;
    hsize_t want = 1;
    for (hsize_t x : dims) want *= x;
    if (want != d.values.size())
      fail(fmt::format("{}: {} inline values, Dimensions say {}", what, d.values.size(), want));
  } else {
    fail(what + ": DataItem Format '" + format + "' not supported");
  }
  return d;
}

void XdmfReader::read_geometry(pugi::xml_node grid, FeMesh& mesh) {
  pugi::xml_node g = grid.child("Geometry");
  std::string type =
      g.attribute("GeometryType") ? g.attribute("GeometryType").value() : g.attribute("Type").value();
  if (type.empty()) type = "XYZ";
  const int dim = iequals(type, "XYZ") ? 3 : iequals(type, "XY") ? 2 : 0;
  if (dim == 0) fail("Geometry: GeometryType '" + type + "' not supported (XY or XYZ)");
  const Data d = item(g, "Geometry");
  if (d.values.size() != d.rows() * static_cast<std::size_t>(dim))
    fail(fmt::format("Geometry: shape {}, expected N x {}", h5::shape_str(d.dims), dim));
  mesh.nodes.resize(d.rows());
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    mesh.nodes[i] = Vec3(d.values[dim * i], d.values[dim * i + 1], dim == 3 ? d.values[dim * i + 2] : 0.0);
}

/// A second-order quad (corners 0–3, middles of edges 01 12 23 30, centre: VTK's and Gmsh's
/// order) as the four bilinear quads its nine nodes span, in its orientation: a Q2 or
/// Q1-on-curved-geometry solution is then a nodal field on a Q1 mesh, every node used.
void add_quad9(FeMesh& mesh, const std::array<std::int64_t, 9>& n) {
  const auto [c0, c1, c2, c3, m01, m12, m23, m30, ctr] = n;
  mesh.add_cell({c0, m01, ctr, m30});
  mesh.add_cell({m01, c1, m12, ctr});
  mesh.add_cell({ctr, m12, c2, m23});
  mesh.add_cell({m30, ctr, m23, c3});
}

void XdmfReader::read_topology(pugi::xml_node grid, FeMesh& mesh) {
  pugi::xml_node t = grid.child("Topology");
  const std::string type =
      t.attribute("TopologyType") ? t.attribute("TopologyType").value() : t.attribute("Type").value();
  const Data d = item(t, "Topology");
  const auto nn = static_cast<std::int64_t>(mesh.nodes.size());
  auto id = [&](std::size_t k) {
    const double v = d.values[k];
    if (v != std::floor(v) || v < 0 || v >= static_cast<double>(nn))
      fail(fmt::format("Topology: entry {} is node {}, mesh has {} nodes", k, v, nn));
    return static_cast<std::int64_t>(v);
  };
  auto add = [&](std::size_t first, int nv) {
    for (int k = 0; k < nv; ++k) mesh.cell_nodes.push_back(id(first + static_cast<std::size_t>(k)));
    mesh.cell_offsets.push_back(static_cast<std::int64_t>(mesh.cell_nodes.size()));
  };
  const int nv = iequals(type, "Quadrilateral") ? 4 : iequals(type, "Triangle") ? 3 : 0;
  if (iequals(type, "Quadrilateral_9")) {
    if (d.values.size() != d.rows() * 9 || (d.dims.size() == 2 && d.dims[1] != 9))
      fail(fmt::format("Topology: shape {}, expected cells x 9", h5::shape_str(d.dims)));
    split_ = 4;
    for (std::size_t c = 0; c < d.rows(); ++c) {
      std::array<std::int64_t, 9> n{};
      for (std::size_t k = 0; k < 9; ++k) n[k] = id(9 * c + k);
      add_quad9(mesh, n);
    }
  } else if (nv > 0) {
    if (d.values.size() != d.rows() * static_cast<std::size_t>(nv) ||
        (d.dims.size() == 2 && d.dims[1] != static_cast<hsize_t>(nv)))
      fail(fmt::format("Topology: shape {}, expected cells x {}", h5::shape_str(d.dims), nv));
    for (std::size_t c = 0; c < d.rows(); ++c) add(c * static_cast<std::size_t>(nv), nv);
  } else if (iequals(type, "Mixed")) {
    // Mixed: [xdmf type id, nodes…]; 1 polyvertex / 2 polyline carry a count first and are
    // skipped (lower-dimensional), 4 triangle, 5 quadrilateral.
    for (std::size_t k = 0; k < d.values.size();) {
      const auto code = static_cast<int>(d.values[k]);
      if (code == 4 || code == 5) {
        if (k + static_cast<std::size_t>(code - 1) >= d.values.size())
          fail("Topology: Mixed data ends inside a cell");
        add(k + 1, code - 1);
        k += static_cast<std::size_t>(code);
      } else if ((code == 1 || code == 2) && k + 1 < d.values.size()) {
        k += 2 + static_cast<std::size_t>(d.values[k + 1]);
      } else {
        fail(fmt::format("Topology: Mixed cell type {} not supported", code));
      }
    }
  } else {
    fail("Topology: TopologyType '" + type +
         "' not supported (Triangle, Quadrilateral, Quadrilateral_9, Mixed)");
  }
}

void XdmfReader::read_attributes(pugi::xml_node grid, Solution& s, bool is_mesh_grid) {
  const std::size_t n = s.mesh.n_nodes();
  for (pugi::xml_node a : grid.children("Attribute")) {
    const std::string name = a.attribute("Name").value();
    const std::string center = a.attribute("Center") ? a.attribute("Center").value() : "Node";
    const std::string what = "Attribute '" + name + "'";
    if (iequals(center, "Cell") && is_mesh_grid && name == "patch") {
      const Data d = item(a, what);
      if (d.values.size() * split_ != s.mesh.n_cells())
        fail(fmt::format("{}: {} values, mesh has {} cells", what, d.values.size(),
                         s.mesh.n_cells() / split_));
      s.mesh.cell_tags.clear();
      for (const double v : d.values) s.mesh.cell_tags.insert(s.mesh.cell_tags.end(), split_, v);
      continue;
    }
    if (!iequals(center, "Node")) continue;
    Data d = item(a, what);
    if (d.rows() != n || n == 0 || d.values.size() % n != 0)
      fail(fmt::format("field '{}' has {} values, mesh has {} nodes", name, d.rows(), n));
    NodalField f{name, static_cast<int>(d.values.size() / n), std::move(d.values)};
    // A later time step of the same field replaces the earlier one (the last is the solution).
    auto same =
        std::find_if(s.fields.begin(), s.fields.end(), [&](const NodalField& x) { return x.name == name; });
    if (same != s.fields.end())
      *same = std::move(f);
    else
      s.fields.push_back(std::move(f));
  }
}

Solution XdmfReader::read() {
  if (const std::string why = unreadable_reason(path_); !why.empty()) fail(why);
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_file(path_.c_str());
  if (r.status == pugi::status_file_not_found || r.status == pugi::status_io_error)
    fail("cannot open: no such file or not readable");
  if (!r) fail(fmt::format("not valid XML ({} at byte {})", r.description(), r.offset));
  pugi::xml_node domain = doc.child("Xdmf").child("Domain");
  if (!domain) fail("not an XDMF file (no Xdmf/Domain)");
  std::vector<pugi::xml_node> grids;
  for (const pugi::xpath_node& x : domain.select_nodes(".//Grid")) grids.push_back(x.node());
  // The grid named "mesh" (aniquad, dolfinx) if any, else the first with its own mesh (meshio).
  pugi::xml_node mesh_grid;
  for (pugi::xml_node g : grids) {
    if (!g.child("Topology") || !g.child("Geometry")) continue;
    if (std::string(g.attribute("Name").value()) == "mesh") {
      mesh_grid = g;
      break;
    }
    if (!mesh_grid) mesh_grid = g;
  }
  if (!mesh_grid) fail("no Grid with a Topology and a Geometry");
  Solution s;
  read_geometry(mesh_grid, s.mesh);
  read_topology(mesh_grid, s.mesh);
  read_attributes(mesh_grid, s, true);
  // Grids without their own geometry (dolfinx/meshio time steps) share the mesh's nodes.
  for (pugi::xml_node g : grids)
    if (g != mesh_grid && !g.child("Geometry") && g.child("Attribute")) read_attributes(g, s, false);
  return s;
}

Solution from_h5(const std::string& path) {
  OutputMesh m = read_h5_mesh(path, {.provenance = false, .watched = false});  // read_solution watches
  Solution s;
  s.mesh.nodes = std::move(m.nodes);
  const bool quads = !m.quads.empty() || m.triangles.empty();
  if (quads && !m.quad_high.empty()) {  // order 2: four bilinear quads per quad
    for (std::size_t c = 0; c < m.quads.size(); ++c) {
      const auto& q = m.quads[c];
      const auto& h = m.quad_high[c];
      add_quad9(s.mesh, {q[0], q[1], q[2], q[3], h[0], h[1], h[2], h[3], h[4]});
      if (c < m.quad_patch.size()) s.mesh.cell_tags.insert(s.mesh.cell_tags.end(), 4, m.quad_patch[c]);
    }
  } else if (quads) {
    for (const auto& q : m.quads) s.mesh.add_cell({q[0], q[1], q[2], q[3]});
    s.mesh.cell_tags = std::move(m.quad_patch);
  } else {
    for (const auto& t : m.triangles) s.mesh.add_cell({t[0], t[1], t[2]});
    s.mesh.cell_tags = std::move(m.triangle_patch);
  }
  s.fields = std::move(m.node_fields);
  return s;
}
}  // namespace

Solution read_solution(const std::string& path) {
  const h5::ReadWatchdog watchdog(path);
  h5::QuietErrors quiet;
  const std::string ext = fs::path(path).extension().string();
  if (iequals(ext, ".h5") || iequals(ext, ".hdf5")) return from_h5(path);
  return XdmfReader(path).read();
}

}  // namespace aniquad::io
