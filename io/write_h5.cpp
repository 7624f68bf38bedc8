// write_h5: layout agreed over the ranks, checks, then one collective dataset at a time into
// `<path>.tmp`, XDMF by rank 0, rename on success. Every step ends with an agreement so a
// failure on any rank makes all ranks clean up and throw the same message (no rank hangs).
#include "io/write_h5.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>

#include "io/h5_util.hpp"
#include "io/write_detail.hpp"

namespace aniquad::io {

namespace {
namespace fs = std::filesystem;
using detail::Layout;
using h5::check;
using h5::Hid;

struct Ctx {
  bool parallel = false;
  MPI_Comm comm = MPI_COMM_NULL;
  int rank = 0, size = 1;
  std::string name;  // the final .h5 path, for messages
};

// The message of the lowest failing rank, "" when no rank failed.
std::string agree(const Ctx& c, const std::string& local) {
  if (!c.parallel) return local;
  int mine = local.empty() ? c.size : c.rank;
  int first = c.size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, c.comm);
  if (first == c.size) return {};
  std::string msg = local;
  int len = static_cast<int>(msg.size());
  MPI_Bcast(&len, 1, MPI_INT, first, c.comm);
  msg.resize(static_cast<std::size_t>(len));
  MPI_Bcast(msg.data(), len, MPI_CHAR, first, c.comm);
  return first == 0 ? msg : fmt::format("{} (rank {})", msg, first);
}

template <class F>
void step(const Ctx& c, const std::string& what, F&& f) {
  std::string err;
  try {
    f();
  } catch (const IoError& e) {
    err = e.what();
  } catch (const std::exception& e) {
    err = fmt::format("{}: {}: {}", c.name, what, e.what());
  }
  err = agree(c, err);
  if (!err.empty()) throw IoError(err);
}

Layout make_layout(const Ctx& c, const OutputMesh& m) {
  Layout g;
  std::int64_t n[4] = {static_cast<std::int64_t>(m.nodes.size()), static_cast<std::int64_t>(m.quads.size()),
                       static_cast<std::int64_t>(m.triangles.size()),
                       static_cast<std::int64_t>(m.boundary_edges.size())};
  int flags[3] = {!m.node_metric.empty(), !m.quad_quality.empty(), !m.quad_high.empty()};
  std::string info;
  if (c.rank == 0) {
    std::vector<detail::FieldInfo> f;
    for (const NodalField& nf : m.node_fields) f.push_back({nf.name, nf.n_components});
    info = detail::encode(f, m.attributes, m.names);
  }
  if (c.parallel) {
    MPI_Allreduce(MPI_IN_PLACE, n, 4, MPI_INT64_T, MPI_SUM, c.comm);
    MPI_Allreduce(MPI_IN_PLACE, flags, 3, MPI_INT, MPI_MAX, c.comm);
    int len = static_cast<int>(info.size());
    MPI_Bcast(&len, 1, MPI_INT, 0, c.comm);
    info.resize(static_cast<std::size_t>(len));
    MPI_Bcast(info.data(), len, MPI_CHAR, 0, c.comm);
  }
  g.n_nodes = n[0], g.n_quads = n[1], g.n_triangles = n[2], g.n_edges = n[3];
  g.has_metric = flags[0] != 0, g.has_quality = flags[1] != 0, g.order2 = flags[2] != 0;
  detail::decode(info, g.fields, g.attributes, g.names);
  g.has_physical_surfaces = has_physical(g.names, 2);
  g.has_physical_curves = has_physical(g.names, 1);
  return g;
}

std::string check_layout(const Ctx& c, const OutputMesh& m, const Layout& g) {
  std::set<std::string> names;
  for (const auto& f : g.fields) {
    if (f.name.empty() || f.name.find('/') != std::string::npos || !names.insert(f.name).second)
      return fmt::format("/Fields: invalid or repeated field name '{}'", f.name);
    if (f.n_components < 1) return fmt::format("/Fields/{}: {} components", f.name, f.n_components);
  }
  std::vector<std::int64_t> mine = {m.node_offset,     static_cast<std::int64_t>(m.nodes.size()),
                                    m.quad_offset,     static_cast<std::int64_t>(m.quads.size()),
                                    m.triangle_offset, static_cast<std::int64_t>(m.triangles.size()),
                                    m.edge_offset,     static_cast<std::int64_t>(m.boundary_edges.size())};
  std::vector<std::int64_t> all = mine;
  if (c.parallel) {
    all.resize(mine.size() * static_cast<std::size_t>(c.size));
    MPI_Allgather(mine.data(), 8, MPI_INT64_T, all.data(), 8, MPI_INT64_T, c.comm);
  }
  const char* what[4] = {"/Mesh/geometry", "/Mesh/topology", "/Background/triangles", "/Boundary/edges"};
  const std::int64_t total[4] = {g.n_nodes, g.n_quads, g.n_triangles, g.n_edges};
  for (int k = 0; k < 4; ++k) {
    std::vector<std::int64_t> oc;
    for (std::size_t r = 0; r < all.size(); r += 8) oc.insert(oc.end(), {all[r + 2 * k], all[r + 2 * k + 1]});
    if (auto e = detail::check_tiling(what[k], oc, total[k]); !e.empty()) return e;
  }
  return detail::check_rows(m, g);
}

struct Writer {
  const Ctx& c;
  hid_t file;
  hid_t dxpl;
  const WriteOptions& opts;

