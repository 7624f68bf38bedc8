#include "mesher/smt/former.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "mesher/core/ops.hpp"

namespace aniquad::smt {
namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;

bool is_tri(const Mesh& m, FaceH f) {
  return f.is_valid() && m.is_triangle(f);
}

bool face_has(const Mesh& m, FaceH f, NodeH n) {
  if (!f.is_valid()) return false;
  const auto ns = m.face_nodes(f);
  return std::find(ns.begin(), ns.begin() + m.face_size(f), n) != ns.begin() + m.face_size(f);
}

struct Fan {
  std::array<NodeH, 34> node;  ///< node[0] the base's other end, node[k-1] the front neighbour
  std::array<double, 34> ang;  ///< metric angle from the base, increasing along the fan
  int k = 0;
};

// The triangle fan at one end o of base h = A→B, from the base to the adjacent segment
// (at B clockwise from B→A, at A counter-clockwise from A→B).
Fan fan_at(const Mesh& m, HalfedgeH h, bool at_b) {
  Fan f;
  const NodeH a = m.from_node(h), b = m.to_node(h);
  const NodeH o = at_b ? b : a, base = at_b ? a : b;
  auto add = [&](NodeH x) {
    if (f.k >= 34) return false;
    f.node[f.k] = x;
    f.ang[f.k] = at_b ? mangle(m, o, x, base) : mangle(m, o, base, x);
    ++f.k;
    return true;
  };
  f.node[0] = base;
  f.ang[0] = 0.0;
  f.k = 1;
  if (at_b) {
    HalfedgeH g = m.next(h);
    while (is_tri(m, m.face(Mesh::opposite(g))) && add(m.to_node(g))) g = m.next(Mesh::opposite(g));
    add(m.to_node(g));
  } else {
    HalfedgeH g = m.ccw_rotated(h);
    while (is_tri(m, m.face(g)) && add(m.to_node(g))) g = m.ccw_rotated(g);
    add(m.to_node(g));
  }
  return f;
}

double side_score(const Mesh& m, NodeH o, NodeH x, double ang, double wl) {
  return std::abs(ang - kHalfPi) + wl * std::abs(std::log(mlen(m, o, x)));
}

// Chooses (and if needed prepares) the side edge at one end of the base: the adjacent front
// segment when the frontal angle is below reuse_angle, else the fan edge closest to 90° and
// unit length, improved by one swap, divided when it ends on the front (even-front rule).
NodeH choose_side(Ctx& c, HalfedgeH h, bool at_b, int* split_budget) {
  Mesh& m = c.m;
  const NodeH o = at_b ? m.to_node(h) : m.from_node(h);
  Fan f = fan_at(m, h, at_b);
  const NodeH reuse = f.node[f.k - 1];
  if (f.k <= 2 || f.ang[f.k - 1] < c.opt->reuse_angle) return reuse;
  int best = -1;
  double bs = 1e300;
  // Fan edges ending on the front would pinch it: they score a penalty, so that an interior
  // end is preferred and divisions stay rare.
  for (int i = 1; i < f.k - 1; ++i) {
    const double s = side_score(m, o, f.node[i], f.ang[i], c.side_length_weight) +
                     (is_front_node(m, f.node[i]) ? 0.6 : 0.0);
    if (s < bs) bs = s, best = i;
  }
  // Every score non-finite (a zero-length fan edge: coincident nodes in the input): no side
  // edge here; the caller tries another base.
  if (best < 0) return {};
  NodeH x = f.node[best];
  if (std::abs(f.ang[best] - kHalfPi) > c.opt->side_swap_tol) {
    for (int i = 0; i + 1 < f.k; ++i) {
      if (!(f.ang[i] <= kHalfPi && kHalfPi < f.ang[i + 1])) continue;
      const HalfedgeH e = m.find_halfedge(f.node[i], f.node[i + 1]);
      if (!e.is_valid() || !can_swap(m, Mesh::edge(e))) break;
      const HalfedgeH across = face_has(m, m.face(e), o) ? Mesh::opposite(e) : e;
      const NodeH z = m.to_node(m.next(across));
      const double az = at_b ? mangle(m, o, z, f.node[0]) : mangle(m, o, f.node[0], z);
      if (side_score(m, o, z, az, c.side_length_weight) < bs) {
        do_swap(c, Mesh::edge(e));
        ++c.cnt.enhancement_swaps;
        x = z;
      }
      break;
    }
  }
  if (is_front_node(m, x)) {
    // Division (the even-front rule) only of an edge long enough to halve (metric length ≥
    // opt.min_divide_length); otherwise the adjacent segment when the corner allows it.
    const HalfedgeH e = m.find_halfedge(o, x);
    const bool long_enough = e.is_valid() && mlen(m, o, x) >= c.opt->min_divide_length;
    if (!long_enough && f.ang[f.k - 1] < std::numbers::pi) return reuse;
    if (*split_budget <= 0 || !long_enough || !can_split(m, Mesh::edge(e))) return {};
    --*split_budget;
    x = do_split(c, Mesh::edge(e));
  }
  return x;
}

// A quad node other than the base's may touch the front only through the base's neighbours,
// otherwise the merge would pinch the loop into two that may be odd.
bool pinch_ok(const Mesh& m, NodeH x, NodeH ok1, NodeH ok2) {
  return x == ok1 || x == ok2 || !is_front_node(m, x);
}

double quad_min_angle_pos(const Mesh& m, const std::array<NodeH, 4>& q) {
  double a = 10.0;
  for (int i = 0; i < 4; ++i) a = std::min(a, mangle(m, q[i], q[(i + 1) % 4], q[(i + 3) % 4]));
  return a;
}

// The base triangle merged with the neighbour across one of its other two edges.
FaceH pair_base(Ctx& c, HalfedgeH h, NodeH ok1, NodeH ok2) {
  Mesh& m = c.m;
  const NodeH a = m.from_node(h), b = m.to_node(h), x = m.to_node(m.next(h));
  std::array<std::array<NodeH, 4>, 2> cand;
  int n = 0;
  const HalfedgeH o1 = Mesh::opposite(m.next(h));  // x→b
  if (is_tri(m, m.face(o1))) cand[n++] = {a, b, m.to_node(m.next(o1)), x};
  const HalfedgeH o2 = Mesh::opposite(m.prev(h));  // a→x
  if (is_tri(m, m.face(o2))) cand[n++] = {a, b, x, m.to_node(m.next(o2))};
  int best = -1;
  double ba = -1.0;
  for (int i = 0; i < n; ++i) {
    const auto& q = cand[i];
    std::array<Vec2, 4> p{m.uv(q[0]), m.uv(q[1]), m.uv(q[2]), m.uv(q[3])};
    if (!is_convex(p.data(), 4)) continue;
    if (!pinch_ok(m, q[2], ok1, ok2) || !pinch_ok(m, q[3], ok1, ok2)) continue;
    const double an = quad_min_angle_pos(m, q);
    if (an > ba) ba = an, best = i;
  }
  if (best < 0 || !can_merge(c, cand[best], 2)) return {};
  return do_merge(c, cand[best]);
}

}  // namespace

