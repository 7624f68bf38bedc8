// Meshes the built-in plate through the installed library and prints the quad count; a
// serial user's translation unit, without MPI headers.
#include <iostream>

#include "fe_bridge/api/api.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

// A serial user needs no MPI headers: api.hpp does not pull them in (api_mpi.hpp does).
#if defined(MPI_VERSION) || defined(OMPI_MPI_H)
#error "fe_bridge/api/api.hpp includes <mpi.h>"
#endif

int main() {
  const aniquad::GmshSession session;  // the CAD model is evaluated through Gmsh
  const aniquad::Case c = aniquad::make_case("plate");
  const aniquad::QuadMesh q = aniquad::mesh_quads(c.model, *c.metric);
  std::cout << "quads " << q.mesh.quads.size() << "\n";
  return q.mesh.quads.empty() ? 1 : 0;
}