  void group(const std::string& path, bool track_order = false) const {
    Hid gcpl = check(H5Pcreate(H5P_GROUP_CREATE), c.name, path + ": group property list");
    // Readers list /Fields in creation order, so fields come back in the order written.
    if (track_order)
      check(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), c.name,
            path + ": creation order");
    Hid g = check(H5Gcreate2(file, path.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), c.name,
                  path + ": cannot create group");
  }

  // Rows [offset, offset+local) of a [global] or [global, cols] dataset (cols == 0: 1-D).
  void rows(const std::string& path, hid_t file_type, hid_t mem_type, const void* data, std::int64_t global,
            std::int64_t cols, std::int64_t offset, std::int64_t local) const {
    step(c, path, [&] {
      const int rank = cols == 0 ? 1 : 2;
      hsize_t dims[2] = {static_cast<hsize_t>(global), static_cast<hsize_t>(cols)};
      Hid space = check(H5Screate_simple(rank, dims, nullptr), c.name, path + ": dataspace");
      Hid ds =
          check(H5Dcreate2(file, path.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                c.name, path + ": cannot create dataset");
      if (global > 0) {
        hsize_t off[2] = {static_cast<hsize_t>(offset), 0};
        hsize_t cnt[2] = {static_cast<hsize_t>(local), static_cast<hsize_t>(cols)};
        Hid mem;
        const double dummy = 0;
        if (local > 0) {
          check(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, off, nullptr, cnt, nullptr), c.name,
                path + ": hyperslab");
          mem = check(H5Screate_simple(rank, cnt, nullptr), c.name, path + ": memory space");
        } else {  // a rank without rows still takes part in the collective write
          H5Sselect_none(space.get());
          mem = check(H5Screate(H5S_SCALAR), c.name, path + ": memory space");
          H5Sselect_none(mem.get());
          data = &dummy;
        }
        check(H5Dwrite(ds.get(), mem_type, mem.get(), space.get(), dxpl, data), c.name,
              path + ": cannot write");
      }
      if (opts.after_dataset) opts.after_dataset(path);
    });
  }

  void string_attribute(const std::string& key, const std::string& value) const {
    Hid type = check(H5Tcopy(H5T_C_S1), c.name, "string type");
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    Hid space = check(H5Screate(H5S_SCALAR), c.name, "attribute space");
    Hid a = check(H5Acreate2(file, key.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), c.name,
                  "attribute '" + key + "': cannot create");
    const char* s = value.c_str();
    check(H5Awrite(a.get(), type.get(), &s), c.name, "attribute '" + key + "': cannot write");
  }
};

