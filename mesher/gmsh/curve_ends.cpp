#include "mesher/gmsh/curve_ends.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesher/gmsh/gmsh_error.hpp"

namespace aniquad::gmsh_detail {
namespace {

/// The nearest of the adjacent points to x and its distance (-1 and ∞ when there is none).
std::pair<int, double> nearest(const std::vector<PointInfo>& points, const std::vector<int>& down,
                               const Vec3& x) {
  std::pair<int, double> best{-1, std::numeric_limits<double>::infinity()};
  for (const auto& info : points)
    if (std::find(down.begin(), down.end(), info.tag) != down.end() && (info.xyz - x).norm() < best.second)
      best = {info.tag, (info.xyz - x).norm()};
  return best;
}

}  // namespace

std::pair<int, int> curve_end_points(const std::vector<PointInfo>& points, const std::vector<int>& down,
                                     const Vec3& front, const Vec3& back, double tol,
                                     const std::string& ctx) {
  const auto [a, da] = nearest(points, down, front);
  const auto [b, db] = nearest(points, down, back);
  const int start = da <= tol ? a : -1, end = db <= tol ? b : -1;
  if ((start < 0) != (end < 0)) {
    const bool at_start = start < 0;
    const double gap = at_start ? da : db;
    throw GmshError(
        ctx + ": its " + (at_start ? "start" : "end") + " is on none of its CAD points (" +
        (std::isfinite(gap) ? fmt::format("the nearest is {:.3g} away", gap) : std::string("it has none")) +
        fmt::format(", tolerance {:.3g})", tol));
  }
  return {start, end};
}

}  // namespace aniquad::gmsh_detail