int close_six(Ctx& c, HalfedgeH h, FaceH* first) {
  Mesh& m = c.m;
  std::array<NodeH, 6> v;
  HalfedgeH g = h;
  for (int i = 0; i < 6; ++i, g = next_segment(m, g)) v[i] = m.from_node(g);
  int best = -1;
  double ba = -1.0;
  for (int i = 0; i < 3; ++i) {
    const std::array<NodeH, 4> q1{v[i], v[i + 1], v[i + 2], v[(i + 3) % 6]};
    const std::array<NodeH, 4> q2{v[(i + 3) % 6], v[(i + 4) % 6], v[(i + 5) % 6], v[i]};
    std::array<Vec2, 4> p1, p2;
    for (int k = 0; k < 4; ++k) p1[k] = m.uv(q1[k]), p2[k] = m.uv(q2[k]);
    if (!is_convex(p1.data(), 4) || !is_convex(p2.data(), 4)) continue;
    const double an = std::min(quad_min_angle_pos(m, q1), quad_min_angle_pos(m, q2));
    if (an > ba) ba = an, best = i;
  }
  if (best < 0) return 0;
  const int i = best;
  int ns = 0;
  if (!recover(c, v[i], v[(i + 3) % 6], {NodeH(), NodeH(), NodeH(), NodeH()}, &ns).is_valid()) return 0;
  if (ns > 0) ++c.cnt.recoveries;
  const std::array<NodeH, 4> q1{v[i], v[i + 1], v[i + 2], v[(i + 3) % 6]};
  const std::array<NodeH, 4> q2{v[(i + 3) % 6], v[(i + 4) % 6], v[(i + 5) % 6], v[i]};
  int made = 0;
  if (can_merge(c, q1, c.opt->max_enclosed_triangles)) *first = do_merge(c, q1), ++made;
  if (made && can_merge(c, q2, c.opt->max_enclosed_triangles)) {
    do_merge(c, q2);
    ++made;
    ++c.cnt.quads_closing;  // the caller counts the first
  }
  return made;
}

