#include "mesher/background/parity.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>

namespace aniquad {
namespace {

using Bits = std::vector<std::uint64_t>;

struct BitOps {
  std::size_t n_words;
  [[nodiscard]] static bool get(const Bits& b, int i) {
    return (b[static_cast<std::size_t>(i) >> 6] >> (i & 63)) & 1U;
  }
  static void flip(Bits& b, int i) { b[static_cast<std::size_t>(i) >> 6] ^= std::uint64_t{1} << (i & 63); }
  static void xor_into(Bits& a, const Bits& b) {
    for (std::size_t w = 0; w < a.size(); ++w) a[w] ^= b[w];
  }
};

/// Candidate order: lower cost; on a tie (within 1e-12), the set whose first difference in
/// column order (columns sorted by tag) is a curve it contains.
bool better(double ca, const Bits& a, double cb, const Bits& b, const std::vector<int>& col_order) {
  const double tol = 1e-12 * std::max({1.0, std::abs(ca), std::abs(cb)});
  if (ca < cb - tol) return true;
  if (cb < ca - tol) return false;
  for (int c : col_order) {
    const bool xa = BitOps::get(a, c), xb = BitOps::get(b, c);
    if (xa != xb) return xa;
  }
  return false;
}

double cost_of(const Bits& x, const std::vector<double>& cost) {
  double s = 0.0;
  for (std::size_t c = 0; c < cost.size(); ++c)
    if (BitOps::get(x, static_cast<int>(c))) s += cost[c];
  return s;
}

}  // namespace

double one_more_segment_cost(double L, int n) {
  const double d = std::abs(L / (n + 1) - 1.0) - std::abs(L / n - 1.0);
  return std::max(0.0, d) + 1e-6;
}

ParityResult solve_parity(const ParityProblem& pb, const ParityOptions& opt) {
  const int C = static_cast<int>(pb.curve_tags.size());
  const int P = static_cast<int>(pb.patch_tags.size());
  const std::size_t nw = (static_cast<std::size_t>(C) + 64) / 64;  // one spare bit: column C is b
  std::vector<Bits> rows(static_cast<std::size_t>(P), Bits(nw, 0));
  for (int p = 0; p < P; ++p) {
    if (pb.patch_curves[p].empty() && pb.patch_odd[p])
      throw std::runtime_error("parity: patch " + std::to_string(pb.patch_tags[p]) +
                               " has an odd boundary and no curve that can take one more segment "
                               "(only seams)");
    for (int c : pb.patch_curves[p]) BitOps::flip(rows[p], c);
    if (pb.patch_odd[p]) BitOps::flip(rows[p], C);
  }
  // Gauss-Jordan elimination over GF(2): pivot_row[c] = the row whose pivot is column c.
  std::vector<int> pivot_row(static_cast<std::size_t>(C), -1);
  std::vector<bool> used(static_cast<std::size_t>(P), false);
  for (int c = 0; c < C; ++c) {
    int r = -1;
    for (int p = 0; p < P && r < 0; ++p)
      if (!used[p] && BitOps::get(rows[p], c)) r = p;
    if (r < 0) continue;
    used[r] = true;
    pivot_row[c] = r;
    for (int p = 0; p < P; ++p)
      if (p != r && BitOps::get(rows[p], c)) BitOps::xor_into(rows[p], rows[r]);
  }
  for (int p = 0; p < P; ++p)
    if (!used[p] && BitOps::get(rows[p], C))
      throw std::runtime_error("parity: no way to make patch " + std::to_string(pb.patch_tags[p]) +
                               " even together with the patches it shares curves with");
  // Particular solution (free variables 0) and the null-space basis (one per free column).
  ParityResult res;
  Bits x(nw, 0);
  std::vector<Bits> basis;
  for (int c = 0; c < C; ++c)
    if (pivot_row[c] >= 0 && BitOps::get(rows[pivot_row[c]], C)) BitOps::flip(x, c);
  for (int f = 0; f < C; ++f) {
    if (pivot_row[f] >= 0) continue;
    Bits z(nw, 0);
    BitOps::flip(z, f);
    for (int c = 0; c < C; ++c)
      if (pivot_row[c] >= 0 && BitOps::get(rows[pivot_row[c]], f)) BitOps::flip(z, c);
    basis.push_back(std::move(z));
  }
  std::vector<int> col_order(static_cast<std::size_t>(C));
  std::iota(col_order.begin(), col_order.end(), 0);
  std::sort(col_order.begin(), col_order.end(), [&](int a, int b) {
    return pb.curve_tags[a] < pb.curve_tags[b] || (pb.curve_tags[a] == pb.curve_tags[b] && a < b);
  });
  res.null_dim = static_cast<int>(basis.size());
  Bits best = x;
  double best_cost = cost_of(x, pb.cost);
  if (res.null_dim <= opt.max_enumerated_dim) {
    // Gray-code walk: step k toggles basis vector ctz(k); every combination is visited once.
    Bits cur = x;
    double cur_cost = best_cost;
    const std::uint64_t n_comb = std::uint64_t{1} << res.null_dim;
    for (std::uint64_t k = 1; k < n_comb; ++k) {
      const Bits& z = basis[static_cast<std::size_t>(std::countr_zero(k))];
      for (std::size_t w = 0; w < nw; ++w) {
        std::uint64_t diff = z[w];
        while (diff != 0) {
          const int c = static_cast<int>(w * 64) + std::countr_zero(diff);
          diff &= diff - 1;
          if (c >= C) continue;
          cur_cost += BitOps::get(cur, c) ? -pb.cost[c] : pb.cost[c];
        }
        cur[w] ^= z[w];
      }
      if (better(cur_cost, cur, best_cost, best, col_order)) {
        best = cur;
        best_cost = cost_of(cur, pb.cost);  // no drift from the incremental sums
        cur_cost = best_cost;
      }
    }
  } else {
    res.exact = false;
    for (bool improved = true; improved;) {
      improved = false;
      for (const Bits& z : basis) {
        Bits cand = best;
        BitOps::xor_into(cand, z);
        const double cc = cost_of(cand, pb.cost);
        if (better(cc, cand, best_cost, best, col_order)) {
          best = std::move(cand);
          best_cost = cc;
          improved = true;
        }
      }
    }
  }
  for (int c = 0; c < C; ++c)
    if (BitOps::get(best, c)) res.add.push_back(c);
  res.cost = best_cost;
  return res;
}

}  // namespace aniquad
