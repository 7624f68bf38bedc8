#include <fmt/format.h>

#include "io/h5_util.hpp"
#include "io/read_mesh.hpp"

namespace aniquad::io {

namespace {
using h5::Array;

template <std::size_t K>
std::vector<std::array<std::int64_t, K>> cells(const Array<std::int64_t>& a, std::int64_t n_nodes,
                                               const std::string& file, const std::string& path) {
  h5::expect_shape(a.dims, {-1, static_cast<long long>(K)}, file, path);
  std::vector<std::array<std::int64_t, K>> out(a.rows());
  for (std::size_t c = 0; c < out.size(); ++c)
    for (std::size_t k = 0; k < K; ++k) {
      const std::int64_t id = a.values[c * K + k];
      if (id < 0 || id >= n_nodes)
        throw IoError(
            fmt::format("{}: {}: row {} references node {}, mesh has {} nodes", file, path, c, id, n_nodes));
      out[c][k] = id;
    }
  return out;
}

std::vector<int> tags(hid_t f, const std::string& file, const std::string& path, std::size_t n) {
  const Array<std::int64_t> a = h5::read_ints(f, file, path, {1});
  h5::expect_shape(a.dims, {static_cast<long long>(n)}, file, path);
  return {a.values.begin(), a.values.end()};
}

void read_fields(hid_t f, const std::string& file, OutputMesh& m) {
  if (!h5::exists(f, "/Fields")) return;
  h5::Hid g = h5::check(H5Gopen2(f, "/Fields", H5P_DEFAULT), file, "/Fields: cannot open group");
  H5G_info_t info;
  h5::check(H5Gget_info(g.get(), &info), file, "/Fields: cannot list");
  // Creation order (as written) when the group tracks it, else name order; both deterministic.
  H5_index_t index = H5_INDEX_CRT_ORDER;
  if (info.nlinks > 0 &&
      H5Lget_name_by_idx(g.get(), ".", index, H5_ITER_INC, 0, nullptr, 0, H5P_DEFAULT) < 0) {
    (void)h5::last_error();
    index = H5_INDEX_NAME;
  }
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(g.get(), ".", index, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) h5::check(static_cast<herr_t>(-1), file, "/Fields: cannot list");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", index, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    const std::string path = "/Fields/" + name;
    Array<double> a = h5::read_doubles(f, file, path, {1, 2});
    if (a.rows() != m.nodes.size())
      throw IoError(fmt::format("{}: {}: field '{}' has {} values, mesh has {} nodes", file, path, name,
                                a.rows(), m.nodes.size()));
    NodalField nf{name, a.dims.size() == 1 ? 1 : static_cast<int>(a.dims[1]), std::move(a.values)};
    m.node_fields.push_back(std::move(nf));
  }
}
/// /Names (write_h5.hpp): rows of dim, tag, physical, name and CSR members.
void read_names(hid_t f, const std::string& file, OutputMesh& m) {
  if (!h5::exists(f, "/Names")) return;
  const auto dim = h5::read_ints(f, file, "/Names/dim", {1}).values;
  const auto tag = h5::read_ints(f, file, "/Names/tag", {1}).values;
  const auto phys = h5::read_ints(f, file, "/Names/physical", {1}).values;
  const auto off = h5::read_ints(f, file, "/Names/offsets", {1}).values;
  const auto ent = h5::read_ints(f, file, "/Names/entities", {1}).values;
  const std::vector<std::string> name = h5::read_fixed_strings(f, file, "/Names/name");
  const std::size_t k = dim.size();
  if (tag.size() != k || phys.size() != k || name.size() != k || off.size() != k + 1)
    throw IoError(fmt::format("{}: /Names: {} dims, {} tags, {} flags, {} names, {} offsets", file, k,
                              tag.size(), phys.size(), name.size(), off.size()));
  for (std::size_t i = 0; i < k; ++i) {
    if (off[i] < 0 || off[i] > off[i + 1] || off[i + 1] > static_cast<std::int64_t>(ent.size()))
      throw IoError(fmt::format("{}: /Names/offsets: row {} is [{}, {}) of {} entities", file, i, off[i],
                                off[i + 1], ent.size()));
    ModelName n{static_cast<int>(dim[i]), static_cast<int>(tag[i]), phys[i] != 0, name[i], {}};
    for (std::int64_t j = off[i]; j < off[i + 1]; ++j) n.entities.push_back(static_cast<int>(ent[j]));
    m.names.push_back(std::move(n));
  }
}
}  // namespace

