#include "tests/support/analytic_models.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

namespace aniquad::test {
namespace {

/// r(u,v) = o + u a + v b.
class AffineSurface final : public Surface {
 public:
  AffineSurface(Vec3 o, Vec3 a, Vec3 b) : o_(std::move(o)), a_(std::move(a)), b_(std::move(b)) {}
  void evaluate(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Vec3> ru,
                std::span<Vec3> rv) const override {
    for (std::size_t i = 0; i < uv.size(); ++i) {
      if (!xyz.empty()) xyz[i] = o_ + uv[i].x() * a_ + uv[i].y() * b_;
      if (!ru.empty()) ru[i] = a_;
      if (!rv.empty()) rv[i] = b_;
    }
  }
  /// Least-squares inverse (exact on the plane).
  [[nodiscard]] Vec2 inverse(const Vec3& x) const {
    Eigen::Matrix<double, 3, 2> J;
    J << a_, b_;
    return (J.transpose() * J).ldlt().solve(J.transpose() * (x - o_));
  }

 private:
  Vec3 o_, a_, b_;
};

/// The straight segment p→q, t ∈ [0,1]; uv on each patch from the patch's affine inverse.
class LineCurve final : public CurveGeometry {
 public:
  LineCurve(Vec3 p, Vec3 q) : p_(std::move(p)), q_(std::move(q)) {}
  void add_patch(int tag, std::shared_ptr<const AffineSurface> s) { on_[tag] = std::move(s); }
  [[nodiscard]] std::pair<double, double> range() const override { return {0.0, 1.0}; }
  void evaluate(std::span<const double> t, std::span<Vec3> xyz, std::span<Vec3> dxdt) const override {
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (!xyz.empty()) xyz[i] = p_ + t[i] * (q_ - p_);
      if (!dxdt.empty()) dxdt[i] = q_ - p_;
    }
  }
  [[nodiscard]] Vec2 uv_on(int patch, double t, int /*which*/) const override {
    auto it = on_.find(patch);
    if (it == on_.end()) throw std::out_of_range("line curve is not on patch " + std::to_string(patch));
    return it->second->inverse(p_ + t * (q_ - p_));
  }

 private:
  Vec3 p_, q_;
  std::map<int, std::shared_ptr<const AffineSurface>> on_;
};

/// Builds planar models: points, straight curves, affine patches bounded by those curves.
struct PlanarBuilder {
  CadModel m;
  std::map<int, std::shared_ptr<LineCurve>> lines;

  void point(int tag, const Vec3& x) { m.points.push_back({tag, x}); }
  void line(int tag, int p, int q) {
    auto g = std::make_shared<LineCurve>(m.point(p).xyz, m.point(q).xyz);
    lines[tag] = g;
    CurveInfo c;
    c.tag = tag;
    c.geom = g;
    c.start_point = p;
    c.end_point = q;
    m.curves.push_back(c);
  }
  /// loops: signed curve tags (negative: traversed backwards), patch on the left.
  void patch(int tag, const Vec3& o, const Vec3& a, const Vec3& b, const Vec2& uv_max,
             const std::vector<std::vector<int>>& loops) {
    auto s = std::make_shared<AffineSurface>(o, a, b);
    PatchInfo p;
    p.tag = tag;
    p.type = "Plane";
    p.surface = s;
    p.uv_min = Vec2::Zero();
    p.uv_max = uv_max;
    for (const auto& loop : loops) {
      std::vector<CurveUse> uses;
      for (int sc : loop) {
        const int c = std::abs(sc);
        uses.push_back({c, sc > 0, 0});
        lines.at(c)->add_patch(tag, s);
        for (auto& ci : m.curves)
          if (ci.tag == c && std::find(ci.patches.begin(), ci.patches.end(), tag) == ci.patches.end())
            ci.patches.push_back(tag);
      }
      p.loops.push_back(uses);
    }
    m.patches.push_back(p);
  }
  CadModel done(std::string name) {
    for (auto& c : m.curves) std::sort(c.patches.begin(), c.patches.end());
    m.source = std::move(name);
    return std::move(m);
  }
};

}  // namespace

