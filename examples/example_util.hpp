#pragma once
// Small helpers shared by the numbered examples: the `--small` / `--out DIR` arguments, and
// turning an SMT patch mesh (a snapshot) into an OutputMesh that io::draw_mesh_quality draws.
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "mesher/core/mesh.hpp"
#include "mesher/core/output_mesh.hpp"
#include "mesher/core/quality.hpp"

namespace aniquad::examples {

struct Args {
  bool small = false;       ///< --small: the CTest smoke size
  std::string out = "out";  ///< --out DIR: where the files go
};

inline Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--small") == 0) {
      a.small = true;
    } else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      a.out = argv[++i];
    } else {
      std::cerr << "usage: " << argv[0] << " [--small] [--out DIR]\n";
      std::exit(1);
    }
  }
  std::filesystem::create_directories(a.out);
  return a;
}

/// The live faces of a patch mesh as global arrays (xyz coordinates), quads coloured by
/// their scaled Jacobian in the metric, triangles as they are.
inline OutputMesh to_output(const Mesh& m) {
  OutputMesh out;
  std::vector<std::int64_t> id(static_cast<std::size_t>(m.n_nodes_allocated()), -1);
  for (int n = 0; n < m.n_nodes_allocated(); ++n) {
    if (m.is_deleted(NodeH(n))) continue;
    id[static_cast<std::size_t>(n)] = static_cast<std::int64_t>(out.nodes.size());
    out.nodes.push_back(m.xyz(NodeH(n)));
  }
  for (int f = 0; f < m.n_faces_allocated(); ++f) {
    const FaceH fh(f);
    if (m.is_deleted(fh)) continue;
    const auto v = m.face_nodes(fh);
    auto g = [&](int i) { return id[static_cast<std::size_t>(v[static_cast<std::size_t>(i)].idx)]; };
    if (m.is_quad(fh)) {
      out.quads.push_back({g(0), g(1), g(2), g(3)});
      out.quad_patch.push_back(0);
      out.quad_quality.push_back(scaled_jacobian(m, fh));
    } else {
      out.triangles.push_back({g(0), g(1), g(2)});
      out.triangle_patch.push_back(0);
    }
  }
  return out;
}

}  // namespace aniquad::examples