FaceH form_quad(Ctx& c, HalfedgeH h, FormKind* kind, int* split_budget) {
  Mesh& m = c.m;
  *kind = FormKind::None;
  const int len = loop_length(m, h, 8);
  if (len == 4) {  // closing rule: the loop itself is the quad
    const HalfedgeH h1 = next_segment(m, h), h2 = next_segment(m, h1);
    const std::array<NodeH, 4> q{m.from_node(h), m.to_node(h), m.to_node(h1), m.to_node(h2)};
    if (can_merge(c, q, c.opt->max_enclosed_triangles)) {
      *kind = FormKind::Closing;
      return do_merge(c, q);
    }
  } else if (len == 6) {
    FaceH f;
    if (close_six(c, h, &f) > 0) {
      *kind = FormKind::Closing;
      return f;
    }
  }
  const NodeH a = m.from_node(h), b = m.to_node(h);
  const NodeH ok1 = m.to_node(next_segment(m, h)), ok2 = m.from_node(prev_segment(m, h));
  const NodeH cn = choose_side(c, h, true, split_budget);
  const NodeH dn = cn.is_valid() ? choose_side(c, h, false, split_budget) : NodeH();
  if (cn.is_valid() && dn.is_valid() && cn != dn && cn != a && dn != b) {
    const std::array<NodeH, 4> q{a, b, cn, dn};
    std::array<Vec2, 4> p{m.uv(a), m.uv(b), m.uv(cn), m.uv(dn)};
    if (is_convex(p.data(), 4) && pinch_ok(m, cn, ok1, ok2) && pinch_ok(m, dn, ok1, ok2)) {
      int ns = 0;
      const HalfedgeH top = recover(c, cn, dn, {a, dn, b, cn}, &ns);
      if (top.is_valid()) {
        if (ns > 0) ++c.cnt.recoveries;
        if (can_merge(c, q, c.opt->max_enclosed_triangles)) {
          *kind = FormKind::Front;
          return do_merge(c, q);
        }
      }
    }
  }
  if (!is_segment(m, h)) return {};
  const FaceH f = pair_base(c, h, ok1, ok2);
  if (f.is_valid()) *kind = FormKind::Pairing;
  return f;
}

