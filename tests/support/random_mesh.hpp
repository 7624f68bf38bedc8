#pragma once
// Seeded random meshes for the adapt/ and solver tests.
#include <cstdint>

#include "mesher/core/fe_mesh.hpp"
#include "mesher/core/types.hpp"

namespace aniquad::test {

/// An nx × ny grid on [0,1]², interior nodes moved by up to `jitter` · h in each direction,
/// each cell split into two triangles (random diagonal) with probability `tri_fraction`.
/// Irregular and mixed; counter-clockwise; deterministic in `seed`.
FeMesh random_mixed_mesh(int nx, int ny, std::uint32_t seed, double jitter = 0.3, double tri_fraction = 0.5);

/// The mesh mapped by x ↦ R x + t (a tilted plane in 3D when R is a rotation).
FeMesh transformed(const FeMesh& m, const Mat3& R, const Vec3& t);

/// A uniform nθ × nz quad grid on the cylinder of radius r, θ ∈ [0, span], z ∈ [0, height].
FeMesh cylinder_grid(int ntheta, int nz, double r, double span, double height);

/// The random mixed mesh of [0,1]² wrapped on the sphere of radius r (an octant-like cap),
/// outward normals.
FeMesh sphere_cap(int n, std::uint32_t seed, double r);

/// A random rotation (deterministic in seed).
Mat3 random_rotation(std::uint32_t seed);

}  // namespace aniquad::test
