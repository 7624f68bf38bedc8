#include "mesher/gmsh/gmsh_entities.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesher/gmsh/detail.hpp"

namespace aniquad::gmsh_detail {

void GmshSurface::evaluate(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Vec3> ru,
                           std::span<Vec3> rv) const {
  if (uv.empty()) return;
  // Called once per moved node by the smoothers: small calls reuse their buffers (large
  // batches keep theirs local, not to hold their memory), and the messages' context is built
  // only on an error.
  thread_local std::vector<double> small_flat, small_out, small_d;
  std::vector<double> big_flat, big_out, big_d;
  const bool small = uv.size() <= 16;
  std::vector<double>& flat = small ? small_flat : big_flat;
  std::vector<double>& out = small ? small_out : big_out;
  std::vector<double>& d = small ? small_d : big_d;
  flat.resize(2 * uv.size());
  for (std::size_t i = 0; i < uv.size(); ++i) {
    flat[2 * i] = uv[i].x();
    flat[2 * i + 1] = uv[i].y();
  }
  model_->make_current();
  const auto ctx = [&] { return model_->source() + ": surface " + entity(2, tag_); };
  if (!xyz.empty()) {
    guarded_lazy([&] { return ctx() + ": getValue"; }, [&] { gmsh::model::getValue(2, tag_, flat, out); });
    if (out.size() != 3 * uv.size())
      throw GmshError(ctx() + ": getValue returned " + std::to_string(out.size()) + " values");
    for (std::size_t i = 0; i < uv.size(); ++i) xyz[i] = Vec3(out[3 * i], out[3 * i + 1], out[3 * i + 2]);
  }
  if (!ru.empty() || !rv.empty()) {
    guarded_lazy([&] { return ctx() + ": getDerivative"; },
                 [&] { gmsh::model::getDerivative(2, tag_, flat, d); });
    if (d.size() != 6 * uv.size())
      throw GmshError(ctx() + ": getDerivative returned " + std::to_string(d.size()) + " values");
    for (std::size_t i = 0; i < uv.size(); ++i) {
      if (!ru.empty()) ru[i] = Vec3(d[6 * i], d[6 * i + 1], d[6 * i + 2]);
      if (!rv.empty()) rv[i] = Vec3(d[6 * i + 3], d[6 * i + 4], d[6 * i + 5]);
    }
  }
}

void GmshCurve::evaluate(std::span<const double> t, std::span<Vec3> xyz, std::span<Vec3> dxdt) const {
  if (t.empty()) return;
  const std::vector<double> par(t.begin(), t.end());
  model_->make_current();
  const std::string ctx = model_->source() + ": curve " + entity(1, tag_);
  if (!xyz.empty()) {
    std::vector<double> out;
    guarded(ctx + ": getValue", [&] { gmsh::model::getValue(1, tag_, par, out); });
    if (out.size() != 3 * t.size())
      throw GmshError(ctx + ": getValue returned " + std::to_string(out.size()) + " values");
    for (std::size_t i = 0; i < t.size(); ++i) xyz[i] = Vec3(out[3 * i], out[3 * i + 1], out[3 * i + 2]);
  }
  if (!dxdt.empty()) {
    std::vector<double> out;
    guarded(ctx + ": getDerivative", [&] { gmsh::model::getDerivative(1, tag_, par, out); });
    if (out.size() != 3 * t.size())
      throw GmshError(ctx + ": getDerivative returned " + std::to_string(out.size()) + " values");
    for (std::size_t i = 0; i < t.size(); ++i) dxdt[i] = Vec3(out[3 * i], out[3 * i + 1], out[3 * i + 2]);
  }
}

std::vector<Vec2> GmshCurve::raw_uv(int patch, const std::vector<double>& t, int gmsh_which) const {
  model_->make_current();
  std::vector<double> out;
  guarded(model_->source() + ": curve " + entity(1, tag_) + " on surface " + entity(2, patch) +
              ": reparametrizeOnSurface",
          [&] { gmsh::model::reparametrizeOnSurface(1, tag_, t, patch, out, gmsh_which); });
  if (out.size() != 2 * t.size())
    throw GmshError(model_->source() + ": curve " + entity(1, tag_) +
                    " cannot be reparametrized on surface " + entity(2, patch));
  std::vector<Vec2> uv(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) uv[i] = Vec2(out[2 * i], out[2 * i + 1]);
  return uv;
}

Vec2 GmshCurve::uv_on(int patch, double t, int which) const {
  const auto it = on_patch_.find(patch);
  if (it == on_patch_.end())
    throw GmshError(model_->source() + ": curve " + entity(1, tag_) + " is not on surface " +
                    entity(2, patch));
  const CurveOnPatch& info = it->second;
  const int gmsh_which = info.is_seam ? ((which != 0) != info.swap_which ? 1 : 0) : 0;
  Vec2 uv = raw_uv(patch, {t}, gmsh_which)[0];
  // Gmsh may put an end point of a closed curve on the other side of the period.
  const double span = range_.second - range_.first;
  if (!info.is_seam) {
    if (std::abs(t - range_.first) <= 1e-12 * std::max(1.0, std::abs(span))) uv += info.start_shift;
    if (std::abs(t - range_.second) <= 1e-12 * std::max(1.0, std::abs(span))) uv += info.end_shift;
    uv += info.shift;
  }
  return uv;
}

void PoleCurve::evaluate(std::span<const double> t, std::span<Vec3> xyz, std::span<Vec3> dxdt) const {
  for (std::size_t k = 0; k < xyz.size() && k < t.size(); ++k) xyz[k] = x_;
  for (std::size_t k = 0; k < dxdt.size() && k < t.size(); ++k) dxdt[k] = Vec3::Zero();
}

Vec2 PoleCurve::uv_on(int patch, double t, int /*which*/) const {
  if (patch != patch_)
    throw std::logic_error("a pole side of surface " + std::to_string(patch_) + " asked on surface " +
                           std::to_string(patch));
  return a_ + t * (b_ - a_);
}

}  // namespace aniquad::gmsh_detail
