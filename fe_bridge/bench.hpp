#pragma once
// The benchmark behind `aniquad bench`: the built-in cases through the whole pipeline, with
// seconds per stage and the quality measures, and Gmsh's own recombination (algorithms 0–3)
// on the very same background triangles in the same process, so every comparison is a ratio
// from one run; plus the cylinder sweep with the fitted exponent of time ∝ NQᵏ.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace aniquad {

struct BenchOptions {
  std::vector<std::string> cases{"plate", "wing", "nozzle", "cylinder"};
  int sweep_steps = 0;     ///< cylinder sweep c = 2^(−k/2), k = 0 … sweep_steps−1 (0: none)
  bool with_gmsh = true;   ///< also Gmsh's recombination on the same triangles
  int gmsh_max_triangles = 25000;  ///< Blossom is super-linear: skip it above this per patch
};

struct BenchResult {
  std::string table;     ///< for the terminal
  nlohmann::json json;   ///< the same figures
};

[[nodiscard]] BenchResult run_bench(const BenchOptions& opt,
                                    const std::function<void(std::string_view)>& progress = {});

}  // namespace aniquad
