#include "mesher/background/curves.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aniquad {
namespace {

/// f(t) = sqrt(r'(t)ᵀ M3D(r(t)) r'(t)) at every t.
void integrand(const CurveInfo& c, const MetricField& field, std::span<const double> t,
               std::vector<double>& f) {
  std::vector<Vec3> x(t.size()), dx(t.size());
  c.geom->evaluate(t, x, dx);
  f.resize(t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    f[i] = std::sqrt(std::max(0.0, dx[i].dot(field.at(x[i]) * dx[i])));
}

}  // namespace

CurveLengthTable curve_length_table(const CurveInfo& c, const MetricField& field, const CurveOptions& opt) {
  if (!c.geom) throw std::invalid_argument("curve " + std::to_string(c.tag) + " has no geometry");
  const auto [t0, t1] = c.geom->range();
  if (!(t1 > t0))
    throw std::invalid_argument("curve " + std::to_string(c.tag) + " has an empty range [" +
                                std::to_string(t0) + ", " + std::to_string(t1) + "]");
  if (c.is_degenerate) return {{t0, t1}, {0.0, 0.0}};
  // Knots t_k with values f_k, and per interval the midpoint value fm_k: Simpson vs composite
  // trapezoid on each interval decides whether it is halved.
  const int n0 = std::max(2, opt.initial_samples);
  std::vector<double> kt(n0 + 1), mt(n0);
  for (int k = 0; k <= n0; ++k) kt[k] = t0 + (t1 - t0) * k / n0;
  for (int k = 0; k < n0; ++k) mt[k] = 0.5 * (kt[k] + kt[k + 1]);
  std::vector<double> kf, mf;
  integrand(c, field, kt, kf);
  integrand(c, field, mt, mf);
  std::vector<double> nt, nf, nmt, nmf, q, qf;
  for (int round = 0; round < opt.max_rounds; ++round) {
    std::vector<std::uint8_t> refine(mt.size(), 0);
    q.clear();
    // Past max_intervals only the length bound refines: a metric that jumps or is noisy along
    // the curve (a folded prior mesh) never meets the relative tolerance, and halving where it
    // fails made 2 million intervals on one curve (14 s) before.
    const bool capped = mt.size() >= static_cast<std::size_t>(opt.max_intervals);
    for (std::size_t k = 0; k < mt.size(); ++k) {
      const double h = kt[k + 1] - kt[k];
      const double simpson = (kf[k] + 4.0 * mf[k] + kf[k + 1]) * h / 6.0;
      const double trap = (kf[k] + 2.0 * mf[k] + kf[k + 1]) * h / 4.0;
      if (simpson > opt.max_sample_length ||
          (!capped && std::abs(simpson - trap) > opt.rel_tol * std::max(simpson, 1e-12))) {
        refine[k] = 1;
        q.push_back(0.5 * (kt[k] + mt[k]));
        q.push_back(0.5 * (mt[k] + kt[k + 1]));
      }
    }
    if (q.empty()) break;
    integrand(c, field, q, qf);
    nt.clear();
    nf.clear();
    nmt.clear();
    nmf.clear();
    std::size_t iq = 0;
    for (std::size_t k = 0; k < mt.size(); ++k) {
      nt.push_back(kt[k]);
      nf.push_back(kf[k]);
      if (refine[k]) {
        nmt.push_back(q[iq]);
        nmf.push_back(qf[iq]);
        nt.push_back(mt[k]);
        nf.push_back(mf[k]);
        nmt.push_back(q[iq + 1]);
        nmf.push_back(qf[iq + 1]);
        iq += 2;
      } else {
        nmt.push_back(mt[k]);
        nmf.push_back(mf[k]);
      }
    }
    nt.push_back(kt.back());
    nf.push_back(kf.back());
    std::swap(kt, nt);
    std::swap(kf, nf);
    std::swap(mt, nmt);
    std::swap(mf, nmf);
  }
  // Table over knots and midpoints; Simpson per interval, split at the midpoint by the
  // trapezoid rule of each half (scaled so the halves add up to Simpson's value).
  CurveLengthTable tab;
  tab.t.reserve(2 * mt.size() + 1);
  tab.s.reserve(2 * mt.size() + 1);
  tab.t.push_back(kt[0]);
  tab.s.push_back(0.0);
  double s = 0.0;
  for (std::size_t k = 0; k < mt.size(); ++k) {
    const double h = kt[k + 1] - kt[k];
    const double simpson = (kf[k] + 4.0 * mf[k] + kf[k + 1]) * h / 6.0;
    const double a = (kf[k] + mf[k]), b = (mf[k] + kf[k + 1]);
    const double first = a + b > 0.0 ? simpson * a / (a + b) : 0.5 * simpson;
    tab.t.push_back(mt[k]);
    tab.s.push_back(s + first);
    s += simpson;
    tab.t.push_back(kt[k + 1]);
    tab.s.push_back(s);
  }
  return tab;
}

std::vector<double> equal_length_params(const CurveLengthTable& table, int n) {
  if (n < 1)
    throw std::invalid_argument("equal_length_params: n = " + std::to_string(n) + " (>= 1 expected)");
  std::vector<double> t(static_cast<std::size_t>(n) + 1);
  t.front() = table.t.front();
  t.back() = table.t.back();
  const double L = table.length();
  std::size_t j = 1;
  for (int k = 1; k < n; ++k) {
    if (L <= 0.0) {  // degenerate: equal parameter steps
      t[k] = t.front() + (t.back() - t.front()) * k / n;
      continue;
    }
    const double target = L * k / n;
    while (j + 1 < table.s.size() && table.s[j] < target) ++j;
    const double s0 = table.s[j - 1], s1 = table.s[j];
    const double w = s1 > s0 ? (target - s0) / (s1 - s0) : 0.0;
    t[k] = table.t[j - 1] + std::clamp(w, 0.0, 1.0) * (table.t[j] - table.t[j - 1]);
  }
  return t;
}

int default_segments(const CurveInfo& c, double L) {
  if (c.is_degenerate) return 1;
  const bool closed = c.start_point < 0 || c.start_point == c.end_point;
  const int n_min = closed ? 3 : 1;
  return std::max(n_min, static_cast<int>(std::lround(L)));
}

}  // namespace aniquad
