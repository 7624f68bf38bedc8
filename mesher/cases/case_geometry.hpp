#pragma once
// The CAD models of the built-in cases (the paper's examples; README "What it gives today"), built with the
// OCC kernel.
#include "mesher/core/cad_model.hpp"

namespace aniquad::cases {

/// The unit square [0,1]² in z = 0: one patch, four lines.
[[nodiscard]] CadModel plate_geometry();
/// The planform: root chord (0,0)–(1,0), tip chord (0.5,2)–(0.9,2), one planar patch.
[[nodiscard]] CadModel wing_geometry();
/// Surfaces of revolution about z: cylinder R 20 (z 0–30), cone 20→10 (z 30–60), cylinder
/// R 10 (z 60–100); three patches sharing two circles, each with its own seam.
[[nodiscard]] CadModel nozzle_geometry();
/// Quarter cylindrical shell R = 1, θ ∈ [0, π/2], z ∈ [0, 2]: one patch, four curves.
[[nodiscard]] CadModel cylinder_geometry();

}  // namespace aniquad::cases
