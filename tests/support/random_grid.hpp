#pragma once
// Seeded random meshes for the property tests (Eigen only), and helpers to compare meshes.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "mesher/core/mesh.hpp"

namespace aniquad::test {

/// A small portable RNG: the same seed gives the same numbers on every standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }  ///< in [0,1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int below(int n) { return static_cast<int>(g_() % static_cast<std::uint64_t>(n)); }  ///< in [0,n)

 private:
  std::mt19937_64 g_;
};

struct RandomGridOptions {
  std::uint64_t seed = 1;
  int nx = 8;
  int ny = 8;
  double jitter = 0.25;        ///< node displacement, as a fraction of the cell size
  double quad_fraction = 0.0;  ///< probability that a cell stays a quad
  int n_flips = 0;             ///< random swaps tried (only valid ones are done)
  int n_splits = 0;            ///< random edge divisions tried (random point on the edge)
  bool anisotropic = true;     ///< a random SPD metric per node, else the identity
};

/// A jittered nx × ny grid on [0,1]², cells split into two triangles along a random diagonal
/// (or kept as quads), then randomised by swaps and divisions. Boundary nodes are classified
/// on curves (sides 1–4: bottom, right, top, left) and CAD vertices (corners 1–4), interior
/// nodes on surface 1; xyz = (u, v, 0).
Mesh random_grid(const RandomGridOptions& opt);

/// Classifies a mesh's boundary nodes on curve 1 and the others on surface 1 (for the tiny
/// named meshes, which leave every node Surface).
void classify_by_boundary(Mesh& m);

/// A mesh from (u,v) points and faces, xyz = (u,v,0), identity metric, classified by
/// classify_by_boundary.
Mesh make_mesh(const std::vector<Vec2>& uv, const std::vector<std::vector<int>>& faces);

/// Sorted ids of the nodes joined to n by an edge.
std::vector<int> neighbours(const Mesh& m, NodeH n);

/// Faces as node-id lists rotated to start at their smallest id, sorted: two meshes with the
/// same connectivity (whatever their handles) give the same list.
std::vector<std::vector<int>> canonical_faces(const Mesh& m);

/// Empty when a and b have the same live nodes (ids, uv), the same faces (canonical_faces) and
/// the same number of edges; otherwise a description of the first difference.
std::string mesh_difference(const Mesh& a, const Mesh& b);

/// Euler characteristic V − E + F of the live entities.
int euler_characteristic(const Mesh& m);

/// Total signed (u,v) area of the live faces.
double total_area_uv(const Mesh& m);

/// A random SPD 2×2 metric: sizes in [0.05, 0.3], random orientation.
Mat2 random_metric(Rng& rng);

}  // namespace aniquad::test