/// Per row, the physical tag of its entity (0: in no group).
std::vector<int> physical_rows(const std::vector<ModelName>& names, int dim, const std::vector<int>& entity) {
  const std::map<int, int> of = physical_of(names, dim);
  std::vector<int> out(entity.size(), 0);
  for (std::size_t i = 0; i < entity.size(); ++i)
    if (auto it = of.find(entity[i]); it != of.end()) out[i] = it->second;
  return out;
}

/// /Names: one row per name (dim, tag, physical 0/1, name as fixed-length UTF-8) and the
/// members of each row as CSR (offsets [K+1], entities). Rank 0 writes every row.
void write_names(const Writer& w, const std::vector<ModelName>& names) {
  const bool root = w.c.rank == 0;
  const auto k = static_cast<std::int64_t>(names.size());
  const std::int64_t mine = root ? k : 0;
  std::vector<int> dim, tag, phys, members;
  std::vector<std::int64_t> offsets = {0};
  std::size_t width = 1;
  for (const ModelName& n : names) {
    dim.push_back(n.dim), tag.push_back(n.tag), phys.push_back(n.physical ? 1 : 0);
    members.insert(members.end(), n.entities.begin(), n.entities.end());
    offsets.push_back(static_cast<std::int64_t>(members.size()));
    width = std::max(width, n.name.size());
  }
  std::vector<char> text(names.size() * width, '\0');
  for (std::size_t i = 0; i < names.size(); ++i)
    std::copy(names[i].name.begin(), names[i].name.end(), &text[i * width]);
  const auto i32 = H5T_STD_I32LE, i64 = H5T_STD_I64LE;
  step(w.c, "/Names", [&] { w.group("/Names"); });
  w.rows("/Names/dim", i32, H5T_NATIVE_INT, dim.data(), k, 0, 0, mine);
  w.rows("/Names/tag", i32, H5T_NATIVE_INT, tag.data(), k, 0, 0, mine);
  w.rows("/Names/physical", i32, H5T_NATIVE_INT, phys.data(), k, 0, 0, mine);
  Hid str = check(H5Tcopy(H5T_C_S1), w.c.name, "/Names/name: string type");
  check(H5Tset_size(str.get(), width), w.c.name, "/Names/name: string size");
  check(H5Tset_cset(str.get(), H5T_CSET_UTF8), w.c.name, "/Names/name: character set");
  check(H5Tset_strpad(str.get(), H5T_STR_NULLPAD), w.c.name, "/Names/name: padding");
  w.rows("/Names/name", str.get(), str.get(), text.data(), k, 0, 0, mine);
  w.rows("/Names/offsets", i64, H5T_NATIVE_INT64, offsets.data(), k + 1, 0, 0, root ? k + 1 : 0);
  const auto nm = static_cast<std::int64_t>(members.size());
  w.rows("/Names/entities", i32, H5T_NATIVE_INT, members.data(), nm, 0, 0, root ? nm : 0);
}

