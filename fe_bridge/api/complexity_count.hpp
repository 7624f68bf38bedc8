#pragma once
// --complexity N asks for N quads. The metric holds N (adapt::build_metric counts after the
// gradation); the SMT's quads average 0.9–1.1 metric units of area, so a job off by more than
// a tolerance runs once more in the metric scaled by N / quads (ScaledMetric), a third time
// when still off, and the nearest mesh is kept (correct_count). Used by the mesh and adapt commands
// (run_mesh) and by the adaptive loop of the API.
#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "fe_bridge/api/errors.hpp"

namespace aniquad {

/// The factor the metric is scaled by when `quads` are off `asked` by more than the fraction
/// `tol`; 1 when within (or tol ≤ 0, or no quads).
[[nodiscard]] inline double complexity_correction(double asked, double quads, double tol) {
  if (!(tol > 0.0) || !(quads > 0.0) || !(asked > 0.0)) return 1.0;
  return std::abs(quads / asked - 1.0) > tol ? asked / quads : 1.0;
}

/// The factor for a third try from the two before it (factors s0, s1 gave q0, q1 quads): the
/// count modelled as C · s^a through both, a held within [0.5, 2] (the count is not a smooth
/// function of the factor: a few per cent of noise), so s1 · (asked / q1)^(1/a).
[[nodiscard]] inline double next_complexity_scale(double asked, double s0, double q0, double s1, double q1) {
  double a = 1.0;
  if (s0 > 0.0 && s1 > 0.0 && q0 > 0.0 && q1 > 0.0 && std::abs(std::log(s1 / s0)) > 1e-6)
    a = std::log(q1 / q0) / std::log(s1 / s0);
  a = std::isfinite(a) ? std::clamp(a, 0.5, 2.0) : 1.0;
  return s1 * std::pow(asked / q1, 1.0 / a);
}

/// Whether the mesh made in the scaled metric replaces the first: nearer N, and complete
/// unless the first was not either.
[[nodiscard]] inline bool keep_scaled(double asked, double first_quads, bool first_done, double second_quads,
                                      bool second_done) {
  return std::abs(second_quads - asked) < std::abs(first_quads - asked) && (second_done || !first_done);
}

/// Meshes made for the count at most: the first, the scaled one, one from the two counts.
inline constexpr int kCountMeshes = 3;

/// One mesh made for the count: the metric's factor and the quads it gave.
struct CountTry {
  double scale = 1.0;
  double quads = 0.0;
};

/// The count's correction, shared by run_mesh and the adaptive loop. `kept` is the first mesh;
/// while the last one made is off `asked` by more than `tol` and fewer than `max_meshes` are
/// made, make(scale) gives another (std::optional; nullopt: it stopped, the meshes before it
/// stand): the second in the metric scaled by asked / quads, each later one by
/// next_complexity_scale from the last two. A new mesh replaces `kept` when keep_scaled says so;
/// quads(m) and done(m) read a mesh. Returns every mesh made, the first included; kept_index
/// says which one `kept` is.
template <class M, class Make, class Quads, class Done>
[[nodiscard]] std::vector<CountTry> correct_count(double asked, double tol, int max_meshes, M& kept,
                                                  std::size_t& kept_index, Make&& make, Quads&& quads,
                                                  Done&& done) {
  std::vector<CountTry> tries{{1.0, quads(kept)}};
  kept_index = 0;
  double s = complexity_correction(asked, tries[0].quads, tol);
  while (s != 1.0 && static_cast<int>(tries.size()) < max_meshes) {
    std::optional<M> again = make(s);
    if (!again) break;
    tries.push_back({s, quads(*again)});
    if (keep_scaled(asked, tries[kept_index].quads, done(kept), tries.back().quads, done(*again))) {
      kept = std::move(*again);
      kept_index = tries.size() - 1;
    }
    if (complexity_correction(asked, tries.back().quads, tol) == 1.0) break;
    const CountTry &a = tries[tries.size() - 2], &b = tries.back();
    s = next_complexity_scale(asked, a.scale, a.quads, b.scale, b.quads);
  }
  return tries;
}

/// The second mesh, make(): it can only improve the count, so a failure (finer sizes over
/// --max-quads, memory, a boundary not recovered) gives nullopt and its message in `stopped`;
/// an InternalError (a bug) still ends the job. Under MPI every rank throws the same
/// (Team::collective), so every rank takes the same branch.
template <class Make>
[[nodiscard]] auto second_mesh(Make&& make, std::string& stopped) -> std::optional<decltype(make())> {
  try {
    return make();
  } catch (const InternalError&) {
    throw;
  } catch (const std::exception& e) {
    stopped = e.what();
    return std::nullopt;
  }
}

}  // namespace aniquad
