#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "mesher/gmsh/detail.hpp"
#include "mesher/gmsh/msh_io.hpp"

namespace aniquad {
namespace {
using gmsh_detail::guarded;
using gmsh_detail::ViewGuard;

void check_sizes(const OutputMesh& m, const std::string& path) {
  auto fail = [&](const std::string& what) { throw GmshError(path + ": " + what); };
  if (m.quad_patch.size() != m.quads.size())
    fail(std::to_string(m.quads.size()) + " quads but " + std::to_string(m.quad_patch.size()) +
         " quad patch tags");
  if (m.triangle_patch.size() != m.triangles.size())
    fail(std::to_string(m.triangles.size()) + " triangles but " + std::to_string(m.triangle_patch.size()) +
         " triangle patch tags");
  if (m.edge_curve.size() != m.boundary_edges.size())
    fail(std::to_string(m.boundary_edges.size()) + " edges but " + std::to_string(m.edge_curve.size()) +
         " edge curve tags");
  if (!m.node_metric.empty() && m.node_metric.size() != m.nodes.size())
    fail("metric has " + std::to_string(m.node_metric.size()) + " values, mesh has " +
         std::to_string(m.nodes.size()) + " nodes");
  const auto n = static_cast<std::int64_t>(m.nodes.size());
  auto check_ids = [&](const auto& cells, const char* what) {
    for (std::size_t c = 0; c < cells.size(); ++c)
      for (std::int64_t id : cells[c])
        if (id < 0 || id >= n)
          fail(std::string(what) + " " + std::to_string(c) + " uses node " + std::to_string(id) + " of " +
               std::to_string(n));
  };
  check_ids(m.quads, "quad");
  check_ids(m.quad_high, "quad");
  if (!m.quad_high.empty() && m.quad_high.size() != m.quads.size())
    fail(std::to_string(m.quads.size()) + " quads but " + std::to_string(m.quad_high.size()) +
         " with edge nodes");
  if (!m.edge_middle.empty() && m.edge_middle.size() != m.boundary_edges.size())
    fail(std::to_string(m.boundary_edges.size()) + " edges but " + std::to_string(m.edge_middle.size()) +
         " middles");
  check_ids(m.triangles, "triangle");
  check_ids(m.boundary_edges, "edge");
  for (const NodalField& f : m.node_fields)
    if (f.n_components < 1 || f.values.size() != m.nodes.size() * static_cast<std::size_t>(f.n_components))
      fail("field '" + f.name + "' has " + std::to_string(f.values.size()) + " values, mesh has " +
           std::to_string(m.nodes.size()) + " nodes x " + std::to_string(f.n_components) + " components");
}

/// Physical groups for the solver: the model's own (members restricted to the entities the
/// mesh has, names kept) for each dimension that has any; otherwise one group per surface and
/// per curve, its tag the entity's and its name the entity's own name where it has one. Where
/// the model has physical surfaces, a surface in none gets its own group ("patch N", the next
/// free tags in surface order), so that every quad is in one (readers such as meshio need it).
/// Returns the curves in no group when the model has physical curves: their edges are not
/// written (Gmsh's own rule for a model with physical groups; the .h5 keeps every edge).
std::set<int> add_physical_groups(const OutputMesh& m, const std::set<int>& patches,
                                  const std::set<int>& curves) {
  std::set<int> ungrouped_curves;
  for (int dim = 1; dim <= 2; ++dim) {
    const std::set<int>& present = dim == 2 ? patches : curves;
    if (has_physical(m.names, dim)) {
      std::set<int> grouped;
      int next = 1;
      for (const ModelName& n : m.names) {
        if (!n.physical || n.dim != dim) continue;
        next = std::max(next, n.tag + 1);
        std::vector<int> members;
        for (int e : n.entities)
          if (present.count(e) != 0) members.push_back(e), grouped.insert(e);
        if (members.empty()) continue;
        gmsh::model::addPhysicalGroup(dim, members, n.tag);
        if (!n.name.empty()) gmsh::model::setPhysicalName(dim, n.tag, n.name);
      }
      for (int e : present) {
        if (grouped.count(e) != 0) continue;
        if (dim == 1) {
          ungrouped_curves.insert(e);
          continue;
        }
        gmsh::model::addPhysicalGroup(dim, {e}, next);
        gmsh::model::setPhysicalName(dim, next++, "patch " + std::to_string(e));
      }
      continue;
    }
    for (int e : present) {
      gmsh::model::addPhysicalGroup(dim, {e}, e);
      const std::string name = name_of(m.names, dim, e);
      if (!name.empty()) gmsh::model::setPhysicalName(dim, e, name);
    }
  }
  return ungrouped_curves;
}

/// Adds entities, nodes and elements to the current (scratch) model.
void add_mesh(const OutputMesh& m, std::vector<std::size_t>& node_tags) {
  std::set<int> patches(m.quad_patch.begin(), m.quad_patch.end());
  patches.insert(m.triangle_patch.begin(), m.triangle_patch.end());
  const std::set<int> curves(m.edge_curve.begin(), m.edge_curve.end());
  if (patches.empty()) patches.insert(1);  // a node-only mesh still needs an entity to hold its nodes
  for (int p : patches) gmsh::model::addDiscreteEntity(2, p);
  for (int c : curves) gmsh::model::addDiscreteEntity(1, c);
  const std::set<int> skipped_curves = add_physical_groups(m, patches, curves);

  // Every node lives on one entity: the lowest patch tag using it (else the lowest patch).
  std::vector<int> owner(m.nodes.size(), *patches.begin());
  std::vector<bool> owned(m.nodes.size(), false);
  auto claim = [&](std::int64_t id, int patch) {
    const auto i = static_cast<std::size_t>(id);
    if (!owned[i] || patch < owner[i]) owner[i] = patch, owned[i] = true;
  };
  for (std::size_t q = 0; q < m.quads.size(); ++q) {
    for (std::int64_t id : m.quads[q]) claim(id, m.quad_patch[q]);
    if (q < m.quad_high.size())
      for (std::int64_t id : m.quad_high[q]) claim(id, m.quad_patch[q]);
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (std::int64_t id : m.triangles[t]) claim(id, m.triangle_patch[t]);
  node_tags.resize(m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    node_tags[i] = static_cast<std::size_t>(m.node_offset) + i + 1;
  for (int p : patches) {
    std::vector<std::size_t> tags;
    std::vector<double> xyz;
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      if (owner[i] == p) {
        tags.push_back(node_tags[i]);
        xyz.insert(xyz.end(), {m.nodes[i].x(), m.nodes[i].y(), m.nodes[i].z()});
      }
    gmsh::model::mesh::addNodes(2, p, tags, xyz);
  }
  auto add_cells = [&](const auto& cells, const std::vector<int>& tag_of, int type, std::size_t first_tag,
                       const std::set<int>& skip = {}) {
    std::set<int> tags(tag_of.begin(), tag_of.end());
    for (int t : tags) {
      if (skip.count(t) != 0) continue;
      std::vector<std::size_t> elems, nodes;
      for (std::size_t c = 0; c < cells.size(); ++c)
        if (tag_of[c] == t) {
          elems.push_back(first_tag + c);
          for (std::int64_t id : cells[c]) nodes.push_back(node_tags[static_cast<std::size_t>(id)]);
        }
      gmsh::model::mesh::addElementsByType(t, type, elems, nodes);
    }
  };
  // Element tags: quads first, then triangles, then edges, all unique and positive.
  if (m.quad_high.empty()) {
    add_cells(m.quads, m.quad_patch, 3, 1);
  } else {  // Gmsh's 9-node quad (type 10): corners, edge middles 01 12 23 30, centre
    std::vector<std::array<std::int64_t, 9>> q9(m.quads.size());
    for (std::size_t q = 0; q < q9.size(); ++q) {
      std::copy(m.quads[q].begin(), m.quads[q].end(), q9[q].begin());
      std::copy(m.quad_high[q].begin(), m.quad_high[q].end(), q9[q].begin() + 4);
    }
    add_cells(q9, m.quad_patch, 10, 1);
  }
  add_cells(m.triangles, m.triangle_patch, 2, 1 + m.quads.size());
  const std::size_t first_edge = 1 + m.quads.size() + m.triangles.size();
  if (m.edge_middle.empty()) {
    add_cells(m.boundary_edges, m.edge_curve, 1, first_edge, skipped_curves);
  } else {  // 3-node lines (type 8): ends, middle
    std::vector<std::array<std::int64_t, 3>> e3(m.boundary_edges.size());
    for (std::size_t e = 0; e < e3.size(); ++e)
      e3[e] = {m.boundary_edges[e][0], m.boundary_edges[e][1], m.edge_middle[e]};
    add_cells(e3, m.edge_curve, 8, first_edge, skipped_curves);
  }
}

/// Removes the views it created, even on failure.
/// Gmsh does not report a failed write (a full disk left a truncated file and no error):
/// the file must end with the section just written, and have grown past `before` bytes.
void check_written(const std::string& tmp, const std::string& path, const char* section,
                   std::uintmax_t before) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(tmp, ec);
  std::string tail;
  if (!ec && size > before) {
    std::ifstream in(tmp, std::ios::binary);
    const std::uintmax_t n = std::min<std::uintmax_t>(size, 64);
    in.seekg(static_cast<std::streamoff>(size - n));
    tail.resize(static_cast<std::size_t>(n));
    in.read(tail.data(), static_cast<std::streamsize>(n));
  }
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == '\r')) tail.pop_back();
  const std::string want = section;
  if (ec || size <= before || tail.size() < want.size() ||
      tail.compare(tail.size() - want.size(), want.size(), want) != 0)
    throw GmshError(path + ": the file Gmsh wrote is incomplete (no " + want +
                    " at its end: is the disk full or the file size limited?)");
}

}  // namespace

