#pragma once
// A thin OpenCASCADE model builder over Gmsh's occ kernel, so code outside mesher/gmsh (the
// built-in cases, tests) can make geometry without including gmsh.h.
#include <memory>
#include <string>
#include <vector>

#include "mesher/core/cad_model.hpp"
#include "mesher/core/types.hpp"

namespace aniquad {
namespace gmsh_detail {
class ModelHandle;
}

/// Builds one OCC model in a fresh Gmsh model (it holds its own GmshSession), then turns it
/// into a CadModel with finish(). Tags are Gmsh's. Every call throws GmshError naming the
/// source and the operation. Not thread-safe (Gmsh).
class OccBuilder {
 public:
  explicit OccBuilder(std::string source);
  ~OccBuilder();
  OccBuilder(const OccBuilder&) = delete;
  OccBuilder& operator=(const OccBuilder&) = delete;

  int point(const Vec3& x);
  int line(int start_point, int end_point);
  /// Arc of circle from start to end about center (the shorter arc, < π).
  int circle_arc(int start_point, int center_point, int end_point);
  /// Circle (or arc angle1→angle2) of radius r about `center` in the plane z = center.z.
  int circle(const Vec3& center, double r, double angle1, double angle2);
  int curve_loop(const std::vector<int>& curves);
  int plane_surface(const std::vector<int>& loops);
  int rectangle(const Vec3& corner, double dx, double dy);
  /// Sweeps the curves about the axis (point, direction) by `angle`; returns the new surfaces.
  std::vector<int> revolve(const std::vector<int>& curves, const Vec3& axis_point, const Vec3& axis_dir,
                           double angle);
  /// Sweeps the curves along d; returns the new surfaces.
  std::vector<int> extrude(const std::vector<int>& curves, const Vec3& d);
  /// Merges coincident entities (shared curves between swept surfaces, etc.).
  void remove_all_duplicates();
  /// Synchronises and extracts the model. The builder must not be used afterwards.
  [[nodiscard]] CadModel finish();

 private:
  std::shared_ptr<gmsh_detail::ModelHandle> model_;
};

}  // namespace aniquad
