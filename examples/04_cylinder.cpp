// ---------------------------------------------------------------------------------------
//  aniquad example 04: the quarter cylinder of the paper's §4.4 — speed and quality
//
//  A quarter cylindrical shell (R = 1, height 2) with a metric whose sizes all scale with
//  one factor c: 20:1 anisotropy at the edge θ = 0, isotropic far from it. Halving c
//  about quadruples the element count, so a sweep over c measures how the conversion time
//  grows with the number of quads NQ (the paper finds O(NQ^1.1), Table 1 and Fig. 22).
//
//  For each c this program prints NT (background triangles), NQ (quads) and the seconds
//  of the SMT next to the paper's row (Pentium III 500 MHz). For c = 0.70 and 0.18 it
//  also writes the histograms of Fig. 23 (metric edge lengths, minimum and maximum metric
//  angles per quad) through run_mesh's picture option: the smaller the elements against
//  the domain, the closer the lengths gather around 1 and the angles around 90°.
//
//  Run:   ./04_cylinder --out out/    (the paper's eight values of c)
//         ./04_cylinder --small       (c = 1.0 and 0.7 only, histograms for 0.7)
// ---------------------------------------------------------------------------------------
#include <mpi.h>

#include <cstdio>
#include <vector>

#include "examples/example_util.hpp"
#include "fe_bridge/api.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

using namespace aniquad;

namespace {

struct PaperRow {
  double c;
  int nt, nq;
  double seconds;
};
// Table 1 of the paper (the third value of c reads 0.55 in the scan; the sweep is c = 2^(-k/2)).
constexpr PaperRow kPaper[] = {{1.00, 188, 143, 0.16},     {0.70, 426, 248, 0.34},
                               {0.50, 816, 469, 0.65},     {0.35, 1684, 867, 1.22},
                               {0.25, 3380, 1708, 2.53},   {0.18, 6496, 3196, 5.16},
                               {0.13, 12354, 6086, 10.16}, {0.10, 20654, 10249, 18.72}};

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);  // run_mesh (used for the histograms) is an MPI call
  const examples::Args args = examples::parse_args(argc, argv);
  int status = 0;
  {
    const GmshSession gmsh;
    // Step 1: the sweep, in memory.
    std::printf("%6s | %8s %8s %9s | %8s %8s %9s\n", "c", "NT", "NQ", "seconds", "paper NT", "paper NQ",
                "paper s");
    const std::size_t rows = args.small ? 2 : std::size(kPaper);
    for (std::size_t i = 0; i < rows; ++i) {
      const PaperRow& p = kPaper[i];
      const Case cyl = make_case("cylinder", {{"c", p.c}});
      const QuadMesh r = mesh_quads(cyl.model, *cyl.metric);
      long nt = 0;
      for (const PatchReport& pr : r.report.patches) nt += pr.n_background_triangles;
      std::printf("%6.2f | %8ld %8zu %9.3f | %8d %8d %9.2f\n", p.c, nt, r.mesh.quads.size(),
                  r.report.seconds_quads, p.nt, p.nq, p.seconds);
      if (r.mesh.quads.empty() || !r.mesh.triangles.empty()) status = 1;
    }

    // Step 2: Fig. 23 — the same job the command line runs, with pictures on.
    for (const double c : args.small ? std::vector<double>{0.70} : std::vector<double>{0.70, 0.18}) {
      MeshJob job;
      job.case_name = "cylinder";
      job.params = {{"c", c}};
      job.output = args.out + "/cylinder_c" + std::to_string(static_cast<int>(c * 100 + 0.5)) + ".h5";
      job.picture = true;
      const MeshReport rep = run_mesh(job, MPI_COMM_WORLD);
      std::printf("c = %.2f: lengths in [1/sqrt2, sqrt2] %.1f%%, angles in [45,135] %.1f%%; files:", c,
                  100 * rep.quality.fraction_length_in_sqrt2(), 100 * rep.quality.fraction_quads_45_135());
      for (const std::string& f : rep.files) std::printf(" %s", f.c_str());
      std::printf("\n");
    }
  }
  MPI_Finalize();
  return status;
}
