#pragma once
// Small helpers shared by the numbered examples: the `--small` / `--out DIR` / `--px W`
// arguments, and turning an SMT patch mesh (a snapshot) into an OutputMesh that
// io::draw_mesh_quality draws.
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>

#include "io/pictures.hpp"
#include "mesher/core/mesh.hpp"
#include "mesher/core/output_mesh.hpp"
#include "mesher/core/quality.hpp"

namespace aniquad::examples {

struct Args {
  bool small = false;       ///< --small: the CTest smoke size
  std::string out = "out";  ///< --out DIR: where the files go
  int px = 1200;            ///< --px W: picture width in pixels (height 3/4 of it)

  /// Picture options of this run's size with a title.
  [[nodiscard]] io::MeshPictureOptions picture(const std::string& title) const {
    io::MeshPictureOptions p;
    p.width = px;
    p.height = px * 3 / 4;
    p.title = title;
    return p;
  }
};

inline Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--small") == 0) {
      a.small = true;
    } else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      a.out = argv[++i];
    } else if (std::strcmp(argv[i], "--px") == 0 && i + 1 < argc && std::atoi(argv[i + 1]) >= 200) {
      a.px = std::atoi(argv[++i]);
    } else {
      std::cerr << "usage: " << argv[0] << " [--small] [--out DIR] [--px WIDTH>=200]\n";
      std::exit(1);
    }
  }
  std::filesystem::create_directories(a.out);
  return a;
}

/// The live faces of a patch mesh as global arrays (xyz coordinates), quads coloured by
/// their scaled Jacobian in the metric. io::draw_mesh_quality draws the quads of a mixed
/// mesh only, so for a picture of the front (quads and the triangles still to merge) each
/// triangle is stored as a degenerate quad (a, b, c, c) with NaN quality, drawn grey.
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
    const bool quad = m.is_quad(fh);
    out.quads.push_back({g(0), g(1), g(2), quad ? g(3) : g(2)});
    out.quad_patch.push_back(0);
    out.quad_quality.push_back(quad ? scaled_jacobian(m, fh) : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

}  // namespace aniquad::examples
