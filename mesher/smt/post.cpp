// post_process: the global post-processing of §3.6 — topological clean-up, then smoothing in
// metric space that never inverts an element.
#include <algorithm>
#include <chrono>

#include "mesher/core/ops.hpp"
#include "mesher/core/stopwatch.hpp"
#include "mesher/smt/local_ops.hpp"
#include "mesher/smt/optimize.hpp"
#include "mesher/smt/smoothing.hpp"
#include "mesher/smt/smt.hpp"
#include "mesher/smt/untangle.hpp"
#include "mesher/smt/valence.hpp"

namespace aniquad {
namespace {

using smt::Ctx;

bool all_quads_around(const Mesh& m, NodeH n, int* valence) {
  int k = 0;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    if (!m.is_quad(m.face(h))) return false;
    ++k;
    h = m.ccw_rotated(h);
  } while (h != h0 && k < 64);
  *valence = k;
  return true;
}

//   a                a
//  / \              / \.
// x   n   y  ==>   x   y     a doublet: the interior node n of valence 2 and its two quads
//  \ /  /           \ / .    become one quad (a, x, b, y). Inverse: none elementary.
//   b                b
bool remove_doublet(Ctx& c, NodeH n) {
  Mesh& m = c.m;
  int val = 0;
  if (smt::is_fixed(m, n) || !all_quads_around(m, n, &val) || val != 2) return false;
  const HalfedgeH h0 = m.halfedge(n), h1 = m.ccw_rotated(h0);
  const FaceH q1 = m.face(h0), q2 = m.face(h1);
  const auto n1 = m.face_nodes(q1);  // starts anywhere: rotate to n
  int i = 0;
  while (n1[i] != n) ++i;
  const NodeH a = n1[(i + 1) % 4], x = n1[(i + 2) % 4], b = n1[(i + 3) % 4];
  const auto n2 = m.face_nodes(q2);
  int j = 0;
  while (n2[j] != n) ++j;
  if (n2[(j + 1) % 4] != b || n2[(j + 3) % 4] != a) return false;
  const NodeH y = n2[(j + 2) % 4];
  const std::array<Vec2, 4> p{m.uv(a), m.uv(x), m.uv(b), m.uv(y)};
  if (x == y || !is_convex(p.data(), 4)) return false;
  // Merging two of a pole's quads (a or b the pole) would leave it fewer than pole_fan.hpp gave.
  if (m.is_pole(a) || m.is_pole(b)) return false;
  const std::array<FaceH, 2> old{q1, q2};
  c.new_faces.assign(1, {a, x, b, y});
  m.replace_faces(old, c.new_faces);
  validate_if_paranoid(m, "post doublet removal");
  return true;
}

// A quad (p, r, s, t) with p and s interior of valence 3 (all quads): p and s merge at the
// quad's centre, the quad disappears (the "diamond" / 3-3 pattern).
bool collapse_diamond(Ctx& c, FaceH q) {
  Mesh& m = c.m;
  const auto ns = m.face_nodes(q);
  for (int i = 0; i < 2; ++i) {
    const NodeH p = ns[i], s = ns[i + 2];
    int vp = 0, vs = 0;
    if (smt::is_fixed(m, p) || smt::is_fixed(m, s)) continue;
    if (m.is_pole(ns[(i + 1) % 4]) || m.is_pole(ns[(i + 3) % 4])) continue;  // a pole's quad stays
    if (!all_quads_around(m, p, &vp) || !all_quads_around(m, s, &vs) || vp != 3 || vs != 3) continue;
    std::vector<FaceH> region;
    for (NodeH n : {p, s}) {
      const HalfedgeH h0 = m.halfedge(n);
      HalfedgeH h = h0;
      do {
        if (std::find(region.begin(), region.end(), m.face(h)) == region.end()) region.push_back(m.face(h));
        h = m.ccw_rotated(h);
      } while (h != h0);
    }
    if (region.size() != 5) continue;  // another face holds both p and s
    const Vec2 mid = 0.5 * (m.uv(p) + m.uv(s));
    c.new_faces.clear();
    bool ok = true;
    for (FaceH f : region) {
      if (f == q) continue;
      const auto fn = m.face_nodes(f);
      std::vector<NodeH> v(fn.begin(), fn.end());
      std::array<Vec2, 4> pos;
      for (int k = 0; k < 4; ++k) {
        if (v[k] == s) v[k] = p;
        pos[k] = v[k] == p ? mid : m.uv(v[k]);
      }
      ok = ok && is_convex(pos.data(), 4);
      c.new_faces.push_back(std::move(v));
    }
    if (!ok) continue;
    m.replace_faces(region, c.new_faces);
    validate_if_paranoid(m, "post diamond collapse");
    smt::move_node(c, p, mid);
    return true;
  }
  return false;
}

// Global smoothing passes in node order (§3.6), never inverting an element. A node is
// revisited only while its star changes: after the first pass, only nodes that moved by more
// than opt.settle_length (metric length) and their neighbours are visited again.
void smooth_passes(Ctx& c, const PostOptions& opt, int passes, PostResult& res) {
  Mesh& mesh = c.m;
  std::vector<char> active(static_cast<std::size_t>(mesh.n_nodes_allocated()), 1);
  for (int pass = 0; pass < passes; ++pass) {
    for (int i = 0; i < mesh.n_nodes_allocated(); ++i) {
      const NodeH n(i);
      if (!active[i]) continue;
      active[i] = 0;
      if (mesh.is_deleted(n) || mesh.is_isolated(n) || smt::is_fixed(mesh, n)) continue;
      const Vec2 p0 = mesh.uv(n);
      bool moved = false;
      if (opt.optimize) {
        const smt::OptimizeOptions oo{opt.w_len, opt.sine_floor};
        moved = smt::optimize_node(c, n, oo);
      } else {
        const Vec2 p = smt::area_target(mesh, n);
        c.star.gather(mesh, n);
        moved = p.allFinite() && c.star.valid_with(p);
        if (moved) smt::move_node(c, n, p);
      }
      if (!moved) {
        ++res.rejected_moves;
        continue;
      }
      ++res.moves;
      if (metric::length(mesh.uv(n) - p0, mesh.metric(n)) <= opt.settle_length) continue;
      active[i] = 1;
      const HalfedgeH h0 = mesh.halfedge(n);
      HalfedgeH h = h0;
      do {
        active[mesh.to_node(h).idx] = 1;
        h = mesh.ccw_rotated(h);
      } while (h != h0);
    }
  }
}

}  // namespace

