#include "mesher/background/remesh.hpp"

#include <algorithm>
#include <ctime>

namespace aniquad::bg {
namespace {

struct Remesher {
  TriStore& s;
  const BatchEval& eval;
  const RemeshOptions& opt;
  Classification surface_cls;
  RemeshStats st;
  std::vector<int> pending;  // vertices whose xyz / M must be (re)evaluated
  std::vector<Vec2> buf_uv;
  std::vector<Vec3> buf_x;
  std::vector<Mat2> buf_M;
  std::vector<int> stack;
  std::uint32_t last_swap = 0;  // triangles stamped after this pass need a swap check

  void flush() {
    if (pending.empty()) return;
    buf_uv.resize(pending.size());
    buf_x.resize(pending.size());
    buf_M.resize(pending.size());
    for (std::size_t k = 0; k < pending.size(); ++k) buf_uv[k] = s.p[pending[k]];
    eval(buf_uv, buf_x, buf_M);
    for (std::size_t k = 0; k < pending.size(); ++k) {
      s.x[pending[k]] = buf_x[k];
      s.M[pending[k]] = buf_M[k];
    }
    pending.clear();
  }

  /// True when splitting edge (t,i) at q (off the segment: an edge at a pole) leaves the four
  /// triangles positive in (u,v) (see TriStore::split for the stencil).
  bool split_keeps_positive(int t, int i, const Vec2& q) const {
    const int a = s.tv[t][i], b = s.tv[t][nx3(i)], c = s.tv[t][pv3(i)];
    const int h2 = s.tn[t][i];
    const int d = s.tv[h2 / 3][h2 % 3];
    const auto& P = s.p;
    // Positive with a margin (relative to the squared edge lengths): no (u,v) sliver.
    auto ok = [](const Vec2& x, const Vec2& y, const Vec2& z) {
      return orient(x, y, z) > 1e-6 * ((y - x).squaredNorm() + (z - y).squaredNorm() + (x - z).squaredNorm());
    };
    return ok(P[a], P[b], q) && ok(P[a], q, P[c]) && ok(P[d], P[c], q) && ok(P[d], q, P[b]);
  }

  /// One sweep: each untouched triangle splits its longest interior edge above lmax, when
  /// the neighbour is untouched too (longest-edge bisection keeps shapes).
  /// With `only` (ascending ids), just those triangles are visited: a superset of the ones
  /// that can split (see remesh()), so the result is the full sweep's. Triangles with a long
  /// edge that did not split are appended to `retry`.
  long split_pass(const std::vector<int>* only = nullptr, std::vector<int>* retry = nullptr) {
    ++s.pass;
    long n = 0;
    const int nt = static_cast<int>(s.tv.size());
    const int nv = only != nullptr ? static_cast<int>(only->size()) : nt;
    for (int it = 0; it < nv; ++it) {
      const int t = only != nullptr ? (*only)[static_cast<std::size_t>(it)] : it;
      if (s.tdead[t] || s.stamp[t] == s.pass) continue;
      int best = -1;
      double lbest = opt.lmax;
      for (int k = 0; k < 3; ++k) {
        if (s.tn[t][k] < 0) continue;
        const double l = s.edge_len(t, k);
        if (l > lbest) {
          lbest = l;
          best = k;
        }
      }
      if (best < 0) continue;
      if (s.stamp[s.tn[t][best] / 3] == s.pass) {
        if (retry != nullptr) retry->push_back(t);
        continue;
      }
      const int a = s.tv[t][nx3(best)], b = s.tv[t][pv3(best)];
      Vec2 mid = 0.5 * (s.p[a] + s.p[b]);
      if (s.is_pole(a) || s.is_pole(b)) {
        // The middle of the edge on the surface: half-way between the far end and the pole
        // seen from it (the (u,v) mid-point sits at another angle about the apex); the (u,v)
        // mid-point when that would fold the triangles in (u,v).
        const Vec2 on_surface =
            s.is_pole(a) ? 0.5 * (s.seen_from(a, s.p[b]) + s.p[b]) : 0.5 * (s.p[a] + s.seen_from(b, s.p[a]));
        if (split_keeps_positive(t, best, on_surface)) mid = on_surface;
      }
      // No split that leaves a (u,v) sliver: near a pole the (u,v) triangles are thin, and
      // elsewhere a triangle whose opposite corner lies almost on the edge (a strongly
      // anisotropic metric refined from an isotropic start) would put the new node on top of
      // it, and the cascade of splits that follows ends in coincident nodes. The sliver is
      // left to the swaps; its edge is split once they have made it a proper triangle.
      if (!split_keeps_positive(t, best, mid)) {
        if (retry != nullptr) retry->push_back(t);
        continue;
      }
      const int m = s.add_vertex(mid, 0.5 * (s.M[a] + s.M[b]), 0.5 * (s.x[a] + s.x[b]), surface_cls, false);
      s.split(t, best, m);
      pending.push_back(m);
      ++n;
    }
    st.n_split += n;
    flush();
    return n;
  }

