#include "mesher/background/tri_store.hpp"

#include <cassert>

namespace aniquad::bg {

int TriStore::add_vertex(const Vec2& uv, const Mat2& m, const Vec3& xyz, const Classification& c, bool is_fixed) {
  p.push_back(uv);
  M.push_back(m);
  x.push_back(xyz);
  cls.push_back(c);
  fixed.push_back(is_fixed ? 1 : 0);
  vdead.push_back(0);
  vtri.push_back(-1);
  vmark.push_back(0);
  return static_cast<int>(p.size()) - 1;
}

int TriStore::new_tri(int a, int b, int c) {
  int t;
  if (!free_tris.empty()) {
    t = free_tris.back();
    free_tris.pop_back();
  } else {
    t = static_cast<int>(tv.size());
    tv.emplace_back();
    tn.emplace_back();
    tdead.push_back(0);
    stamp.push_back(0);
  }
  tv[t] = {a, b, c};
  tn[t] = {-1, -1, -1};
  tdead[t] = 0;
  stamp[t] = pass;
  ++n_live_tris;
  return t;
}

void TriStore::kill_tri(int t) {
  tdead[t] = 1;
  free_tris.push_back(t);
  --n_live_tris;
}

bool TriStore::ball(int v) {
  ball_buf.clear();
  const int t0 = vtri[v];
  int t = t0;
  int i = local(t, v);
  assert(i >= 0);
  // CCW around v: from (v,a,b) across the edge v–b, the one opposite a = tv[nx(i)].
  for (;;) {
    ball_buf.push_back(3 * t + i);
    const int h = tn[t][nx3(i)];
    if (h < 0) break;
    t = h / 3;
    i = local(t, v);
    if (t == t0) return true;
  }
  // Open ball: go clockwise from t0 to the first triangle, then collect CCW from there.
  t = t0;
  i = local(t, v);
  for (;;) {
    const int h = tn[t][pv3(i)];
    if (h < 0) break;
    t = h / 3;
    i = local(t, v);
  }
  ball_buf.clear();
  for (;;) {
    ball_buf.push_back(3 * t + i);
    const int h = tn[t][nx3(i)];
    if (h < 0) break;
    t = h / 3;
    i = local(t, v);
  }
  return false;
}

int TriStore::find_edge(int a, int b) {
  ball(a);
  for (int e : ball_buf) {
    const int t = e / 3, i = e % 3;
    if (tv[t][nx3(i)] == b) return 3 * t + pv3(i);
  }
  return -1;
}

void TriStore::split(int t, int i, int m) {
  const int a = tv[t][i], b = tv[t][nx3(i)], c = tv[t][pv3(i)];
  const int h2 = tn[t][i];
  assert(h2 >= 0);
  const int t2 = h2 / 3, j = h2 % 3;
  const int d = tv[t2][j];
  const int o_ca = tn[t][nx3(i)], o_ab = tn[t][pv3(i)];
  const int o_bd = tn[t2][nx3(j)], o_dc = tn[t2][pv3(j)];
  //        a                 a
  //      / t \             / | \   (split)
  //     b-----c   ==>     b--m--c      t=(a,b,m) t3=(a,m,c) t2=(d,c,m) t4=(d,m,b)
  //      \ t2/             \ | /
  //        d                 d
  const int t3 = new_tri(a, m, c);
  const int t4 = new_tri(d, m, b);
  tv[t] = {a, b, m};
  tv[t2] = {d, c, m};
  stamp[t] = stamp[t2] = pass;
  link(3 * t + 0, 3 * t4 + 0);
  link(3 * t + 1, 3 * t3 + 2);
  link(3 * t + 2, o_ab);
  link(3 * t3 + 0, 3 * t2 + 0);
  link(3 * t3 + 1, o_ca);
  link(3 * t2 + 1, 3 * t4 + 2);
  link(3 * t2 + 2, o_dc);
  link(3 * t4 + 1, o_bd);
  vtri[a] = t;
  vtri[b] = t;
  vtri[m] = t;
  vtri[c] = t3;
  vtri[d] = t2;
}

bool TriStore::can_swap(int t, int i) const {
  const int h2 = tn[t][i];
  if (h2 < 0) return false;
  const int a = tv[t][i], b = tv[t][nx3(i)], c = tv[t][pv3(i)];
  const int d = tv[h2 / 3][h2 % 3];
  // The new triangles (a,b,d) and (d,c,a) must both be positive (strictly convex quad).
  const double ref = 1e-14 * ((p[b] - p[a]).squaredNorm() + (p[c] - p[a]).squaredNorm() + (p[d] - p[a]).squaredNorm());
  return orient(p[a], p[b], p[d]) > ref && orient(p[d], p[c], p[a]) > ref;
}

void TriStore::swap(int t, int i) {
  const int h2 = tn[t][i];
  const int t2 = h2 / 3, j = h2 % 3;
  const int a = tv[t][i], b = tv[t][nx3(i)], c = tv[t][pv3(i)];
  const int d = tv[t2][j];
  const int o_ca = tn[t][nx3(i)], o_ab = tn[t][pv3(i)];
  const int o_bd = tn[t2][nx3(j)], o_dc = tn[t2][pv3(j)];
  //      a               a
  //    / t \            /|\   (swap)
  //   b-----c   ==>    b | c     t=(a,b,d) t2=(d,c,a); new edge a–d is edge 1 of t
  //    \ t2/            \|/
  //      d               d
  tv[t] = {a, b, d};
  tv[t2] = {d, c, a};
  stamp[t] = stamp[t2] = pass;
  link(3 * t + 0, o_bd);
  link(3 * t + 1, 3 * t2 + 1);
  link(3 * t + 2, o_ab);
  link(3 * t2 + 0, o_ca);
  link(3 * t2 + 2, o_dc);
  vtri[a] = vtri[b] = vtri[d] = t;
  vtri[c] = t2;
}

bool TriStore::collapse(int t, int i, int rm, double lmax) {
  if (fixed[rm] || tn[t][i] < 0) return false;
  const int u = tv[t][nx3(i)], w = tv[t][pv3(i)];
  assert(rm == u || rm == w);
  const int kp = rm == u ? w : u;
  // t1 holds kp→rm CCW (edge e1), t2 holds rm→kp (edge e2).
  int t1 = t, e1 = i;
  if (kp != u) {
    t1 = tn[t][i] / 3;
    e1 = tn[t][i] % 3;
  }
  const int t2 = tn[t1][e1] / 3, e2 = tn[t1][e1] % 3;
  const int c = tv[t1][e1], d = tv[t2][e2];
  if (!ball(rm)) return false;
  ring_buf.assign(ball_buf.begin(), ball_buf.end());
  // Geometry: every surviving triangle of the ball stays positive with rm moved onto kp, and
  // no new edge kp–r gets longer than lmax.
  const Vec2& pk = p[kp];
  for (int e : ring_buf) {
    const int T = e / 3, li = e % 3;
    if (T == t1 || T == t2) continue;
    const int r1 = tv[T][nx3(li)], r2 = tv[T][pv3(li)];
    const double ref = 1e-14 * ((p[r1] - pk).squaredNorm() + (p[r2] - pk).squaredNorm());
    if (orient(pk, p[r1], p[r2]) <= ref) return false;
    if (r1 != c && r1 != d && mlen(pk, p[r1], M[kp], M[r1]) > lmax) return false;
  }
  // Link condition: the rings of rm and kp share exactly c and d.
  ++mark_counter;
  ball(kp);
  for (int e : ball_buf) {
    const int T = e / 3, li = e % 3;
    vmark[tv[T][nx3(li)]] = mark_counter;
    vmark[tv[T][pv3(li)]] = mark_counter;
  }
  for (int e : ring_buf) {
    const int r1 = tv[e / 3][nx3(e % 3)];
    if (r1 != kp && r1 != c && r1 != d && vmark[r1] == mark_counter) return false;
  }
  const int X1 = tn[t1][nx3(e1)], Y1 = tn[t1][pv3(e1)];
  const int X2 = tn[t2][pv3(e2)], Y2 = tn[t2][nx3(e2)];
  for (int e : ring_buf) {
    const int T = e / 3;
    if (T == t1 || T == t2) continue;
    tv[T][e % 3] = kp;
    stamp[T] = pass;
  }
  link(X1, Y1);
  link(X2, Y2);
  kill_tri(t1);
  kill_tri(t2);
  vdead[rm] = 1;
  for (int e : ring_buf) {
    const int T = e / 3;
    if (T == t1 || T == t2) continue;
    for (int v : tv[T]) vtri[v] = T;
  }
  return true;
}

}  // namespace aniquad::bg
