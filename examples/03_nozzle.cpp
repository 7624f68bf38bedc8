// ---------------------------------------------------------------------------------------
//  aniquad example 03: the nozzle of the paper's §4.3 — several patches, one mesh
//
//  A surface of revolution made of three CAD patches: a cylinder (R = 20), a cone and a
//  narrower cylinder (R = 10), which share the circles z = 30 and z = 60. Each patch is
//  converted into quads on its own, in its own (u,v) space; the patches still meet
//  conformingly because the curves are discretised once, before any patch, and the SMT
//  never moves or splits a curve node. (The parity step gives a curve one more segment
//  when a patch's boundary would be odd, since an all-quad mesh needs an even boundary.)
//
//  This program meshes the nozzle and checks the claim: every node on a shared circle
//  appears once in the global arrays, and every edge there is used by two quads, one of
//  each patch.
//
//  Pictures: the background triangles (Fig. 19c) and the quads (Fig. 19d), in an oblique
//  view coloured by the scaled Jacobian in the metric.
//
//  Run:   ./03_nozzle --out out/     (the paper's size; --px 640 for smaller pictures)
//         ./03_nozzle --small        (elements twice as large)
// ---------------------------------------------------------------------------------------
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "examples/example_util.hpp"
#include "fe_bridge/api/api.hpp"
#include "io/pictures.hpp"
#include "io/write_h5.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

using namespace aniquad;

int main(int argc, char** argv) {
  const examples::Args args = examples::parse_args(argc, argv);
  const GmshSession gmsh;

  // Step 1: the three-patch model.
  std::map<std::string, double> params;
  if (args.small) params["scale"] = 2.0;
  const Case nozzle = make_case("nozzle", params);
  std::printf("case nozzle: %zu patches, metric %s\n", nozzle.model.patches.size(),
              nozzle.metric->describe().c_str());

  // Step 2: the background triangles alone (paper: 684 nodes, 1254 triangles), then every
  // patch meshed to quads (global numbering, shared curve nodes stored once).
  PipelineOptions background_only;
  background_only.stage = Stage::Background;
  const QuadMesh tri = mesh_quads(nozzle.model, *nozzle.metric, background_only);
  std::printf("background: %zu nodes, %zu triangles (paper: 684 nodes, 1254 triangles)\n",
              tri.mesh.nodes.size(), tri.mesh.triangles.size());
  io::draw_mesh_quality(
      tri.mesh, {}, args.out + "/nozzle_background.png",
      args.picture("nozzle: " + std::to_string(tri.mesh.triangles.size()) + " background triangles"));
  const QuadMesh r = mesh_quads(nozzle.model, *nozzle.metric);
  for (const PatchReport& p : r.report.patches)
    std::printf("  patch %d: %ld background triangles -> %ld quads\n", p.patch, p.n_background_triangles,
                static_cast<long>(p.quality.n_quads));
  const QualityReport& q = r.report.quality;
  std::printf(
      "nozzle: %zu nodes, %zu quads, %zu triangles left, %lld inverted; metric lengths in [1/sqrt2, sqrt2] "
      "%.1f%%, quads with angles in [45,135] %.1f%%, scaled Jacobian min %.3f mean %.3f\n",
      r.mesh.nodes.size(), r.mesh.quads.size(), r.mesh.triangles.size(), static_cast<long long>(q.n_inverted),
      100 * q.fraction_length_in_sqrt2(), 100 * q.fraction_quads_45_135(), q.min_scaled_jacobian(),
      q.mean_scaled_jacobian());

  // Step 3: the conformity check. (a) no two nodes at the same place;
  std::set<std::array<long long, 3>> places;
  for (const Vec3& x : r.mesh.nodes)
    places.insert({std::llround(x.x() * 1e7), std::llround(x.y() * 1e7), std::llround(x.z() * 1e7)});
  const std::size_t duplicates = r.mesh.nodes.size() - places.size();
  // (b) each edge on a shared circle is used by exactly two quads of different patches.
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<int>> edge_patches;
  for (std::size_t i = 0; i < r.mesh.quads.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      const std::int64_t a = r.mesh.quads[i][static_cast<std::size_t>(k)];
      const std::int64_t b = r.mesh.quads[i][static_cast<std::size_t>((k + 1) % 4)];
      edge_patches[{std::min(a, b), std::max(a, b)}].push_back(r.mesh.quad_patch[i]);
    }
  auto on_circle = [&](std::int64_t n, double z) {
    return std::abs(r.mesh.nodes[static_cast<std::size_t>(n)].z() - z) < 1e-9;
  };
  int shared_edges = 0, bad_edges = 0;
  for (const auto& [e, ps] : edge_patches)
    for (const double z : {30.0, 60.0})
      if (on_circle(e.first, z) && on_circle(e.second, z)) {
        ++shared_edges;
        if (ps.size() != 2 || ps[0] == ps[1]) ++bad_edges;
      }
  std::printf(
      "conformity: %zu duplicate nodes, %d edges on the shared circles, %d not shared by two patches -> %s\n",
      duplicates, shared_edges, bad_edges,
      duplicates == 0 && bad_edges == 0 && shared_edges > 0 ? "OK" : "FAILED");

  // Step 4: files and an oblique picture of the surface.
  io::write_h5(r.mesh, args.out + "/nozzle.h5");
  io::draw_mesh_quality(
      r.mesh, {}, args.out + "/nozzle.png",
      args.picture("nozzle: " + std::to_string(r.mesh.quads.size()) + " quads on 3 patches"));
  std::printf("wrote %s/nozzle.h5, nozzle.xdmf, nozzle_background.png, nozzle.png\n", args.out.c_str());
  return duplicates == 0 && bad_edges == 0 && shared_edges > 0 && r.mesh.triangles.empty() ? 0 : 1;
}