void write_datasets(const Writer& w, const OutputMesh& m, const Layout& g) {
  const auto i64 = H5T_STD_I64LE, f64 = H5T_IEEE_F64LE, i32 = H5T_STD_I32LE;
  const auto n_i64 = H5T_NATIVE_INT64, n_dbl = H5T_NATIVE_DOUBLE, n_int = H5T_NATIVE_INT;
  const auto nn = static_cast<std::int64_t>(m.nodes.size());
  const auto nq = static_cast<std::int64_t>(m.quads.size());
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be 3 packed doubles");
  step(w.c, "/Mesh", [&] { w.group("/Mesh"); });
  w.rows("/Mesh/geometry", f64, n_dbl, m.nodes.data(), g.n_nodes, 3, m.node_offset, nn);
  if (g.order2) {  // corners then edge middles and centre: the 9-node quad in VTK order
    std::vector<std::int64_t> q9;
    q9.reserve(static_cast<std::size_t>(nq) * 9);
    for (std::size_t q = 0; q < m.quads.size(); ++q) {
      q9.insert(q9.end(), m.quads[q].begin(), m.quads[q].end());
      q9.insert(q9.end(), m.quad_high[q].begin(), m.quad_high[q].end());
    }
    w.rows("/Mesh/topology", i64, n_i64, q9.data(), g.n_quads, 9, m.quad_offset, nq);
  } else {
    w.rows("/Mesh/topology", i64, n_i64, m.quads.data(), g.n_quads, 4, m.quad_offset, nq);
  }
  w.rows("/Mesh/patch", i32, n_int, m.quad_patch.data(), g.n_quads, 0, m.quad_offset, nq);
  if (g.has_physical_surfaces) {
    const std::vector<int> phys = physical_rows(g.names, 2, m.quad_patch);
    w.rows("/Mesh/physical", i32, n_int, phys.data(), g.n_quads, 0, m.quad_offset, nq);
  }
  if (g.has_quality)
    w.rows("/Mesh/quality", f64, n_dbl, m.quad_quality.data(), g.n_quads, 0, m.quad_offset, nq);
  if (g.has_metric) w.rows("/Mesh/metric", f64, n_dbl, m.node_metric.data(), g.n_nodes, 6, m.node_offset, nn);
  if (g.n_triangles > 0) {
    const auto nt = static_cast<std::int64_t>(m.triangles.size());
    step(w.c, "/Background", [&] { w.group("/Background"); });
    w.rows("/Background/triangles", i64, n_i64, m.triangles.data(), g.n_triangles, 3, m.triangle_offset, nt);
    w.rows("/Background/patch", i32, n_int, m.triangle_patch.data(), g.n_triangles, 0, m.triangle_offset, nt);
  }
  if (g.n_edges > 0) {
    const auto ne = static_cast<std::int64_t>(m.boundary_edges.size());
    step(w.c, "/Boundary", [&] { w.group("/Boundary"); });
    if (g.order2) {  // ends then middle: a 3-node edge
      std::vector<std::int64_t> e3;
      e3.reserve(static_cast<std::size_t>(ne) * 3);
      for (std::size_t i = 0; i < m.boundary_edges.size(); ++i)
        e3.insert(e3.end(), {m.boundary_edges[i][0], m.boundary_edges[i][1], m.edge_middle[i]});
      w.rows("/Boundary/edges", i64, n_i64, e3.data(), g.n_edges, 3, m.edge_offset, ne);
    } else {
      w.rows("/Boundary/edges", i64, n_i64, m.boundary_edges.data(), g.n_edges, 2, m.edge_offset, ne);
    }
    w.rows("/Boundary/curve", i32, n_int, m.edge_curve.data(), g.n_edges, 0, m.edge_offset, ne);
    if (g.has_physical_curves) {
      const std::vector<int> phys = physical_rows(g.names, 1, m.edge_curve);
      w.rows("/Boundary/physical", i32, n_int, phys.data(), g.n_edges, 0, m.edge_offset, ne);
    }
  }
  if (!g.names.empty()) write_names(w, g.names);
  if (!g.fields.empty()) step(w.c, "/Fields", [&] { w.group("/Fields", true); });
  for (std::size_t i = 0; i < g.fields.size(); ++i) {
    const NodalField& f = m.node_fields[i];
    const int cols = f.n_components == 1 ? 0 : f.n_components;
    w.rows("/Fields/" + f.name, f64, n_dbl, f.values.data(), g.n_nodes, cols, m.node_offset, nn);
  }
  step(w.c, "root attributes", [&] {
    w.string_attribute("aniquad_format", "aniquad-mesh 1");
    w.string_attribute("metric_components", "xx yy zz xy yz xz");
    for (const auto& [k, v] : g.attributes)
      if (k != "aniquad_format" && k != "metric_components") w.string_attribute(k, v);
  });
}

