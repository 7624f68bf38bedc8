#pragma once
// The domain of a planar prior mesh as a CAD model, for an adaptive step without a geometry
// file: its boundary loops, split at corners into straight lines (a piece that is not
// straight keeps one line per prior boundary edge).
#include "mesher/core/cad_model.hpp"
#include "mesher/core/fe_mesh.hpp"

namespace aniquad {

struct PriorDomainOptions {
  double corner_angle_deg = 20.0;  ///< a turn sharper than this starts a new curve
  double straight_tol = 1e-9;      ///< relative deviation for a piece to count as straight
};

/// Throws std::invalid_argument when the mesh is not planar, is non-manifold or has no
/// boundary; GmshError when Gmsh cannot build the surface.
[[nodiscard]] CadModel prior_domain(const FeMesh& prior, const PriorDomainOptions& opt = {});

}  // namespace aniquad
