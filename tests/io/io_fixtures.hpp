#pragma once
// Fixtures for the io/ tests: a sample OutputMesh with every kind of data, its split into
// rank blocks, a unique temp dir, file bytes and a /usr/bin/python3 runner.
#include <filesystem>
#include <string>

#include "mesher/core/output_mesh.hpp"

namespace aniquad::io::test {

/// nx × ny quads on z = 0.1 x y, two patches, metric, quality, a few background triangles,
/// boundary edges with curve tags 1..4, fields "u" (scalar) and "vel" (3 components).
OutputMesh sample_mesh(int nx = 4, int ny = 3);

/// Rank `rank`'s contiguous block of every array of `whole` (offsets set, ids stay global).
OutputMesh slice(const OutputMesh& whole, int rank, int size);

/// A fresh directory under the system temp dir, removed on destruction.
struct TempDir {
  explicit TempDir(const std::string& tag);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const { return (path / name).string(); }
  std::filesystem::path path;
};

[[nodiscard]] std::string read_bytes(const std::string& path);
void write_bytes(const std::string& path, const std::string& bytes);

/// Runs `script` with /usr/bin/python3 in `dir`; returns its exit code, stdout in `out`.
int run_python(const TempDir& dir, const std::string& script, std::string& out);

/// Whether any file in `dir` ends in ".tmp".
[[nodiscard]] bool has_tmp_files(const TempDir& dir);

}  // namespace aniquad::io::test