void remove_quietly(const std::string& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

/// About the bytes of the file (datasets, 8 % and 64 KiB for HDF5's own structures).
double expected_bytes(const Layout& g) {
  double per_node = 3 * 8 + (g.has_metric ? 6 * 8 : 0);
  for (const auto& f : g.fields) per_node += 8.0 * f.n_components;
  const double per_quad = (g.order2 ? 9 : 4) * 8 + 4 + (g.has_quality ? 8 : 0);
  const double bytes = per_node * static_cast<double>(g.n_nodes) + per_quad * static_cast<double>(g.n_quads) +
                       (3 * 8 + 4) * static_cast<double>(g.n_triangles) +
                       (2 * 8 + 4) * static_cast<double>(g.n_edges);
  return 1.08 * bytes + 65536.0;
}

/// Refuses a write the disk or the file-size limit cannot take, before the file is made (a
/// full disk made HDF5 1.10 crash at MPI_Finalize after a failed close).
void check_room(const std::string& name, const std::string& tmp, double bytes) {
  std::error_code ec;
  const fs::path dir = fs::absolute(tmp, ec).parent_path();
  const fs::space_info s = fs::space(dir, ec);
  if (!ec && static_cast<double>(s.available) < bytes)
    throw IoError(fmt::format("{}: needs about {:.0f} KiB, the disk has {:.0f} KiB free", name,
                              bytes / 1024.0, static_cast<double>(s.available) / 1024.0));
  rlimit lim{};
  if (getrlimit(RLIMIT_FSIZE, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY &&
      static_cast<double>(lim.rlim_cur) < bytes)
    throw IoError(fmt::format("{}: needs about {:.0f} KiB, the file-size limit (ulimit -f) is {:.0f} KiB",
                              name, bytes / 1024.0, static_cast<double>(lim.rlim_cur) / 1024.0));
}

/// Writes `bytes` to `path` with every error checked (short writes, ENOSPC, EFBIG, fsync).
void write_file(const std::string& name, const std::string& path, const std::vector<char>& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(fmt::format("{}: cannot create {}: {}", name, path, std::strerror(errno)));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw IoError(fmt::format("{}: cannot write {}: {}", name, path, std::strerror(err)));
    }
    done += static_cast<std::size_t>(n);
  }
  const int synced = ::fsync(fd) == 0 ? 0 : errno;
  const int closed = ::close(fd) == 0 ? 0 : errno;
  if (synced != 0 || closed != 0)
    throw IoError(
        fmt::format("{}: cannot write {}: {}", name, path, std::strerror(synced != 0 ? synced : closed)));
}