namespace {

// The segment ending at n when the front passes n exactly once, else invalid.
HalfedgeH single_in_segment(const Mesh& m, NodeH n) {
  HalfedgeH in;
  int n_in = 0;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH g = h0;
  do {
    if (is_segment(m, Mesh::opposite(g))) in = Mesh::opposite(g), ++n_in;
    g = m.ccw_rotated(g);
  } while (g != h0);
  return n_in == 1 ? in : HalfedgeH();
}

// The transition of a seam whose segments differ much in length (after Blacker's and Owen
// et al.'s transition seams): the long segment s = a→b is cut at its midpoint G, and the quad
// R right of s, now a pentagon, becomes a quad keeping the seam's corner (a when corner_from,
// else b) and a triangle at the far end, which returns to the unconverted side (the front
// steps back round it: two segments more, the loops stay even); the triangle left of s becomes
// two. The seam then joins the short segment with the corner's half of s. Returns G, or
// invalid when R is not a quad or a new face would not be strictly convex (nothing changed).
NodeH transition_split(Ctx& c, HalfedgeH s, bool corner_from, std::vector<NodeH>& touched) {
  Mesh& m = c.m;
  const HalfedgeH r = Mesh::opposite(s);
  const FaceH R = m.face(r), T = m.face(s);
  if (!R.is_valid() || !m.is_quad(R) || !is_tri(m, T)) return {};
  // R counter-clockwise from r = b→a: A = b, B = a, C, D; the pentagon A, G, B, C, D; T = (a, b, t).
  const NodeH A = m.from_node(r), B = m.to_node(r), C = m.to_node(m.next(r)),
              D = m.to_node(m.next(m.next(r)));
  const NodeH t = m.to_node(m.next(s));
  const Vec2 g = 0.5 * (m.uv(A) + m.uv(B));
  std::array<Vec2, 4> q{g, m.uv(B), m.uv(C), m.uv(D)};  // corner a = B: quad (G, B, C, D), triangle (A, G, D)
  std::array<Vec2, 3> tr{m.uv(A), g, m.uv(D)};
  if (!corner_from)
    q = {m.uv(A), g, m.uv(C), m.uv(D)}, tr = {g, m.uv(B), m.uv(C)};  // (A, G, C, D), (G, B, C)
  const std::array<Vec2, 3> t1{m.uv(B), g, m.uv(t)}, t2{g, m.uv(A), m.uv(t)};
  if (!is_convex(q.data(), 4) || !is_convex(tr.data(), 3) || !is_convex(t1.data(), 3) ||
      !is_convex(t2.data(), 3))
    return {};
  const std::array<NodeH, 2> par{A, B};
  const std::array<double, 2> w{0.5, 0.5};
  const NodeH G = new_node(c, g, par.data(), w.data(), 2);
  if (corner_from) {
    c.new_faces = {{G, B, C, D}, {A, G, D}, {B, G, t}, {G, A, t}};
    touched.insert(touched.end(), {A, D, G});  // their segments are new
  } else {
    c.new_faces = {{A, G, C, D}, {G, B, C}, {B, G, t}, {G, A, t}};
    touched.insert(touched.end(), {B, C, G});
  }
  const std::array<FaceH, 2> old{R, T};
  m.replace_faces(old, c.new_faces);
  validate_if_paranoid(m, "transition seam");
  return G;
}

// How a collapse merges a and b (seams, front divisions): a fixed node survives where it is,
// else a at the midpoint; *keep_b when b survives. False when both are fixed.
bool merge_plan(const Mesh& m, NodeH a, NodeH b, bool* keep_b, Vec2* p) {
  const bool fa = is_fixed(m, a), fb = is_fixed(m, b);
  if (fa && fb) return false;
  *keep_b = fb;
  *p = fa ? m.uv(a) : fb ? m.uv(b) : Vec2(0.5 * (m.uv(a) + m.uv(b)));
  return true;
}

}  // namespace

