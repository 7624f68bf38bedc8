#pragma once
// Helpers for the command-line tests: run the built `aniquad` binary in a fresh temporary
// folder and capture its exit code, stdout and stderr.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "fe_bridge/cli/cli.hpp"
#include "fe_bridge/solver/grid.hpp"
#include "mesher/core/output_mesh.hpp"

namespace aniquad::test {

struct CliResult {
  int rc = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A temporary folder named after the running test, emptied first.
inline std::filesystem::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() / "aniquad_fe_tests" /
                   (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Runs `prefix aniquad args` through the shell in `dir` (args are shell words).
inline CliResult run_shell(const std::string& command, const std::filesystem::path& dir) {
  const std::string cmd = "cd '" + dir.string() +
                          "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + command +
                          " > cli.out 2> cli.err";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "cli.out");
  r.err = slurp(dir / "cli.err");
  return r;
}

inline CliResult run_aniquad(const std::string& args, const std::filesystem::path& dir) {
  return run_shell(std::string("'") + ANIQUAD_EXE + "' " + args, dir);
}

/// Files in `dir` other than the captured cli.out / cli.err and inputs listed in `keep`.
inline std::vector<std::string> outputs_in(const std::filesystem::path& dir,
                                           const std::vector<std::string>& keep = {}) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n == "cli.out" || n == "cli.err") continue;
    if (std::find(keep.begin(), keep.end(), n) != keep.end()) continue;
    out.push_back(n);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The same command line in this process (MPI is initialised once for the whole test
/// binary, which saves the seconds of a singleton MPI start per run), in `dir`.
inline CliResult run_in_process(const std::vector<std::string>& args, const std::filesystem::path& dir) {
  const auto here = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  CliResult r;
  r.rc = cli::run(args, MPI_COMM_WORLD);
  std::cout.flush();
  std::cerr.flush();
  r.out = ::testing::internal::GetCapturedStdout();
  r.err = ::testing::internal::GetCapturedStderr();
  std::filesystem::current_path(here);
  return r;
}

/// A uniform n × n quad grid of [0,1]² with the nodal field u = f(x, y), as an aniquad output
/// (a prior solution for the adapt command).
inline OutputMesh grid_with_field(int n, double (*f)(double, double)) {
  const FeMesh g = fe::quad_grid(n, n);
  OutputMesh m;
  m.nodes = g.nodes;
  for (std::size_t c = 0; c < g.n_cells(); ++c) {
    const auto* v = &g.cell_nodes[static_cast<std::size_t>(g.cell_offsets[c])];
    m.quads.push_back({v[0], v[1], v[2], v[3]});
    m.quad_patch.push_back(1);
  }
  NodalField u{"u", 1, {}};
  for (const Vec3& p : g.nodes) u.values.push_back(f(p.x(), p.y()));
  m.node_fields.push_back(u);
  return m;
}

/// A 2×2 triangulated square less one corner triangle: 9 boundary edges, an odd count that no
/// all-quad mesh can have (every quad adds an even number of edge ends).
inline OutputMesh odd_boundary_triangles() {
  const FeMesh g = fe::tri_grid(2, 2);
  OutputMesh m;
  m.nodes = g.nodes;
  for (std::size_t c = 1; c < g.n_cells(); ++c) {
    const auto* v = &g.cell_nodes[static_cast<std::size_t>(g.cell_offsets[c])];
    m.triangles.push_back({v[0], v[1], v[2]});
    m.triangle_patch.push_back(1);
  }
  return m;
}

/// Every entry of `dir` (hidden ones too; with `recursive`, those of its folders) with its
/// bytes, or "<directory>" / "<fifo>" / "<other>"; the captured cli.out / cli.err left out.
inline std::map<std::string, std::string> files_in(const std::filesystem::path& dir, bool recursive = false) {
  namespace fs = std::filesystem;
  std::map<std::string, std::string> out;
  auto add = [&](const fs::directory_entry& e) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (name == "cli.out" || name == "cli.err") return;
    out[name] = e.is_regular_file() ? slurp(e.path())
                : e.is_directory()  ? "<directory>"
                : e.is_fifo()       ? "<fifo>"
                                    : "<other>";
  };
  if (recursive)
    for (const auto& e : fs::recursive_directory_iterator(dir)) add(e);
  else
    for (const auto& e : fs::directory_iterator(dir)) add(e);
  return out;
}

}  // namespace aniquad::test