OutputMesh read_h5_mesh(const std::string& file, const ReadOptions& opts) {
  const h5::ReadWatchdog watchdog(opts.watched ? file : std::string());
  h5::QuietErrors quiet;
  h5::Hid fh = h5::open_read(file);
  const hid_t f = fh.get();
  OutputMesh m;
  const Array<double> geo = h5::read_doubles(f, file, "/Mesh/geometry", {2});
  h5::expect_shape(geo.dims, {-1, 3}, file, "/Mesh/geometry");
  m.nodes.resize(geo.rows());
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    m.nodes[i] = Vec3(geo.values[3 * i], geo.values[3 * i + 1], geo.values[3 * i + 2]);
  const auto nn = static_cast<std::int64_t>(m.nodes.size());

  {
    const Array<std::int64_t> topo = h5::read_ints(f, file, "/Mesh/topology", {2});
    if (topo.dims.size() == 2 && topo.dims[1] == 9) {  // order 2: corners, then edge middles and centre
      const auto q9 = cells<9>(topo, nn, file, "/Mesh/topology");
      for (const auto& q : q9) {
        m.quads.push_back({q[0], q[1], q[2], q[3]});
        m.quad_high.push_back({q[4], q[5], q[6], q[7], q[8]});
      }
    } else {
      m.quads = cells<4>(topo, nn, file, "/Mesh/topology");
    }
  }
  m.quad_patch = tags(f, file, "/Mesh/patch", m.quads.size());
  if (h5::exists(f, "/Mesh/quality")) {
    const Array<double> q = h5::read_doubles(f, file, "/Mesh/quality", {1});
    h5::expect_shape(q.dims, {static_cast<long long>(m.quads.size())}, file, "/Mesh/quality");
    m.quad_quality = q.values;
  }
  if (h5::exists(f, "/Mesh/metric")) {
    const Array<double> mt = h5::read_doubles(f, file, "/Mesh/metric", {2});
    h5::expect_shape(mt.dims, {nn, 6}, file, "/Mesh/metric");
    m.node_metric.resize(m.nodes.size());
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      for (std::size_t k = 0; k < 6; ++k) m.node_metric[i][k] = mt.values[6 * i + k];
  }
  if (h5::exists(f, "/Background/triangles")) {
    m.triangles =
        cells<3>(h5::read_ints(f, file, "/Background/triangles", {2}), nn, file, "/Background/triangles");
    m.triangle_patch = tags(f, file, "/Background/patch", m.triangles.size());
  }
  if (h5::exists(f, "/Boundary/edges")) {
    const Array<std::int64_t> edges = h5::read_ints(f, file, "/Boundary/edges", {2});
    if (!m.quad_high.empty()) {
      for (const auto& e : cells<3>(edges, nn, file, "/Boundary/edges")) {
        m.boundary_edges.push_back({e[0], e[1]});
        m.edge_middle.push_back(e[2]);
      }
    } else {
      m.boundary_edges = cells<2>(edges, nn, file, "/Boundary/edges");
    }
    m.edge_curve = tags(f, file, "/Boundary/curve", m.boundary_edges.size());
  }
  read_fields(f, file, m);
  // The schema markers are implied by the layout; only the provenance goes back to the caller.
  if (!opts.provenance) return m;
  read_names(f, file, m);
  for (auto& [k, v] : h5::read_string_attributes(f, file))
    if (k != "aniquad_format" && k != "metric_components") m.attributes[k] = v;
  return m;
}

}  // namespace aniquad::io
