// Meshes the built-in plate through the installed library and prints the quad count.
#include <iostream>

#include "fe_bridge/api.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

int main() {
  const aniquad::GmshSession session;  // the CAD model is evaluated through Gmsh
  const aniquad::Case c = aniquad::make_case("plate");
  const aniquad::QuadMesh q = aniquad::mesh_quads(c.model, *c.metric);
  std::cout << "quads " << q.mesh.quads.size() << "\n";
  return q.mesh.quads.empty() ? 1 : 0;
}
