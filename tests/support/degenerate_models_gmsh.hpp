#pragma once
// OCC models with degenerate boundary edges (a cone apex, sphere poles), built through Gmsh
// (mesher/gmsh's OccBuilder), for the tests of the background stage on such patches.
#include <string>

#include "mesher/core/cad_model.hpp"

namespace aniquad::test {

/// The lateral surface of a cone, apex (0,0,H) and base circle of radius R in z = 0: the
/// revolution of the line apex→(R,0,0) about z by `angle` (2π: a closed cone with a seam);
/// `apex_first` false revolves the line (R,0,0)→apex (the apex at the other end of v).
CadModel occ_cone(double R, double H, double angle, bool apex_first = true);
/// The sphere of radius R about the origin (quarter arcs revolved about z by `angle`):
/// patches with a pole at each end of the axis.
CadModel occ_sphere(double R, double angle);
/// A .geo text for Gmsh's OpenCASCADE factory with the cone of occ_cone built by addCone
/// (base disc and lateral surface).
std::string cone_geo(double R, double H);

}  // namespace aniquad::test