PostResult post_process(Mesh& mesh, const PostOptions& opt, const PatchMetric* metric) {
  const auto t0 = std::chrono::steady_clock::now();
  PostResult res;
  SmtCounts cnt;
  Ctx c{mesh, nullptr, metric, cnt, {}, {}, {}, 0.5, {}};
  if (opt.remove_doublets) {
    // Removing a doublet can make a neighbour one: sweep until none is left.
    for (bool again = true; again;) {
      again = false;
      for (int i = 0; i < mesh.n_nodes_allocated(); ++i)
        if (!mesh.is_deleted(NodeH(i)) && !mesh.is_isolated(NodeH(i)) && remove_doublet(c, NodeH(i)))
          ++res.doublets, again = true;
    }
  }
  if (opt.collapse_diamonds) {
    const int nf = mesh.n_faces_allocated();  // faces created by a collapse are not revisited
    for (int i = 0; i < nf; ++i)
      if (!mesh.is_deleted(FaceH(i)) && mesh.is_quad(FaceH(i)) && collapse_diamond(c, FaceH(i)))
        ++res.diamonds;
  }
  if (opt.rotate_edges) res.rotations = smt::rotate_edges(c, smt::RotateOptions{4, opt.rotate_min_sine});
  smooth_passes(c, opt, opt.smoothing_passes, res);
  if (opt.untangle) {
    // Repair, polish the lengths and angles the repair disturbed (guarded: the worst star
    // stays above min(its value, sine_floor)), repair what the polish lowered.
    const smt::UntangleOptions uo{opt.untangle_target, opt.untangle_rounds};
    const smt::UntangleResult r1 = smt::untangle(c, uo);
    smooth_passes(c, opt, opt.polish_passes, res);
    const smt::UntangleResult r2 = smt::untangle(c, uo);
    res.untangle_moves = r1.moves + r2.moves;
    res.min_sine_before_untangle = r1.min_before;
    res.min_sine_after_untangle = r2.min_after;
  }
  res.seconds = seconds_since(t0);
  return res;
}

}  // namespace aniquad