void write_impl(const Ctx& c, const OutputMesh& m, const std::string& path, const WriteOptions& o) {
  h5::QuietErrors quiet;
  Layout g;
  step(c, "layout", [&] { g = make_layout(c, m); });
  step(c, "check", [&] {
    if (auto e = check_layout(c, m, g); !e.empty()) throw IoError(c.name + ": " + e);
  });
  const std::string tmp = path + ".tmp";
  const std::string xdmf = xdmf_path_for(path), bg_xdmf = background_xdmf_path_for(path),
                    mesh_xdmf = mesh_xdmf_path_for(path);
  const bool with_bg = o.write_xdmf && g.n_quads > 0 && g.n_triangles > 0;
  const std::string h5_name = fs::path(path).filename().string();
  step(c, "room", [&] {
    if (c.rank == 0) check_room(c.name, tmp, expected_bytes(g));
  });
  try {
    {
      Hid fapl = check(H5Pcreate(H5P_FILE_ACCESS), c.name, "file access list");
      Hid dxpl = check(H5Pcreate(H5P_DATASET_XFER), c.name, "transfer list");
      if (c.parallel) {
        check(H5Pset_fapl_mpio(fapl.get(), c.comm, MPI_INFO_NULL), c.name, "MPI-IO driver");
        check(H5Pset_dxpl_mpio(dxpl.get(), H5FD_MPIO_COLLECTIVE), c.name, "collective transfer");
      } else {
        // Serially the file is built in memory and written with every error checked: HDF5
        // never meets a full disk (it crashed at exit after a failed close).
        check(H5Pset_fapl_core(fapl.get(), std::size_t{1} << 20, false), c.name, "core driver");
      }
      Hid file;
      step(c, "create", [&] {
        file = check(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), c.name,
                     "cannot create " + tmp);
      });
      write_datasets(Writer{c, file.get(), dxpl.get(), o}, m, g);
      std::vector<char> image;
      if (!c.parallel)
        step(c, "image", [&] {
          check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), c.name, "flush");
          const ssize_t n = H5Fget_file_image(file.get(), nullptr, 0);
          if (n < 0) check(static_cast<herr_t>(-1), c.name, "file image");
          image.resize(static_cast<std::size_t>(n));
          if (H5Fget_file_image(file.get(), image.data(), image.size()) != n)
            check(static_cast<herr_t>(-1), c.name, "file image");
        });
      step(c, "close", [&] {
        const herr_t s = H5Fclose(file.release());  // closed or failed: never close twice
        check(s, c.name, "cannot close " + tmp);
      });
      if (!c.parallel) step(c, "write", [&] { write_file(c.name, tmp, image); });
    }
    step(c, "xdmf", [&] {
      if (c.rank != 0 || !o.write_xdmf) return;
      detail::write_xdmf(xdmf + ".tmp", h5_name, g, detail::XdmfKind::Solver, xdmf);
      detail::write_xdmf(mesh_xdmf + ".tmp", h5_name, g, detail::XdmfKind::MeshOnly, mesh_xdmf);
      if (with_bg) detail::write_xdmf(bg_xdmf + ".tmp", h5_name, g, detail::XdmfKind::Background, bg_xdmf);
    });
    step(c, "rename", [&] {
      if (c.rank != 0) return;
      fs::rename(tmp, path);
      if (!o.write_xdmf) return;
      fs::rename(mesh_xdmf + ".tmp", mesh_xdmf);
      fs::rename(xdmf + ".tmp", xdmf);
      if (with_bg)
        fs::rename(bg_xdmf + ".tmp", bg_xdmf);
      else
        remove_quietly(bg_xdmf);  // a stale sidecar would point at datasets that are gone
    });
  } catch (...) {
    if (c.parallel) MPI_Barrier(c.comm);  // every rank has closed the file
    if (c.rank == 0)
      for (const auto& p : {tmp, xdmf + ".tmp", mesh_xdmf + ".tmp", bg_xdmf + ".tmp"}) remove_quietly(p);
    throw;
  }
}
}  // namespace

std::string xdmf_path_for(const std::string& h5_path) {
  return fs::path(h5_path).replace_extension(".xdmf").string();
}

std::string mesh_xdmf_path_for(const std::string& h5_path) {
  return fs::path(h5_path).replace_extension(".mesh.xdmf").string();
}

std::string background_xdmf_path_for(const std::string& h5_path) {
  return fs::path(h5_path).replace_extension(".background.xdmf").string();
}

void write_h5(const OutputMesh& local, const std::string& h5_path, MPI_Comm comm, const WriteOptions& opts) {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (!initialized || finalized) return write_h5(local, h5_path, opts);
  Ctx c;
  c.name = h5_path;
  c.comm = comm;
  MPI_Comm_rank(comm, &c.rank);
  MPI_Comm_size(comm, &c.size);
  c.parallel = c.size > 1;
  write_impl(c, local, h5_path, opts);
}

void write_h5(const OutputMesh& mesh, const std::string& h5_path, const WriteOptions& opts) {
  Ctx c;
  c.name = h5_path;
  write_impl(c, mesh, h5_path, opts);
}

}  // namespace aniquad::io