NodeH seam_at(Ctx& c, NodeH n, std::vector<NodeH>& touched) {
  Mesh& m = c.m;
  const HalfedgeH in = single_in_segment(m, n);  // the front must pass n exactly once
  if (!in.is_valid()) return {};
  const HalfedgeH out = next_segment(m, in);
  NodeH x = m.from_node(in), y = m.to_node(out);
  if (x == y || frontal_angle_end(m, in) > c.opt->seam_angle) return {};
  const double lx = mlen(m, x, n), ly = mlen(m, n, y);
  const double ratio = std::max(lx, ly) / std::min(lx, ly);
  if (!(ratio <= c.opt->seam_length_ratio)) {
    // A transition first, up to twice the ratio (where the half is again within it).
    if (!c.opt->transition_seams || !(ratio <= 2.0 * c.opt->seam_length_ratio)) return {};
    const bool long_out = ly > lx;
    const NodeH g = transition_split(c, long_out ? out : in, long_out, touched);
    if (!g.is_valid()) return {};
    ++c.cnt.transition_seams;
    (long_out ? y : x) = g;
  }
  bool keep_x = false;
  Vec2 p;
  if (!merge_plan(m, y, x, &keep_x, &p)) return {};
  int ns = 0;
  const HalfedgeH e = recover(c, y, x, {x, n, n, y}, &ns);
  if (!e.is_valid()) return {};
  const FaceH t = m.face(e);  // y→x: the corner triangle (x, n, y) on its left
  if (!is_tri(m, t) || m.to_node(m.next(e)) != n) return {};
  const HalfedgeH hc = keep_x ? Mesh::opposite(e) : e;  // from = survivor
  if (!can_collapse(m, hc, p)) return {};
  const NodeH s = do_collapse(c, hc, p);
  ++c.cnt.seams;
  touched.push_back(s);
  return s;
}

namespace {

// Smallest metric corner sines of the quads and of all faces around a and b but f1, f2, with
// both at p (a's metric at the merged corner).
std::pair<double, double> merged_min_sine(const Mesh& m, NodeH a, NodeH b, FaceH f1, FaceH f2,
                                          const Vec2& p) {
  double sq = 1.0, sa = 1.0;
  for (const NodeH o : {a, b}) {
    const HalfedgeH h0 = m.halfedge(o);
    HalfedgeH g = h0;
    do {
      const FaceH f = m.face(g);
      if (f.is_valid() && f != f1 && f != f2) {
        const auto ns = m.face_nodes(f);
        const int k = m.face_size(f);
        std::array<Vec2, 4> x;
        std::array<const Mat2*, 4> M;
        for (int i = 0; i < k; ++i) {
          const bool merged = ns[i] == a || ns[i] == b;
          x[i] = merged ? p : m.uv(ns[i]);
          M[i] = merged ? &m.metric(a) : &m.metric(ns[i]);
        }
        for (int i = 0; i < k; ++i) {
          const double si = metric_corner_sine(*M[i], x[(i + 1) % k] - x[i], x[(i + k - 1) % k] - x[i]);
          sa = std::min(sa, si);
          if (k == 4) sq = std::min(sq, si);
        }
      }
      g = m.ccw_rotated(g);
    } while (g != h0);
  }
  return {sq, sa};
}

// Segments from the segment out (starting at out's from node) to the first segment leaving o,
// and the loop's length; *k = −1 when o is not on out's loop.
void loop_position(const Mesh& m, HalfedgeH out, NodeH o, int* k, int* len) {
  *k = -1;
  int i = 0;
  HalfedgeH g = out;
  do {
    if (*k < 0 && m.from_node(g) == o) *k = i;
    ++i;
    g = next_segment(m, g);
  } while (g != out && i < (1 << 26));
  *len = i;
}

}  // namespace

