#include "tests/io/io_fixtures.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

namespace aniquad::io::test {

OutputMesh sample_mesh(int nx, int ny) {
  OutputMesh m;
  const auto id = [nx](int i, int j) { return static_cast<std::int64_t>(j * (nx + 1) + i); };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = i * 0.5, y = j * 0.25;
      m.nodes.emplace_back(x, y, 0.1 * x * y);
      m.node_metric.push_back({100.0 + i, 400.0 + j, 1.0, 0.5 * i - j, 0.01 * j, -0.02 * i});
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      m.quad_patch.push_back(i < nx / 2 ? 1 : 2);
      m.quad_quality.push_back(0.5 + 0.05 * i + 0.01 * j);
    }
  for (int i = 0; i < nx; ++i) {  // background triangles: the first row split in two
    m.triangles.push_back({id(i, 0), id(i + 1, 0), id(i + 1, 1)});
    m.triangles.push_back({id(i, 0), id(i + 1, 1), id(i, 1)});
    m.triangle_patch.insert(m.triangle_patch.end(), {7, 7});
  }
  for (int i = 0; i < nx; ++i) {
    m.boundary_edges.push_back({id(i, 0), id(i + 1, 0)});
    m.edge_curve.push_back(1);
    m.boundary_edges.push_back({id(i + 1, ny), id(i, ny)});
    m.edge_curve.push_back(3);
  }
  for (int j = 0; j < ny; ++j) {
    m.boundary_edges.push_back({id(nx, j), id(nx, j + 1)});
    m.edge_curve.push_back(2);
    m.boundary_edges.push_back({id(0, j + 1), id(0, j)});
    m.edge_curve.push_back(4);
  }
  NodalField u{"u", 1, {}}, vel{"vel", 3, {}};
  for (const Vec3& p : m.nodes) {
    u.values.push_back(p.x() * p.x() + p.y());
    vel.values.insert(vel.values.end(), {p.y(), -p.x(), 0.25});
  }
  m.node_fields = {u, vel};
  m.attributes = {{"program", "aniquad 0.1.0"}, {"input", "plate.step"}, {"options", "{\"c\":0.7}"}};
  return m;
}

namespace {
// Block [lo, hi) of n rows for `rank` of `size`.
std::pair<std::size_t, std::size_t> block(std::size_t n, int rank, int size) {
  const std::size_t r = static_cast<std::size_t>(rank), s = static_cast<std::size_t>(size);
  return {n * r / s, n * (r + 1) / s};
}

template <class V>
V part(const V& v, std::pair<std::size_t, std::size_t> b) {
  return v.empty() ? V{} : V(v.begin() + static_cast<long>(b.first), v.begin() + static_cast<long>(b.second));
}
}  // namespace

OutputMesh slice(const OutputMesh& w, int rank, int size) {
  OutputMesh m;
  const auto bn = block(w.nodes.size(), rank, size), bq = block(w.quads.size(), rank, size);
  // All triangles on rank 0: the other ranks take part in their write with no rows.
  const auto bt = rank == 0 ? std::pair<std::size_t, std::size_t>{0, w.triangles.size()}
                            : std::pair<std::size_t, std::size_t>{0, 0};
  const auto be = block(w.boundary_edges.size(), rank, size);
  m.nodes = part(w.nodes, bn);
  m.node_metric = part(w.node_metric, bn);
  m.quads = part(w.quads, bq);
  m.quad_patch = part(w.quad_patch, bq);
  m.quad_quality = part(w.quad_quality, bq);
  m.triangles = part(w.triangles, bt);
  m.triangle_patch = part(w.triangle_patch, bt);
  m.boundary_edges = part(w.boundary_edges, be);
  m.edge_curve = part(w.edge_curve, be);
  for (const NodalField& f : w.node_fields) {
    const auto nc = static_cast<std::size_t>(f.n_components);
    m.node_fields.push_back({f.name, f.n_components, part(f.values, {bn.first * nc, bn.second * nc})});
  }
  m.attributes = w.attributes;
  m.node_offset = static_cast<std::int64_t>(bn.first);
  m.quad_offset = static_cast<std::int64_t>(bq.first);
  m.triangle_offset = static_cast<std::int64_t>(bt.first);
  m.edge_offset = static_cast<std::int64_t>(be.first);
  return m;
}

TempDir::TempDir(const std::string& tag) {
  std::random_device rd;
  path = std::filesystem::temp_directory_path() /
         ("aniquad_io_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
  std::filesystem::create_directories(path);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

int run_python(const TempDir& dir, const std::string& script, std::string& out) {
  const std::string py = dir.file("script.py");
  write_bytes(py, script);
  const std::string cmd = "cd '" + dir.path.string() + "' && /usr/bin/python3 script.py 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  std::array<char, 4096> buf{};
  out.clear();
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) out += buf.data();
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool has_tmp_files(const TempDir& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir.path))
    if (e.path().extension() == ".tmp") return true;
  return false;
}

}  // namespace aniquad::io::test
