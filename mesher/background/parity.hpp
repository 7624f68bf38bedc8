#pragma once
// The global parity solve: every patch boundary must end with an even
// number of segments for a full-quad conversion. Over GF(2): A x = b, A[p][c] = number of uses
// of curve c in the loops of patch p (mod 2; a seam is used twice and drops out), b[p] = the
// parity of patch p's boundary, x[c] = 1 when curve c gets one more segment. Among all
// solutions the one of least total cost is chosen.
#include <string>
#include <vector>

namespace aniquad {

struct ParityProblem {
  std::vector<int> curve_tags;  ///< per curve (column), for tie-breaking and messages
  std::vector<double> cost;     ///< per curve: how much one more segment hurts (>= 0)
  std::vector<int> patch_tags;  ///< per patch (row)
  /// Per patch: the curve columns used an odd number of times in its loops.
  std::vector<std::vector<int>> patch_curves;
  std::vector<bool> patch_odd;  ///< per patch: its boundary has an odd number of segments
};

struct ParityResult {
  std::vector<int> add;  ///< curve columns that get one more segment, ascending
  double cost = 0.0;
  bool exact = true;  ///< false when the null space was too big to enumerate
  int null_dim = 0;   ///< dimension of the solution space's null space
};

struct ParityOptions {
  int max_enumerated_dim = 20;  ///< enumerate 2^dim solutions up to this, greedy above
};

/// Solves the parity system. Exact minimum when null_dim <= max_enumerated_dim (Gaussian
/// elimination over GF(2), then a Gray-code walk over the null space); otherwise a greedy
/// descent from the particular solution (toggle any null-space basis vector that lowers the
/// cost until none does). Ties break towards adding to lower curve tags.
/// Throws std::runtime_error naming the patch when a patch is odd and no curve can change its
/// parity (all its curves are seams or it has none). O(P·C²/64 + 2^dim·C).
[[nodiscard]] ParityResult solve_parity(const ParityProblem& pb, const ParityOptions& opt = {});

/// One more segment on a curve of metric length L that has n: |L/(n+1) − 1| − |L/n − 1|,
/// clamped at 0, plus 1e-6 so that fewer curves win among otherwise free choices.
[[nodiscard]] double one_more_segment_cost(double L, int n);

}  // namespace aniquad
