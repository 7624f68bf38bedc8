#include "mesher/gmsh/occ_builder.hpp"

#include "mesher/gmsh/detail.hpp"
#include "mesher/gmsh/gmsh_model.hpp"

namespace aniquad {
namespace occ = gmsh::model::occ;
using gmsh_detail::guarded;

namespace {
std::vector<int> surfaces_of(const gmsh::vectorpair& dim_tags) {
  std::vector<int> out;
  for (const auto& [dim, tag] : dim_tags)
    if (dim == 2) out.push_back(tag);
  return out;
}

gmsh::vectorpair curves_of(const std::vector<int>& curves) {
  gmsh::vectorpair out;
  for (int c : curves) out.emplace_back(1, c);
  return out;
}
}  // namespace

OccBuilder::OccBuilder(std::string source)
    : model_(std::make_shared<gmsh_detail::ModelHandle>(std::move(source))) {}
OccBuilder::~OccBuilder() = default;

int OccBuilder::point(const Vec3& x) {
  model_->make_current();
  return guarded(model_->source() + ": occ addPoint", [&] { return occ::addPoint(x.x(), x.y(), x.z()); });
}

int OccBuilder::line(int a, int b) {
  model_->make_current();
  return guarded(model_->source() + ": occ addLine " + std::to_string(a) + "-" + std::to_string(b),
                 [&] { return occ::addLine(a, b); });
}

int OccBuilder::circle_arc(int a, int c, int b) {
  model_->make_current();
  return guarded(model_->source() + ": occ addCircleArc", [&] { return occ::addCircleArc(a, c, b); });
}

int OccBuilder::circle(const Vec3& c, double r, double angle1, double angle2) {
  model_->make_current();
  return guarded(model_->source() + ": occ addCircle",
                 [&] { return occ::addCircle(c.x(), c.y(), c.z(), r, -1, angle1, angle2); });
}

int OccBuilder::curve_loop(const std::vector<int>& curves) {
  model_->make_current();
  return guarded(model_->source() + ": occ addCurveLoop", [&] { return occ::addCurveLoop(curves); });
}

int OccBuilder::plane_surface(const std::vector<int>& loops) {
  model_->make_current();
  return guarded(model_->source() + ": occ addPlaneSurface", [&] { return occ::addPlaneSurface(loops); });
}

int OccBuilder::rectangle(const Vec3& corner, double dx, double dy) {
  model_->make_current();
  return guarded(model_->source() + ": occ addRectangle",
                 [&] { return occ::addRectangle(corner.x(), corner.y(), corner.z(), dx, dy); });
}

std::vector<int> OccBuilder::revolve(const std::vector<int>& curves, const Vec3& p, const Vec3& a,
                                     double angle) {
  model_->make_current();
  gmsh::vectorpair out;
  guarded(model_->source() + ": occ revolve",
          [&] { occ::revolve(curves_of(curves), p.x(), p.y(), p.z(), a.x(), a.y(), a.z(), angle, out); });
  return surfaces_of(out);
}

std::vector<int> OccBuilder::extrude(const std::vector<int>& curves, const Vec3& d) {
  model_->make_current();
  gmsh::vectorpair out;
  guarded(model_->source() + ": occ extrude",
          [&] { occ::extrude(curves_of(curves), d.x(), d.y(), d.z(), out); });
  return surfaces_of(out);
}

void OccBuilder::remove_all_duplicates() {
  model_->make_current();
  guarded(model_->source() + ": occ removeAllDuplicates", [&] { occ::removeAllDuplicates(); });
}

CadModel OccBuilder::finish() {
  model_->make_current();
  guarded(model_->source() + ": occ synchronize", [&] { occ::synchronize(); });
  CadModel m = gmsh_detail::extract_model(model_);
  model_.reset();
  return m;
}

}  // namespace aniquad
