#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "io/write_detail.hpp"

namespace aniquad::io::detail {

namespace {
template <std::size_t K>
std::string check_ids(const std::vector<std::array<std::int64_t, K>>& cells, std::int64_t n_nodes,
                      std::int64_t offset, const char* dataset, const char* what) {
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (std::int64_t id : cells[c])
      if (id < 0 || id >= n_nodes)
        return fmt::format("{}: {} {} references node {}, mesh has {} nodes", dataset, what,
                           offset + static_cast<std::int64_t>(c), id, n_nodes);
  return {};
}

std::string check_size(std::size_t got, std::size_t want, const char* dataset, const char* rows) {
  if (got == want) return {};
  return fmt::format("{}: {} values, {} has {}", dataset, got, rows, want);
}

std::string check_finite(const double* v, std::size_t n, std::int64_t row0, std::size_t cols,
                         const std::string& dataset) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      return fmt::format("{}: non-finite value {} in row {}", dataset, v[i],
                         row0 + static_cast<std::int64_t>(i / cols));
  return {};
}

std::string check_fields(const OutputMesh& m, const Layout& g) {
  const std::size_t n = m.nodes.size();
  if (m.node_fields.size() != g.fields.size())
    return fmt::format("/Fields: {} fields on this rank, {} on rank 0", m.node_fields.size(),
                       g.fields.size());
  for (std::size_t i = 0; i < m.node_fields.size(); ++i) {
    const NodalField& f = m.node_fields[i];
    const std::string ds = "/Fields/" + f.name;
    if (f.name != g.fields[i].name || f.n_components != g.fields[i].n_components)
      return fmt::format("{}: differs from rank 0's field '{}'", ds, g.fields[i].name);
    const std::size_t want = n * static_cast<std::size_t>(std::max(f.n_components, 0));
    if (f.values.size() != want)
      return fmt::format("{}: field '{}' has {} values, mesh has {} nodes x {} components", ds, f.name,
                         f.values.size(), n, f.n_components);
    if (auto e =
            check_finite(f.values.data(), want, m.node_offset, static_cast<std::size_t>(f.n_components), ds);
        !e.empty())
      return e;
  }
  return {};
}
}  // namespace

std::string check_rows(const OutputMesh& m, const Layout& g) {
  if (m.node_offset < 0 || m.quad_offset < 0 || m.triangle_offset < 0 || m.edge_offset < 0)
    return "offsets: negative row offset";
  const std::size_t n = m.nodes.size();
  std::string e;
  if (n > 0 && !(e = check_finite(m.nodes.data()->data(), 3 * n, m.node_offset, 3, "/Mesh/geometry")).empty())
    return e;
  if (e = check_ids(m.quads, g.n_nodes, m.quad_offset, "/Mesh/topology", "quad"); !e.empty()) return e;
  if (e = check_size(m.quad_patch.size(), m.quads.size(), "/Mesh/patch", "topology"); !e.empty()) return e;
  if (g.order2) {
    if (e = check_size(m.quad_high.size(), m.quads.size(), "/Mesh/topology",
                       "the quads' edge and centre nodes");
        !e.empty())
      return e;
    if (e = check_ids(m.quad_high, g.n_nodes, m.quad_offset, "/Mesh/topology", "quad"); !e.empty()) return e;
  } else if (!m.quad_high.empty()) {
    return "/Mesh/topology: second-order nodes on one rank only";
  }
  if (g.has_quality) {
    if (e = check_size(m.quad_quality.size(), m.quads.size(), "/Mesh/quality", "topology"); !e.empty())
      return e;
    if (e = check_finite(m.quad_quality.data(), m.quad_quality.size(), m.quad_offset, 1, "/Mesh/quality");
        !e.empty())
      return e;
  }
  if (g.has_metric) {
    if (e = check_size(m.node_metric.size(), n, "/Mesh/metric", "geometry"); !e.empty()) return e;
    if (n > 0 &&
        !(e = check_finite(m.node_metric.data()->data(), 6 * n, m.node_offset, 6, "/Mesh/metric")).empty())
      return e;
  }
  if (e = check_ids(m.triangles, g.n_nodes, m.triangle_offset, "/Background/triangles", "triangle");
      !e.empty())
    return e;
  if (e = check_size(m.triangle_patch.size(), m.triangles.size(), "/Background/patch", "triangles");
      !e.empty())
    return e;
  if (e = check_ids(m.boundary_edges, g.n_nodes, m.edge_offset, "/Boundary/edges", "edge"); !e.empty())
    return e;
  if (e = check_size(m.edge_curve.size(), m.boundary_edges.size(), "/Boundary/curve", "edges"); !e.empty())
    return e;
  if (g.order2) {
    if (e = check_size(m.edge_middle.size(), m.boundary_edges.size(), "/Boundary/edges",
                       "the edges' middles");
        !e.empty())
      return e;
    for (std::size_t i = 0; i < m.edge_middle.size(); ++i)
      if (m.edge_middle[i] < 0 || m.edge_middle[i] >= g.n_nodes)
        return fmt::format("/Boundary/edges: edge {} references node {}, mesh has {} nodes",
                           m.edge_offset + static_cast<std::int64_t>(i), m.edge_middle[i], g.n_nodes);
  }
  return check_fields(m, g);
}

std::string check_tiling(const std::string& what, const std::vector<std::int64_t>& offset_count,
                         std::int64_t total) {
  std::vector<std::pair<std::int64_t, std::int64_t>> blocks;
  for (std::size_t r = 0; r + 1 < offset_count.size(); r += 2)
    if (offset_count[r + 1] > 0) blocks.emplace_back(offset_count[r], offset_count[r + 1]);
  std::sort(blocks.begin(), blocks.end());
  std::int64_t next = 0;
  for (const auto& [off, cnt] : blocks) {
    if (off != next)
      return fmt::format(
          "{}: rank blocks do not tile the global rows (block at {} where {} was "
          "expected)",
          what, off, next);
    next = off + cnt;
  }
  if (next != total) return fmt::format("{}: rank blocks cover {} of {} rows", what, next, total);
  return {};
}

std::string encode(const std::vector<FieldInfo>& f, const std::map<std::string, std::string>& attrs,
                   const std::vector<ModelName>& names) {
  nlohmann::json j;
  j["attributes"] = attrs;
  j["fields"] = nlohmann::json::array();
  for (const auto& fi : f) j["fields"].push_back({fi.name, fi.n_components});
  j["names"] = nlohmann::json::array();
  for (const auto& n : names) j["names"].push_back({n.dim, n.tag, n.physical, n.name, n.entities});
  // A CAD file's name in another encoding than UTF-8 gets U+FFFD for its stray bytes.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void decode(const std::string& s, std::vector<FieldInfo>& f, std::map<std::string, std::string>& attrs,
            std::vector<ModelName>& names) {
  const nlohmann::json j = nlohmann::json::parse(s);
  attrs = j.at("attributes").get<std::map<std::string, std::string>>();
  f.clear();
  for (const auto& e : j.at("fields")) f.push_back({e.at(0).get<std::string>(), e.at(1).get<int>()});
  names.clear();
  for (const auto& e : j.at("names"))
    names.push_back({e.at(0).get<int>(), e.at(1).get<int>(), e.at(2).get<bool>(), e.at(3).get<std::string>(),
                     e.at(4).get<std::vector<int>>()});
}

}  // namespace aniquad::io::detail
