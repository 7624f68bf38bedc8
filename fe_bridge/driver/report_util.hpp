#pragma once
// Small helpers shared by the serial and the MPI drivers.
#include <chrono>
#include <span>
#include <string>

#include "fe_bridge/api/api.hpp"
#include "fe_bridge/driver/order2.hpp"
#include "mesher/core/stopwatch.hpp"

namespace aniquad {

/// Fills the patch's quality, on the surface as `aniquad quality` measures the written file
/// (patch_quality_on_surface; node_ids as there; not with with_quality false: a sub-patch,
/// whose stitched patch is measured instead), and its node counts; with face_sj, each face's
/// scaled Jacobian of that measure too (for_each_face order: the file's /Mesh/quality, which
/// the writer then need not measure again); throws std::logic_error when the SMT
/// refused its input (the parity solve guarantees even boundaries, so that is a bug, exit code 3).
void finish_patch_report(PatchReport& r, const Mesh& mesh, const MetricField& metric,
                         std::span<const std::int64_t> node_ids = {}, bool with_quality = true,
                         std::vector<double>* face_sj = nullptr);
/// Totals the patches' quality and sets the status (Partial when any patch is) and message.
void finish_report(MeshReport& report);

/// Order 2 (order2.hpp): a warning for the quads whose inner edges were straightened, and the
/// quads still folded as defects of their patches (the run then is partial).
void add_curved_defects(MeshReport& report, const std::vector<CurvedDefect>& curved);
/// One line per face invalid on the surface, "patch 3 face 17 at (x, y, z): folded (-0.42)",
/// the first `max_lines` of them and a line counting the rest; empty when every patch is valid.
[[nodiscard]] std::string defect_lines(const std::vector<PatchReport>& patches, std::size_t max_lines = 20);
/// One progress line for a finished patch.
[[nodiscard]] std::string patch_line(const PatchReport& r, Stage stage);

}  // namespace aniquad
