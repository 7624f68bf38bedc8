#pragma once
// The anisotropic systemic merging technique (the paper's §2.1 steps (ii)–(vi), §3.2–3.6):
// converts the triangles of one patch into quads, measuring every length and angle in the
// node metrics (eqs. A4, A5), then cleans up and smooths the all-quad mesh.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "mesher/core/mesh.hpp"
#include "mesher/core/patch_metric.hpp"
#include "mesher/core/surface.hpp"

namespace aniquad {

/// How the base segment of the next quad is chosen (§3.3).
enum class BaseSelection : std::uint8_t {
  HValue,  ///< smallest score log(H) + w·(angle deviation), eq. 1 (Fig. 16)
  Level,   ///< smallest front level first (a boundary layer of quads first, Fig. 17), then as HValue
};

struct PostOptions {
  bool remove_doublets = true;    ///< valence-2 interior nodes: their two quads become one
  bool collapse_diamonds = true;  ///< quads with two opposite valence-3 interior nodes
  /// Edge rotations between two quads that lower the valence deviation (valence.hpp).
  bool rotate_edges = true;
  double rotate_min_sine = 0.3;  ///< smallest metric corner sine of a rotated quad
  int smoothing_passes = 5;      ///< global metric-space smoothing, never inverting
  /// A smoothing pass revisits a node only when it or a neighbour moved, in the pass before,
  /// by more than this metric length (0: every node every pass).
  double settle_length = 0.02;
  /// The smoothing passes move each node to the best of a few targets by a metric energy
  /// (optimize.hpp) instead of the plain area-weighted centroid.
  bool optimize = true;
  double w_len = 2.0;       ///< optimize: weight of the metric length term (DEFAULTS.md)
  double sine_floor = 0.5;  ///< optimize: a move may lower a star's min corner sine to this
  /// Worst-element repair after the smoothing (untangle.hpp): the free nodes of faces whose
  /// metric scaled Jacobian is below untangle_target maximise their star's smallest corner
  /// sine; then polish_passes smoothing passes and a second repair (DEFAULTS.md).
  bool untangle = true;
  double untangle_target = 0.5;
  int untangle_rounds = 4;
  int polish_passes = 2;
};

struct SmtOptions {
  BaseSelection selection = BaseSelection::HValue;
  /// θrect: the ideal frontal angle of a base segment's ends (radians, §3.3).
  double theta_rect = 1.5707963267948966;
  /// Weight of the frontal-angle deviation (radians / (π/2)) against log(H) in the base key.
  double angle_weight = 1.0;
  /// An adjacent front segment is reused as side edge when the frontal angle at that end is
  /// below this (radians; Q-Morph's 3π/4).
  double reuse_angle = 2.356194490192345;
  /// A side edge whose metric angle with the base deviates more than this from 90° is
  /// improved by one swap when the swap helps (radians).
  double side_swap_tol = 0.436;
  /// Weight of |log l| (metric length) against the angle deviation from 90° (radians) in the
  /// side-edge score. The conversion is run once per weight listed, on copies of the mesh, and
  /// the result with the best quality score (metric lengths in [1/√2, √2] + quads with all
  /// metric angles in [45°, 135°] + min scaled Jacobian; ties: the first) is kept.
  std::vector<double> side_length_weights{1.5, 0.5};
  /// With several side_length_weights: pick the run by its quality score before the global
  /// post-processing and post-process only that one, instead of every run (DEFAULTS.md).
  bool pick_before_post = true;
  /// A side edge ending on the front is divided (to keep the front's loops even) only when
  /// its metric length is at least this; shorter ones make the base try the adjacent segment.
  double min_divide_length = 1.3;
  /// Frontal segment seaming (§3.5.1 (2)) at frontal angles ≤ this (radians, the paper's 30°)…
  double seam_angle = 0.5235987755982988;
  /// …when the two segments' metric lengths differ by at most this ratio. Above it (up to
  /// twice it) a transition seam is made when transition_seams is set: the longer segment is
  /// halved and its quad becomes a quad and a triangle that returns to the unconverted side,
  /// then the short segment is seamed with the half at the corner (former.cpp; DEFAULTS.md).
  double seam_length_ratio = 2.5;
  bool transition_seams = true;
  /// Merging-front splitting (§3.5.1 (3), Fig. 11): an interior edge between two front nodes
  /// shorter than split_ratio in the metric and than split_ratio × the mean length of their
  /// front segments spans a narrow region; it is collapsed (its slender triangles deleted),
  /// which divides the front into two loops — only when both stay even and at least 4 long,
  /// and when no quad around the merged node gets a metric corner sine below split_min_sine
  /// and no corner there gets worse than the worst one before. Checked at the new quad's nodes
  /// and at a base's ends before its quad is formed. Off by default: merging the two sides of a
  /// narrow region distorts the quads round it more than the region's thin quads are
  /// distorted (DEFAULTS.md).
  bool front_splitting = false;
  double split_ratio = 0.35;
  double split_min_sine = 0.4;
  /// Structural enhancement (Fig. 9): a triangle next to the new quad with a metric angle above
  /// this is swapped when the swap raises its minimum angle (radians).
  double max_tri_angle = 2.6179938779914944;
  bool structural_enhancement = true;
  bool seaming = true;
  /// Local smoothing after each quad (§3.5.2): passes of the paper's order (i)–(iv); the paper
  /// uses 3 passes with step (iv), one without it keeps more unit lengths (DEFAULTS.md).
  int smoothing_passes = 1;
  double omega = 0.5;  ///< eq. 4 weight
  /// A smoothing move is kept only when it does not lower the smallest metric corner sine of
  /// the node's elements (beyond the paper, which only undoes inverting moves).
  bool guarded_smoothing = true;
  /// Step (iv): area-weighted smoothing of the other neighbours of the new quad.
  bool smooth_neighbours = false;
  /// Most triangles one merge may swallow (a larger enclosed region means the top edge went
  /// astray; the base segment is then tried otherwise).
  int max_enclosed_triangles = 16;
  /// Attempts per base segment before it is left for the fallback.
  int max_attempts = 2;
  /// Guaranteed fallback for the triangles the front leaves (see fallback.hpp).
  bool fallback = true;
  /// Run post_process() with post_options after the conversion.
  bool post = true;
  PostOptions post_options;
  /// Worst-quality repair of the pipeline (fe_bridge's convert_checked, with the CAD surface;
  /// not convert_to_quads itself): on a patch valid on the surface, the quads whose metric
  /// scaled Jacobian is below refill_below get their cavity re-filled (cavity.hpp), kept when
  /// the patch stays valid and all quads and its smallest scaled Jacobians rise; up to
  /// refill_rounds rounds of at most 32 tries, on patches of at most 250,000 faces. 0: off.
  double refill_below = 0.3;
  int refill_rounds = 2;
  /// Called with the mesh after the n-th quad for every n listed (Fig. 16 pictures).
  std::vector<int> snapshot_at;
  std::function<void(const Mesh&, int n_quads)> snapshot;
};

/// The faster preset (`aniquad mesh --fast`): the front runs once, with side_length_weights
/// {1.5}, and the global smoothing moves each node to its guarded area-weighted centroid
/// instead of the energy optimiser (PostOptions::optimize off). The guarantees are the same
/// (all quads, none inverted, boundary untouched, deterministic); the figures (smt_cases
/// --fast, smt_bench --fast) are in README.md. Leaves every other option as it is.
inline void use_fast_preset(SmtOptions& o) {
  o.side_length_weights = {1.5};
  o.post_options.optimize = false;
}

enum class SmtStatus : std::uint8_t { Done, Partial, InvalidInput };

/// Counts of every operation done (for reports and tests).
struct SmtCounts {
  int quads_front = 0;     ///< quads formed by the merging front (§3.4)
  int quads_closing = 0;   ///< quads formed by the 4/6-segment closing rules
  int quads_pole = 0;      ///< quads formed round poles before the front (pole_fan.hpp)
  int quads_pairing = 0;   ///< quads from adjacent leftover triangle pairs (fallback)
  int fallback_rings = 0;  ///< star-polygon ring quadrangulations (fallback)
  int fallback_moves = 0;  ///< triangle moves along dual paths (fallback)
  int fallback_paths = 0;  ///< dual paths split at edge midpoints (fallback)
  int swaps = 0;
  int splits = 0;      ///< side-edge divisions (even-front condition)
  int recoveries = 0;  ///< top edges recovered by swaps
  int seams = 0;
  int transition_seams = 0;  ///< seams of different lengths through a transition (halved segment)
  int front_splits = 0;      ///< merging-front divisions at narrow regions (Fig. 11)
  int node_deletions = 0;
  int enhancement_swaps = 0;
  int failed_bases = 0;  ///< base segment attempts that formed no quad
  int smooth_floating = 0, smooth_row = 0, smooth_area = 0, smooth_rejected = 0;
};

struct SmtResult {
  SmtStatus status = SmtStatus::Done;
  std::string message;
  int n_quads = 0;
  int n_triangles_left = 0;
  SmtCounts counts;
  double seconds_front = 0.0;  ///< steps (ii)–(v)
  double seconds_fallback = 0.0;
  double seconds_post = 0.0;  ///< step (vi)
};

/// Converts every triangle of the mesh into quads. The patch boundary (nodes and edges) is
/// never changed. Preconditions: a valid mesh (validate()), faces CCW in (u,v), boundary nodes
/// classified Curve/Vertex. Odd boundary loops are refused (InvalidInput, the mesh untouched).
/// metric: evaluates xyz and M where nodes move or are created; when null, new nodes take the
/// log-Euclidean mean of their parents' metrics and moved nodes keep theirs, xyz follows an
/// affine fit of the neighbourhood. Deterministic. O(NQ log NQ).
SmtResult convert_to_quads(Mesh& mesh, const SmtOptions& opt = {}, const PatchMetric* metric = nullptr);

struct PostResult {
  int doublets = 0;
  int diamonds = 0;
  int rotations = 0;
  int moves = 0;
  int rejected_moves = 0;
  int untangle_moves = 0;
  /// Smallest face score over all faces (corner sine, or edge metric length / 0.4: untangle.cpp)
  double min_sine_before_untangle = 1.0;
  double min_sine_after_untangle = 1.0;
  double seconds = 0.0;
};

/// Moves the free nodes of the faces listed (indices into the mesh) to unfold them on the
/// surface (surface_untangle.hpp): each face convex in (u,v) and no edge collapsing, as every
/// move of the SMT. For a mesh that convert_to_quads left folded on the surface where the (u,v)
/// chart is distorted (near a pole, a face more curved than the size). Returns the moves.
int repair_folds_on_surface(Mesh& mesh, const Surface& surface, const PatchMetric* metric,
                            std::span<const int> faces);

/// Global post-processing (§3.6) of a mixed or all-quad mesh: topological clean-up, then
/// smoothing in metric space. Boundary nodes never move; no element is ever inverted.
PostResult post_process(Mesh& mesh, const PostOptions& opt = {}, const PatchMetric* metric = nullptr);

}  // namespace aniquad
