// ---------------------------------------------------------------------------------------
//  aniquad example 02: the wing of the paper's §4.2
//
//  A planar trapezoidal wing (chord 1 at the root, 0.4 at the tip, span 2) with a metric
//  that packs long thin elements along the leading edge, as a flow solver wants them near
//  a boundary layer. The whole pipeline runs in memory through aniquad::mesh_quads, and the
//  result is written for a solver with io::write_h5 (HDF5 + an XDMF sidecar that ParaView
//  and meshio open).
//
//  Run:   ./02_wing --out out/      (the paper's size)
//         ./02_wing --small         (elements twice as large)
// ---------------------------------------------------------------------------------------
#include <cstdio>

#include "examples/example_util.hpp"
#include "fe_bridge/api.hpp"
#include "io/pictures.hpp"
#include "io/write_h5.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

using namespace aniquad;

int main(int argc, char** argv) {
  const examples::Args args = examples::parse_args(argc, argv);
  const GmshSession gmsh;

  // Step 1: the case and its metric (the case's parameters are printed for the record).
  std::map<std::string, double> params;
  if (args.small) params["scale"] = 2.0;
  const Case wing = make_case("wing", params);
  std::printf("case wing: %s\n", wing.metric->describe().c_str());

  // Step 2: the pipeline, with one line of progress per stage and patch.
  const QuadMesh r = mesh_quads(wing.model, *wing.metric, {}, [](std::string_view line) {
    std::printf("  %.*s\n", static_cast<int>(line.size()), line.data());
  });

  // Step 3: what came out, measured in the metric (the paper's quality measures).
  const QualityReport& q = r.report.quality;
  std::printf("wing: %zu nodes, %zu quads, %zu triangles\n", r.mesh.nodes.size(), r.mesh.quads.size(),
              r.mesh.triangles.size());
  std::printf("  metric edge lengths in [1/sqrt2, sqrt2]: %.1f%%, in [1/2, 2]: %.1f%%\n",
              100 * q.fraction_length_in_sqrt2(), 100 * q.fraction_length_in_2());
  std::printf("  quads with all angles in [45,135]: %.1f%%, mean / min scaled Jacobian: %.3f / %.3f\n",
              100 * q.fraction_quads_45_135(), q.mean_scaled_jacobian(), q.min_scaled_jacobian());
  std::printf("  seconds: background %.2f, quads %.2f\n", r.report.seconds_background,
              r.report.seconds_quads);

  // Step 4: files for the solver and a picture for us.
  io::write_h5(r.mesh, args.out + "/wing.h5");
  io::MeshPictureOptions pic;
  pic.title = "wing: " + std::to_string(r.mesh.quads.size()) + " quads";
  io::draw_mesh_quality(r.mesh, {}, args.out + "/wing.png", pic);
  std::printf("wrote %s/wing.h5, wing.xdmf, wing.png\n", args.out.c_str());
  return r.mesh.quads.empty() || !r.mesh.triangles.empty() ? 1 : 0;
}