std::shared_ptr<MetricField> isotropic_metric(double h) {
  return std::make_shared<FunctionMetric>([h](const Vec3&) -> Mat3 { return Mat3::Identity() / (h * h); },
                                          "isotropic h=" + std::to_string(h));
}

std::shared_ptr<MetricField> rotated_metric(double h1, double h2, double theta) {
  const Vec3 e1(std::cos(theta), std::sin(theta), 0.0);
  const Vec3 e2(-std::sin(theta), std::cos(theta), 0.0);
  const Mat3 M = e1 * e1.transpose() / (h1 * h1) + e2 * e2.transpose() / (h2 * h2) +
                 Vec3::UnitZ() * Vec3::UnitZ().transpose() / (h1 * h1);
  return std::make_shared<FunctionMetric>([M](const Vec3&) { return M; }, "rotated constant metric");
}

CadModel rectangle(double w, double h, bool with_hole) {
  PlanarBuilder b;
  b.point(1, {0, 0, 0});
  b.point(2, {w, 0, 0});
  b.point(3, {w, h, 0});
  b.point(4, {0, h, 0});
  for (int i = 0; i < 4; ++i) b.line(i + 1, i + 1, (i + 1) % 4 + 1);
  std::vector<std::vector<int>> loops{{1, 2, 3, 4}};
  if (with_hole) {
    const double x0 = 0.35 * w, x1 = 0.65 * w, y0 = 0.35 * h, y1 = 0.65 * h;
    b.point(5, {x0, y0, 0});
    b.point(6, {x1, y0, 0});
    b.point(7, {x1, y1, 0});
    b.point(8, {x0, y1, 0});
    for (int i = 0; i < 4; ++i) b.line(i + 5, i + 5, (i + 1) % 4 + 5);
    loops.push_back({-8, -7, -6, -5});  // clockwise: the patch on its left
  }
  b.patch(1, Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), {w, h}, loops);
  return b.done(with_hole ? "rectangle with hole" : "rectangle");
}

CadModel unit_square() {
  return rectangle(1.0, 1.0, false);
}

CadModel square_chain(int n, bool ring) {
  if (n < 1 || (ring && n < 3)) throw std::invalid_argument("square_chain: bad n = " + std::to_string(n));
  PlanarBuilder b;
  // Corner k at the bottom (point k+1) and top (point n_col+k+1); a ring closes on a regular
  // polygon of unit sides, a chain lies along x.
  const int n_col = ring ? n : n + 1;
  const double rad = ring ? 0.5 / std::sin(std::numbers::pi / n) : 0.0;
  auto corner = [&](int k) -> Vec3 {
    if (!ring) return {static_cast<double>(k), 0.0, 0.0};
    const double a = 2.0 * std::numbers::pi * k / n;
    return {rad * std::cos(a), rad * std::sin(a), 0.0};
  };
  for (int k = 0; k < n_col; ++k) {
    b.point(k + 1, corner(k));
    b.point(n_col + k + 1, corner(k) + Vec3::UnitZ());
  }
  // Vertical curve k: tag k+1; bottom of square i: tag n_col+i+1; top: tag n_col+n+i+1.
  for (int k = 0; k < n_col; ++k) b.line(k + 1, k + 1, n_col + k + 1);
  for (int i = 0; i < n; ++i) {
    const int k1 = (i + 1) % n_col;
    b.line(n_col + i + 1, i + 1, k1 + 1);
    b.line(n_col + n + i + 1, n_col + i + 1, n_col + k1 + 1);
  }
  for (int i = 0; i < n; ++i) {
    const int k1 = (i + 1) % n_col;
    const Vec3 o = corner(i);
    const Vec3 a = corner(k1) - o;
    b.patch(i + 1, o, a, Vec3::UnitZ(), {1.0, 1.0},
            {{n_col + i + 1, k1 + 1, -(n_col + n + i + 1), -(i + 1)}});
  }
  return b.done(ring ? "square ring" : "square chain");
}

CadModel two_squares() {
  return square_chain(2, false);
}

