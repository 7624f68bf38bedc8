// ---------------------------------------------------------------------------------------
//  aniquad example 01: the square plate of the paper's §4.1
//
//  The paper's first example is a unit square with a strongly anisotropic metric: a thin
//  layer of tiny, stretched elements along two sides that grows into large isotropic
//  ones. The mesh is built in two steps, and this program shows both:
//
//    1. a background mesh of anisotropic triangles (one per CAD patch, in the metric), and
//    2. the systemic merging technique (SMT), which merges pairs of triangles into quads
//       from the boundary inwards, front after front, until every triangle is used.
//
//  We stop the SMT at NQ = 200, 400 and 600 quads to look at the advancing front (the
//  paper's Fig. 16), draw the final mesh coloured by the scaled Jacobian in the metric,
//  and run it again with the "level" base-segment criterion, which lays a full layer of
//  quads along the boundary before going inwards (Fig. 17).
//
//  Run:   ./01_plate --out out/      (the paper's size)
//         ./01_plate --small         (a coarser metric, for the smoke test)
// ---------------------------------------------------------------------------------------
#include <cstdio>

#include "examples/example_util.hpp"
#include "fe_bridge/api.hpp"
#include "io/pictures.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

using namespace aniquad;

int main(int argc, char** argv) {
  const examples::Args args = examples::parse_args(argc, argv);
  // Gmsh evaluates the CAD surfaces; one session for the whole program.
  const GmshSession gmsh;

  // Step 1: the case. `scale` multiplies every size of the metric; the smoke test uses
  // elements twice as large (about a quarter of the quads).
  std::map<std::string, double> params;
  if (args.small) params["scale"] = 2.0;
  const Case plate = make_case("plate", params);
  std::printf("case plate: %s\n", plate.metric->describe().c_str());

  // Step 2: the background triangles only (Stage::Background stops before the SMT).
  PipelineOptions background_only;
  background_only.stage = Stage::Background;
  const QuadMesh tri = mesh_quads(plate.model, *plate.metric, background_only);
  std::printf("background: %zu triangles, %zu nodes\n", tri.mesh.triangles.size(), tri.mesh.nodes.size());
  io::MeshPictureOptions pic;
  pic.title = "background triangles";
  io::draw_mesh_quality(tri.mesh, {}, args.out + "/plate_background.png", pic);

  // Step 3: the SMT with snapshots. The callback gets the patch mesh (quads and the
  // triangles still to be merged) when the n-th quad has just been formed.
  PipelineOptions opt;
  opt.smt.snapshot_at = args.small ? std::vector<int>{50, 100, 150} : std::vector<int>{200, 400, 600};
  opt.smt.snapshot = [&](const Mesh& m, int n_quads) {
    const OutputMesh snap = examples::to_output(m);
    io::MeshPictureOptions p;
    p.title = "SMT after " + std::to_string(n_quads) + " quads";
    const std::string file = args.out + "/plate_nq" + std::to_string(n_quads) + ".png";
    io::draw_mesh_quality(snap, {}, file, p);
    std::printf("snapshot NQ = %d: %zu quads, %zu triangles left -> %s\n", n_quads, snap.quads.size(),
                snap.triangles.size(), file.c_str());
  };
  const QuadMesh quads = mesh_quads(plate.model, *plate.metric, opt);

  // Step 4: the final mesh (after the post-processing of §3.6), coloured by quality.
  const QualityReport& q = quads.report.quality;
  std::printf(
      "final (h-value): %zu quads, %zu triangles, metric lengths in [1/sqrt2, sqrt2]: %.1f%%, "
      "angles in [45,135]: %.1f%%, mean scaled Jacobian %.3f\n",
      quads.mesh.quads.size(), quads.mesh.triangles.size(), 100 * q.fraction_length_in_sqrt2(),
      100 * q.fraction_quads_45_135(), q.mean_scaled_jacobian());
  pic.title = "final mesh, h-value base selection";
  io::draw_mesh_quality(quads.mesh, {}, args.out + "/plate_final.png", pic);

  // Step 5: the level criterion (Fig. 17): a boundary layer of quads first.
  PipelineOptions level = opt;
  level.smt.snapshot = {};
  level.smt.selection = BaseSelection::Level;
  const QuadMesh lv = mesh_quads(plate.model, *plate.metric, level);
  std::printf("final (level):   %zu quads, mean scaled Jacobian %.3f\n", lv.mesh.quads.size(),
              lv.report.quality.mean_scaled_jacobian());
  pic.title = "final mesh, level base selection";
  io::draw_mesh_quality(lv.mesh, {}, args.out + "/plate_level.png", pic);
  std::printf("pictures in %s/\n", args.out.c_str());
  return quads.mesh.quads.empty() || !quads.mesh.triangles.empty() ? 1 : 0;
}