  /// Swaps from a work stack seeded with the interior edges of the triangles touched since
  /// the last swap sweep; a swap re-queues the four outer edges of its quad.
  /// With `seeds` (ascending ids, holding every triangle stamped since the last swap sweep)
  /// the stack is seeded from those only, in the same order as the full scan.
  long swap_all(const std::vector<int>* seeds = nullptr) {
    ++s.pass;
    stack.clear();
    const int nt = static_cast<int>(s.tv.size());
    const int ns = seeds != nullptr ? static_cast<int>(seeds->size()) : nt;
    for (int it = 0; it < ns; ++it) {
      const int t = seeds != nullptr ? (*seeds)[static_cast<std::size_t>(it)] : it;
      if (s.tdead[t] || s.stamp[t] <= last_swap) continue;
      for (int k = 0; k < 3; ++k)
        if (s.tn[t][k] > 3 * t + k) stack.push_back(3 * t + k);
    }
    long n = 0;
    const long cap = 20L * static_cast<long>(stack.size()) + 100;
    while (!stack.empty() && n < cap) {
      const int h = stack.back();
      stack.pop_back();
      const int t = h / 3, k = h % 3;
      if (s.tdead[t] || s.tn[t][k] < 0) continue;
      const int nb = s.tn[t][k];
      const int t2 = nb / 3;
      const int a = s.tv[t][k], b = s.tv[t][nx3(k)], c = s.tv[t][pv3(k)], d = s.tv[t2][nb % 3];
      const double q_old = std::min(s.quality(t), s.quality(t2));
      const double q_new = std::min(s.tri_quality(a, b, d), s.tri_quality(d, c, a));
      if (!(q_new > q_old * opt.swap_gain + 1e-12) || !s.can_swap(t, k)) continue;
      s.swap(t, k);
      ++n;
      stack.push_back(3 * t + 0);
      stack.push_back(3 * t + 2);
      stack.push_back(3 * t2 + 0);
      stack.push_back(3 * t2 + 2);
    }
    st.n_swap += n;
    last_swap = s.pass;
    return n;
  }

  long collapse_pass() {
    ++s.pass;
    long n = 0;
    const int nt = static_cast<int>(s.tv.size());
    for (int t = 0; t < nt; ++t) {
      if (s.tdead[t] || s.stamp[t] == s.pass) continue;
      for (int k = 0; k < 3; ++k) {
        if (s.tn[t][k] < 0 || s.edge_len(t, k) >= opt.lmin) continue;
        const int u = s.tv[t][nx3(k)], w = s.tv[t][pv3(k)];
        // Remove the end with the larger id first (the newer node): deterministic.
        const int first = std::max(u, w), second = std::min(u, w);
        if (s.collapse(t, k, first, opt.collapse_lmax) || s.collapse(t, k, second, opt.collapse_lmax)) {
          ++n;
          break;
        }
      }
    }
    st.n_collapse += n;
    return n;
  }

  /// Moves every interior node towards the mean of the points at unit metric distance from
  /// its neighbours along the current edges; accepted only if every triangle of the ball stays
  /// positive and the ball's minimum quality does not drop.
  long smooth_sweep() {
    ++s.pass;
    long n = 0;
    const int nv = static_cast<int>(s.p.size());
    for (int v = 0; v < nv; ++v) {
      if (s.vdead[v] || s.fixed[v] || s.vtri[v] < 0) continue;
      if (!s.ball(v)) continue;
      const Vec2 p0 = s.p[v];
      Vec2 target = Vec2::Zero();
      double q_old = 1.0;
      for (int e : s.ball_buf) {
        const int T = e / 3, li = e % 3;
        const int w = s.tv[T][nx3(li)];
        const Vec2 pw = s.is_pole(w) ? s.seen_from(w, p0) : s.p[w];
        const double l = s.len(v, w);
        target += pw + (p0 - pw) / std::max(l, 1e-12);
        q_old = std::min(q_old, s.quality(T));
      }
      target /= static_cast<double>(s.ball_buf.size());
      for (double omega : {1.0, 0.5, 0.25}) {
        s.p[v] = p0 + omega * (target - p0);
        bool ok = true;
        for (int e : s.ball_buf) {
          const double q = s.quality(e / 3);
          if (!(q > 0.0) || q < q_old) {
            ok = false;
            break;
          }
        }
        if (ok) break;
        s.p[v] = p0;
      }
      if (s.p[v] != p0) {
        for (int e : s.ball_buf) s.mark(e / 3);
        pending.push_back(v);
        ++n;
      }
    }
    flush();
    st.n_moved += n;
    return n;
  }
};

/// CPU seconds of the calling thread.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double seconds_since(double t0) {
  return cpu_now() - t0;
}

}  // namespace