CadModel three_patch_book() {
  PlanarBuilder b;
  b.point(1, {0, 0, 0});
  b.point(2, {0, 1, 0});
  b.line(1, 1, 2);  // the spine, shared by all three pages
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 3.0;
    const Vec3 d(std::cos(a), 0.0, std::sin(a));
    const int p0 = 3 + 2 * i, p1 = 4 + 2 * i;
    b.point(p0, d);
    b.point(p1, d + Vec3::UnitY());
    const int c = 2 + 3 * i;  // bottom c, outer c+1, top c+2
    b.line(c, 1, p0);
    b.line(c + 1, p0, p1);
    b.line(c + 2, p1, 2);
    // uv = (distance from the spine, y): r = u d + v e_y, loop bottom, outer, top, spine back.
    b.patch(i + 1, Vec3::Zero(), d, Vec3::UnitY(), {1.0, 1.0}, {{c, c + 1, c + 2, -1}});
  }
  return b.done("three-patch book");
}

namespace {
class CylinderSurface final : public Surface {
 public:
  explicit CylinderSurface(double R) : R_(R) {}
  void evaluate(std::span<const Vec2> uv, std::span<Vec3> xyz, std::span<Vec3> ru,
                std::span<Vec3> rv) const override {
    for (std::size_t i = 0; i < uv.size(); ++i) {
      const double c = std::cos(uv[i].x()), s = std::sin(uv[i].x());
      if (!xyz.empty()) xyz[i] = Vec3(R_ * c, R_ * s, uv[i].y());
      if (!ru.empty()) ru[i] = Vec3(-R_ * s, R_ * c, 0.0);
      if (!rv.empty()) rv[i] = Vec3::UnitZ();
    }
  }

 private:
  double R_;
};

/// Circle at height z (t = u) or the seam line (t = v) of the cylinder.
class CylinderCurve final : public CurveGeometry {
 public:
  CylinderCurve(double R, double z, bool seam, double H) : R_(R), z_(z), seam_(seam), H_(H) {}
  [[nodiscard]] std::pair<double, double> range() const override {
    return {0.0, seam_ ? H_ : 2.0 * std::numbers::pi};
  }
  void evaluate(std::span<const double> t, std::span<Vec3> xyz, std::span<Vec3> dxdt) const override {
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (seam_) {
        if (!xyz.empty()) xyz[i] = Vec3(R_, 0.0, t[i]);
        if (!dxdt.empty()) dxdt[i] = Vec3::UnitZ();
      } else {
        if (!xyz.empty()) xyz[i] = Vec3(R_ * std::cos(t[i]), R_ * std::sin(t[i]), z_);
        if (!dxdt.empty()) dxdt[i] = Vec3(-R_ * std::sin(t[i]), R_ * std::cos(t[i]), 0.0);
      }
    }
  }
  [[nodiscard]] Vec2 uv_on(int /*patch*/, double t, int which) const override {
    if (seam_) return {which == 1 ? 2.0 * std::numbers::pi : 0.0, t};
    return {t, z_};
  }

 private:
  double R_, z_;
  bool seam_;
  double H_;
};
}  // namespace

CadModel seam_cylinder(double R, double H) {
  CadModel m;
  m.source = "seam cylinder";
  m.points = {{1, Vec3(R, 0, 0)}, {2, Vec3(R, 0, H)}};
  m.curves.push_back({1, std::make_shared<CylinderCurve>(R, 0.0, false, H), 1, 1, {1}, false});
  m.curves.push_back({2, std::make_shared<CylinderCurve>(R, H, false, H), 2, 2, {1}, false});
  m.curves.push_back({3, std::make_shared<CylinderCurve>(R, 0.0, true, H), 1, 2, {1}, false});
  PatchInfo p;
  p.tag = 1;
  p.type = "Cylinder";
  p.surface = std::make_shared<CylinderSurface>(R);
  // u = 0 → 2π along the bottom, up the seam at u = 2π, back along the top, down at u = 0.
  p.loops = {{{1, true, 0}, {3, true, 1}, {2, false, 0}, {3, false, 0}}};
  p.uv_min = Vec2(0.0, 0.0);
  p.uv_max = Vec2(2.0 * std::numbers::pi, H);
  p.periodic_u = true;
  m.patches.push_back(p);
  return m;
}

}  // namespace aniquad::test