NodeH split_front_at(Ctx& c, NodeH n) {
  Mesh& m = c.m;
  const HalfedgeH in = single_in_segment(m, n);
  if (!in.is_valid()) return {};
  const HalfedgeH out = next_segment(m, in);
  const double sn = 0.5 * (mlen(m, m.from_node(in), n) + mlen(m, n, m.to_node(out)));
  // The shortest interior edge (triangles on both sides) from n to a front node o passed once,
  // relative to the mean of n's and o's segments.
  HalfedgeH best;
  double br = c.opt->split_ratio;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH g = h0;
  do {
    const NodeH o = m.to_node(g);
    if (is_tri(m, m.face(g)) && is_tri(m, m.face(Mesh::opposite(g))) && is_front_node(m, o)) {
      const HalfedgeH oin = single_in_segment(m, o);
      if (oin.is_valid()) {
        const double so = 0.5 * (mlen(m, m.from_node(oin), o) + mlen(m, o, m.to_node(next_segment(m, oin))));
        const double r = mlen(m, n, o) / std::min(1.0, 0.5 * (sn + so));
        if (r < br) br = r, best = g;
      }
    }
    g = m.ccw_rotated(g);
  } while (g != h0);
  if (!best.is_valid()) return {};
  const NodeH o = m.to_node(best);
  // Parity: on the same loop, the two loops after the division have k and len − k segments.
  int k = 0, len = 0;
  loop_position(m, out, o, &k, &len);
  if (k >= 0 && (k % 2 != 0 || k < 4 || len - k < 4)) return {};
  bool keep_o = false;
  Vec2 p;
  if (!merge_plan(m, n, o, &keep_o, &p)) return {};
  const HalfedgeH hc = keep_o ? Mesh::opposite(best) : best;  // from = survivor
  // No quad around the merged node below split_min_sine, and no face's worst corner worse than
  // before (the narrow region's triangles are slender already: the floor is for the quads).
  const FaceH t1 = m.face(hc), t2 = m.face(Mesh::opposite(hc));
  const auto [quads_after, all_after] = merged_min_sine(m, m.from_node(hc), m.to_node(hc), t1, t2, p);
  const double all_before = std::min(merged_min_sine(m, n, n, t1, t2, m.uv(n)).second,
                                     merged_min_sine(m, o, o, t1, t2, m.uv(o)).second);
  if (quads_after < c.opt->split_min_sine || all_after < all_before || !can_collapse(m, hc, p)) return {};
  const NodeH s = do_collapse(c, hc, p);
  ++c.cnt.front_splits;
  return s;
}

void enhance_around(Ctx& c, FaceH quad) {
  Mesh& m = c.m;
  const auto qn = m.face_nodes(quad);
  for (int i = 0; i < 4; ++i) {
    // Node deletions first: valence-3 triangle nodes next to the quad (Fig. 9c).
    const HalfedgeH h0 = m.halfedge(qn[i]);
    HalfedgeH g = h0;
    std::array<NodeH, 24> nb;
    int k = 0;
    do {
      if (k < 24) nb[k++] = m.to_node(g);
      g = m.ccw_rotated(g);
    } while (g != h0);
    for (int j = 0; j < k; ++j)
      if (!m.is_deleted(nb[j]) && can_delete_node3(m, nb[j])) do_delete_node3(c, nb[j]);
  }
  // Swaps of triangles with a very big angle (Fig. 9b): collect first, then mutate.
  std::array<std::array<NodeH, 2>, 32> cand;
  int nc = 0;
  for (int i = 0; i < 4; ++i) {
    const HalfedgeH h0 = m.halfedge(qn[i]);
    HalfedgeH g = h0;
    do {
      const FaceH f = m.face(g);
      if (is_tri(m, f)) {
        const auto ns = m.face_nodes(f);
        for (int k = 0; k < 3; ++k)
          if (nc < 32 && mangle_exceeds(m, ns[k], ns[(k + 1) % 3], ns[(k + 2) % 3], c.opt->max_tri_angle))
            cand[nc++] = {ns[(k + 1) % 3], ns[(k + 2) % 3]};
      }
      g = m.ccw_rotated(g);
    } while (g != h0);
  }
  for (int i = 0; i < nc; ++i) {
    const HalfedgeH e = m.find_halfedge(cand[i][0], cand[i][1]);
    if (!e.is_valid() || !can_swap(m, Mesh::edge(e))) continue;
    const double before = std::min(min_angle(m, m.face(e)), min_angle(m, m.face(Mesh::opposite(e))));
    const EdgeH ne = do_swap(c, Mesh::edge(e));
    const HalfedgeH nh = Mesh::halfedge(ne, 0);
    const double after = std::min(min_angle(m, m.face(nh)), min_angle(m, m.face(Mesh::opposite(nh))));
    if (after <= before)
      do_swap(c, ne);  // no gain: undo (the swap is its own inverse)
    else
      ++c.cnt.enhancement_swaps;
  }
}

}  // namespace aniquad::smt
