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
//  paper's Fig. 16c-e), draw the final mesh coloured by the scaled Jacobian in the metric
//  (Fig. 16f), and run it again on the same triangles with the "level" base-segment
//  criterion, which lays a full layer of quads along the boundary before going inwards
//  (Fig. 17a at NQ = 200, 17b final). The paper: 1460 triangles -> 791 quads (768 with
//  the level option).
//
//  Run:   ./01_plate --out out/      (the paper's size; --px 640 for smaller pictures)
//         ./01_plate --small         (a coarser metric, for the smoke test)
// ---------------------------------------------------------------------------------------
#include <cstdio>

#include "examples/example_util.hpp"
#include "fe_bridge/api/api.hpp"
#include "io/pictures.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

using namespace aniquad;

namespace {

/// One line of the paper's measures for a final mesh.
void print_final(const char* label, const QuadMesh& r) {
  const QualityReport& q = r.report.quality;
  std::printf(
      "final (%s): %lld quads, %lld triangles left, %lld inverted; metric lengths in [1/sqrt2, sqrt2] "
      "%.1f%%, quads with angles in [45,135] %.1f%%, scaled Jacobian min %.3f mean %.3f, %lld irregular "
      "interior vertices\n",
      label, static_cast<long long>(q.n_quads), static_cast<long long>(q.n_triangles),
      static_cast<long long>(q.n_inverted), 100 * q.fraction_length_in_sqrt2(),
      100 * q.fraction_quads_45_135(), q.min_scaled_jacobian(), q.mean_scaled_jacobian(),
      static_cast<long long>(q.n_irregular_interior));
}

/// SMT options that draw the patch mesh when the n-th quad has just been formed.
SmtOptions with_snapshots(SmtOptions smt, const examples::Args& args, std::vector<int> at,
                          const std::string& name) {
  smt.snapshot_at = std::move(at);
  smt.snapshot = [&args, name](const Mesh& m, int n_quads) {
    const OutputMesh snap = examples::to_output(m);
    const std::string file = args.out + "/" + name + "_nq" + std::to_string(n_quads) + ".png";
    io::draw_mesh_quality(
        snap, {}, file, args.picture(name + ": " + std::to_string(n_quads) + " quads, triangles left grey"));
    std::printf("  snapshot NQ = %d: %d quads, %d triangles still to merge (grey) -> %s\n", n_quads,
                m.n_quads(), m.n_triangles(), file.c_str());
  };
  return smt;
}

}  // namespace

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

  // Step 2: the background triangles only (Stage::Background stops before the SMT): the
  // slender triangles along the two diagonals of Fig. 16b.
  PipelineOptions background_only;
  background_only.stage = Stage::Background;
  const QuadMesh tri = mesh_quads(plate.model, *plate.metric, background_only);
  std::printf("background: %zu triangles, %zu nodes (paper: 1460 triangles, 779 nodes)\n",
              tri.mesh.triangles.size(), tri.mesh.nodes.size());
  io::draw_mesh_quality(
      tri.mesh, {}, args.out + "/plate_background.png",
      args.picture("background: " + std::to_string(tri.mesh.triangles.size()) + " triangles"));

  // Step 3: the SMT with the H-value base-segment selection (the default), with snapshots
  // of the front (Fig. 16c-e). The background is rebuilt by the same deterministic steps,
  // so both runs below start from the very triangles drawn above.
  const std::vector<int> at = args.small ? std::vector<int>{50, 100, 150} : std::vector<int>{200, 400, 600};
  PipelineOptions opt;
  opt.smt = with_snapshots(opt.smt, args, at, "plate");
  const QuadMesh quads = mesh_quads(plate.model, *plate.metric, opt);

  // Step 4: the final mesh (after the post-processing of §3.6), coloured by quality (Fig. 16f).
  print_final("h-value, paper 791 quads", quads);
  io::draw_mesh_quality(
      quads.mesh, {}, args.out + "/plate_final.png",
      args.picture("final, h-value: " + std::to_string(quads.mesh.quads.size()) + " quads"));

  // Step 5: the level criterion (Fig. 17): a boundary layer of quads first, seen at the
  // first snapshot (Fig. 17a), then the final mesh (Fig. 17b).
  PipelineOptions level;
  level.smt.selection = BaseSelection::Level;
  level.smt = with_snapshots(level.smt, args, {at.front()}, "plate_level");
  const QuadMesh lv = mesh_quads(plate.model, *plate.metric, level);
  print_final("level, paper 768 quads", lv);
  io::draw_mesh_quality(lv.mesh, {}, args.out + "/plate_level.png",
                        args.picture("final, level: " + std::to_string(lv.mesh.quads.size()) + " quads"));
  std::printf("pictures in %s/\n", args.out.c_str());
  const auto all_quads = [](const QuadMesh& r) {
    return !r.mesh.quads.empty() && r.mesh.triangles.empty() && r.report.quality.n_inverted == 0;
  };
  return all_quads(quads) && all_quads(lv) ? 0 : 1;
}