void write_msh(const OutputMesh& m, const std::string& path) {
  namespace fs = std::filesystem;
  check_sizes(m, path);
  const std::string tmp = path + ".tmp.msh";
  gmsh_detail::ScratchModel scratch("msh");
  gmsh_detail::ScopedOption version("Mesh.MshFileVersion", 4.1);
  gmsh_detail::ScopedOption binary("Mesh.Binary", 0);
  gmsh_detail::ScopedOption save_all("Mesh.SaveAll", 1);
  gmsh_detail::ScopedOption no_mesh_in_views("PostProcessing.SaveMesh", 0);  // the mesh is written once
  ViewGuard views;
  std::error_code ec;
  try {
    guarded(path, [&] {
      std::vector<std::size_t> node_tags;
      add_mesh(m, node_tags);
      gmsh::write(tmp);
      check_written(tmp, path, "$EndElements", 0);
      auto add_view = [&](const std::string& name, int n_comp, const std::vector<double>& values) {
        const int v = gmsh::view::add(name);
        views.tags.push_back(v);
        gmsh::view::addHomogeneousModelData(v, 0, scratch.name(), "NodeData", node_tags, values, 0.0, n_comp);
        std::error_code size_ec;
        const std::uintmax_t before = fs::file_size(tmp, size_ec);
        gmsh::view::write(v, tmp, /*append=*/true);
        check_written(tmp, path, "$EndNodeData", before);
      };
      for (const NodalField& f : m.node_fields) add_view(f.name, f.n_components, f.values);
      if (!m.node_metric.empty()) {
        std::vector<double> full;  // the 9 components, row-major, from (xx yy zz xy yz xz)
        for (const auto& c : m.node_metric)
          full.insert(full.end(), {c[0], c[3], c[5], c[3], c[1], c[4], c[5], c[4], c[2]});
        add_view("metric", 9, full);
      }
    });
    if (!fs::is_regular_file(tmp, ec))
      throw GmshError(path + ": Gmsh wrote no file (is the directory writable?)");
    fs::rename(tmp, path, ec);
    if (ec) throw GmshError(path + ": cannot rename " + tmp + ": " + ec.message());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace aniquad
