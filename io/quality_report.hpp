#pragma once
// The quality report for people and scripts: JSON (per patch and in total) and a plain-text
// table for the terminal, both from mesher/core/quality.hpp's QualityReport.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mesher/core/quality.hpp"

namespace aniquad::io {

struct PatchQuality {
  int patch = 0;         ///< CAD surface tag
  QualityReport report;  ///< measure_quality of that patch's mesh
};

/// One report as JSON: counts, statistics (min/mean/max), fractions, histograms (lo, hi,
/// counts, underflow, overflow). NaN and ±inf (empty statistics) become null.
/// With `with_values`, also the raw per-edge / per-face vectors.
[[nodiscard]] nlohmann::json quality_json(const QualityReport& r, bool with_values = false);

/// {"patches": [{"patch": tag, …}, …], "total": {…}}; the total is combine() of the patches,
/// patches sorted by tag.
[[nodiscard]] nlohmann::json quality_json(const std::vector<PatchQuality>& patches, bool with_values = false);

/// A fixed-width table, one row per patch (sorted by tag) and a "total" row: counts, the
/// fractions of metric edge lengths in [1/√2, √2] and [0.5, 2], of quads with all angles in
/// [45°, 135°] and [60°, 120°], min and mean scaled Jacobian, irregular interior nodes.
[[nodiscard]] std::string quality_table(const std::vector<PatchQuality>& patches);

/// Writes quality_json(patches) to `path` (pretty, via `<path>.tmp` + rename). Throws IoError.
void write_quality_json(const std::vector<PatchQuality>& patches, const std::string& path,
                        bool with_values = false);

}  // namespace aniquad::io
