#pragma once
// CAD files into the CadModel the meshing stages consume.
#include <string>

#include "mesher/core/cad_model.hpp"

namespace aniquad {

/// Loads a .step/.stp/.brep/.iges/.igs/.geo file through Gmsh (it keeps its own GmshSession
/// and Gmsh model alive as long as any evaluator of the result lives). Every surface becomes a
/// patch with its Gmsh evaluator, type, (u,v) bounds, periodicity, orientation and boundary
/// loops (outer CCW, holes CW, seams used twice); every curve lists its patches.
/// Throws GmshError naming the file (and the entity): missing file, unknown extension,
/// Gmsh failure, no surface, curves that do not close into loops. Not thread-safe (Gmsh).
/// A .geo file is a program: without trust_geo its commands that reach the system (SystemCall,
/// Exit, OnelabRun, in it or its Includes) are refused before Gmsh runs it (geo_guard.hpp).
[[nodiscard]] CadModel load_geometry(const std::string& path, bool trust_geo = false);

}  // namespace aniquad