RemeshStats remesh(TriStore& s, const BatchEval& eval, int patch_tag, const RemeshOptions& opt) {
  Remesher r{s, eval, opt, Classification{NodeKind::Surface, patch_tag, 0.0}, {}, {}, {}, {}, {}, {}};
  auto t0 = cpu_now();
  int n_sorted = s.n_live_tris;
  // Work lists: a triangle can split in a pass only if it changed since the previous one
  // (its edges' lengths depend on its own nodes only: new nodes come with new triangles) or
  // it had a long edge and did not split (its neighbour was busy, or the split would make a
  // sliver: that depends on the neighbour). So each pass visits those instead of every
  // triangle (the passes grow like log NT; a full sweep each made refinement O(NT log NT)),
  // in ascending order: the same splits as full sweeps.
  std::vector<int> touched, retry, work;
  bool full = true;
  auto sorted_live = [&](std::vector<int>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    std::erase_if(v, [&](int t) { return s.tdead[t] != 0; });
  };
  s.touched = &touched;
  for (int it = 0; it < opt.max_refine_passes; ++it) {
    if (s.n_live_tris > 4 * n_sorted + 1000) {  // keep neighbours close in memory as it grows
      s.renumber();
      n_sorted = s.n_live_tris;
      full = true;
    }
    touched.clear();
    retry.clear();
    const long ns = r.split_pass(full ? nullptr : &work, &retry);
    // A split appends its new triangles and node at the end of the arrays, far from the
    // neighbours that the swaps read next. Once the store outgrows the caches, the swap passes
    // waited on those loads: from opt.locality_min_triangles on, the store is renumbered after
    // every 1.5× of growth, between the splits and their swaps (background_bench 14 8 3:
    // refinement at 2.8M triangles 1.5 → 1.15 CPU s per million, fitted k 1.04–1.06 →
    // 0.99–1.03). Smaller stores keep the rule above only (their refinement time per triangle
    // grows little: 0.8 → 0.9 s per million from 44k to 176k), and so their meshes.
    bool renumbered = false;
    if (s.n_live_tris >= opt.locality_min_triangles && 2 * s.n_live_tris > 3 * n_sorted) {
      s.renumber();
      n_sorted = s.n_live_tris;
      renumbered = true;
      ++r.st.n_renumbers;
    }
    ++r.st.n_passes;
    if (renumbered) {
      // touched and retry hold ids from before the renumbering: the swaps seed from the
      // stamps (a full scan), and the next split pass scans everything.
      r.swap_all(nullptr);
      work.clear();
      full = true;
    } else {
      // Seeds of the swaps: what the split pass stamped (the first sweep after a full pass
      // scans everything, as before).
      work = touched;
      sorted_live(work);
      r.swap_all(full ? nullptr : &work);
      work.swap(touched);
      work.insert(work.end(), retry.begin(), retry.end());
      sorted_live(work);
      full = false;
    }
    if (ns == 0) break;
  }
  s.touched = nullptr;
  s.renumber();
  r.last_swap = 0;  // stamps were permuted, not reset: every triangle counts as touched
  r.st.seconds_refine = seconds_since(t0);
  t0 = cpu_now();
  for (int cycle = 0; cycle < opt.improve_cycles; ++cycle) {
    const long nc = r.collapse_pass();
    r.swap_all();
    for (int k = 0; k < opt.smooth_sweeps; ++k) r.smooth_sweep();
    r.swap_all();
    const long ns = r.split_pass();
    r.swap_all();
    ++r.st.n_passes;
    if (nc + ns == 0) break;
  }
  for (int k = 0; k < opt.smooth_sweeps; ++k) r.smooth_sweep();
  r.swap_all();
  r.st.seconds_improve = seconds_since(t0);
  return r.st;
}

}  // namespace aniquad::bg
