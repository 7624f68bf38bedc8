#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unordered_map>

#include "mesher/core/input_file.hpp"
#include "mesher/gmsh/detail.hpp"
#include "mesher/gmsh/msh_io.hpp"

namespace aniquad {
namespace {
using gmsh_detail::guarded;
using gmsh_detail::ViewGuard;

void read_mesh(const std::string& path, MshSolution& out,
               std::unordered_map<std::size_t, std::size_t>& tag2index) {
  std::vector<std::size_t> tags;
  std::vector<double> xyz, par;
  gmsh::model::mesh::getNodes(tags, xyz, par, -1, -1, false, false);
  if (tags.empty()) throw GmshError(path + ": no mesh (0 nodes)");
  std::vector<std::size_t> order(tags.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return tags[a] < tags[b]; });
  for (std::size_t k : order) {
    if (!std::isfinite(xyz[3 * k]) || !std::isfinite(xyz[3 * k + 1]) || !std::isfinite(xyz[3 * k + 2]))
      throw GmshError(fmt::format("{}: node {} has a non-finite coordinate ({}, {}, {})", path, tags[k],
                                  xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]));
    tag2index.emplace(tags[k], out.mesh.nodes.size());
    out.node_tags.push_back(tags[k]);
    out.mesh.nodes.emplace_back(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
  }
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  for (const auto& [dim, tag] : surfaces)
    for (int type : {2, 3}) {
      std::vector<std::size_t> elems, nodes;
      gmsh::model::mesh::getElementsByType(type, elems, nodes, tag);
      const std::size_t n = type == 2 ? 3 : 4;
      for (std::size_t e = 0; e < elems.size(); ++e) {
        for (std::size_t j = 0; j < n; ++j)
          out.mesh.cell_nodes.push_back(static_cast<std::int64_t>(tag2index.at(nodes[n * e + j])));
        out.mesh.cell_offsets.push_back(static_cast<std::int64_t>(out.mesh.cell_nodes.size()));
        out.mesh.cell_tags.push_back(tag);
      }
    }
  if (out.mesh.n_cells() == 0) throw GmshError(path + ": no mesh (no triangle or quadrangle)");
}

NodalField read_field(const std::string& path, int view, const std::size_t n_nodes,
                      const std::unordered_map<std::size_t, std::size_t>& tag2index,
                      const std::vector<std::size_t>& node_tags) {
  NodalField f;
  const int index = gmsh::view::getIndex(view);
  gmsh::option::getString("View[" + std::to_string(index) + "].Name", f.name);
  std::string type;
  std::vector<std::size_t> tags;
  std::vector<double> data;
  double time = 0.0;
  gmsh::view::getHomogeneousModelData(view, 0, type, tags, data, time, f.n_components);
  if (tags.size() != n_nodes)
    throw GmshError(path + ": field '" + f.name + "' has " + std::to_string(tags.size()) +
                    " values, mesh has " + std::to_string(n_nodes) + " nodes");
  const auto nc = static_cast<std::size_t>(f.n_components);
  f.values.assign(n_nodes * nc, 0.0);
  std::vector<bool> seen(n_nodes, false);
  for (std::size_t k = 0; k < tags.size(); ++k) {
    const auto it = tag2index.find(tags[k]);
    if (it == tag2index.end() || seen[it->second])
      throw GmshError(path + ": field '" + f.name + "' has a value for unknown or repeated node " +
                      std::to_string(tags[k]));
    seen[it->second] = true;
    for (std::size_t c = 0; c < nc; ++c) {
      const double v = data[k * nc + c];
      if (!std::isfinite(v))
        throw GmshError(path + ": field '" + f.name + "' has value " + std::to_string(v) + " at node " +
                        std::to_string(node_tags[it->second]));
      f.values[it->second * nc + c] = v;
    }
  }
  return f;
}

}  // namespace

MshSolution read_msh_solution(const std::string& path) {
  if (const std::string why = unreadable_reason(path); !why.empty()) throw GmshError(path + ": " + why);
  check_msh_file(path);
  gmsh_detail::ScratchModel scratch("read");
  ViewGuard views;
  MshSolution out;
  guarded(path, [&] {
    std::vector<int> before;
    gmsh::view::getTags(before);
    gmsh::merge(path);
    std::vector<int> after;
    gmsh::view::getTags(after);
    for (int t : after)
      if (std::find(before.begin(), before.end(), t) == before.end()) views.tags.push_back(t);
    std::unordered_map<std::size_t, std::size_t> tag2index;
    read_mesh(path, out, tag2index);
    out.names = gmsh_detail::read_names(path);
    for (int v : views.tags) {
      std::string type;
      std::vector<std::size_t> tags;
      std::vector<double> data;
      double time = 0.0;
      int nc = 0;
      gmsh::view::getHomogeneousModelData(v, 0, type, tags, data, time, nc);
      if (type != "NodeData") continue;  // element data is not a nodal solution
      out.fields.push_back(read_field(path, v, out.mesh.n_nodes(), tag2index, out.node_tags));
    }
  });
  return out;
}

}  // namespace aniquad
