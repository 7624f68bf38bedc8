#include "mesher/background/tri_store.hpp"

#include <cassert>
#include <numeric>
#include <tuple>

namespace aniquad::bg {

int TriStore::add_vertex(const Vec2& uv, const Mat2& m, const Vec3& xyz, const Classification& c,
                         bool is_fixed) {
  p.push_back(uv);
  M.push_back(m);
  x.push_back(xyz);
  cls.push_back(c);
  fixed.push_back(is_fixed ? 1 : 0);
  vdead.push_back(0);
  vtri.push_back(-1);
  vmark.push_back(0);
  if (!pole.empty()) pole.push_back(-1);
  return static_cast<int>(p.size()) - 1;
}

void TriStore::set_pole(int v, int free) {
  assert(free == 0 || free == 1);
  if (pole.empty()) pole.assign(p.size(), -1);
  pole[static_cast<std::size_t>(v)] = static_cast<std::int8_t>(free);
}

double TriStore::pole_quality(int a, int b, int c) const {
  // Rotate so that a is the pole (one pole per degenerate curve, never two in a triangle).
  if (pole[b] >= 0) std::tie(a, b, c) = std::make_tuple(b, c, a);
  if (pole[c] >= 0) std::tie(a, b, c) = std::make_tuple(c, a, b);
  const Mat2 Ma = 0.5 * (M[b] + M[c]);
  // Both shapes must be good: the one on the surface (pole seen from the opposite edge) and
  // the one in (u,v), so that no operation makes a (u,v) sliver near the pole either (mquality
  // counts a (u,v) sliver as inverted).
  return std::min(mquality(seen_from(a, 0.5 * (p[b] + p[c])), p[b], p[c], Ma, M[b], M[c]),
                  mquality(p[a], p[b], p[c], Ma, M[b], M[c]));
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
  mark(t);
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
  mark(t), mark(t2);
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
  const double ref =
      1e-14 * ((p[b] - p[a]).squaredNorm() + (p[c] - p[a]).squaredNorm() + (p[d] - p[a]).squaredNorm());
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
  mark(t), mark(t2);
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
    if (!pole.empty() && !(tri_quality(kp, r1, r2) > 0.0)) return false;  // folded at a pole
    if (r1 != c && r1 != d && len(kp, r1) > lmax) return false;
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
    mark(T);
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

namespace {
/// Interleaves the low 16 bits of x and y.
std::uint32_t morton(std::uint32_t x, std::uint32_t y) {
  auto spread = [](std::uint32_t v) {
    v &= 0xFFFF;
    v = (v | (v << 8)) & 0x00FF00FF;
    v = (v | (v << 4)) & 0x0F0F0F0F;
    v = (v | (v << 2)) & 0x33333333;
    v = (v | (v << 1)) & 0x55555555;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

/// Sorts keys (code << 32 | id), pushed in increasing id order, by code: a stable LSD radix
/// sort on the upper 32 bits (3 digits of 11 bits), which gives std::sort's order (ties on
/// the id) in O(N) with sequential memory traffic.
void sort_keys(std::vector<std::uint64_t>& keys) {
  std::vector<std::uint64_t> tmp(keys.size());
  constexpr int kBits = 11;
  constexpr std::uint64_t kMask = (1U << kBits) - 1;
  for (int shift = 32; shift < 64; shift += kBits) {
    std::vector<std::size_t> count(kMask + 2, 0);
    for (std::uint64_t k : keys) ++count[((k >> shift) & kMask) + 1];
    for (std::size_t d = 1; d < count.size(); ++d) count[d] += count[d - 1];
    for (std::uint64_t k : keys) tmp[count[(k >> shift) & kMask]++] = k;
    keys.swap(tmp);
  }
}

template <class T>
void permute(std::vector<T>& v, const std::vector<int>& new2old) {
  std::vector<T> out;
  out.reserve(new2old.size());
  for (int o : new2old) out.push_back(v[static_cast<std::size_t>(o)]);
  v.swap(out);
}
}  // namespace

void TriStore::renumber() {
  const int nv = static_cast<int>(p.size()), nt = static_cast<int>(tv.size());
  Vec2 lo = Vec2::Constant(1e300), hi = Vec2::Constant(-1e300);
  for (int v = 0; v < nv; ++v)
    if (!vdead[v]) {
      lo = lo.cwiseMin(p[v]);
      hi = hi.cwiseMax(p[v]);
    }
  const Vec2 ext = (hi - lo).cwiseMax(Vec2::Constant(1e-300));
  auto code = [&](const Vec2& q) {
    const Vec2 r = (q - lo).cwiseQuotient(ext) * 65535.0;
    return morton(static_cast<std::uint32_t>(std::clamp(r.x(), 0.0, 65535.0)),
                  static_cast<std::uint32_t>(std::clamp(r.y(), 0.0, 65535.0)));
  };
  std::vector<std::uint64_t> vkey;
  vkey.reserve(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v)
    if (!vdead[v])
      vkey.push_back((static_cast<std::uint64_t>(code(p[v])) << 32) | static_cast<std::uint32_t>(v));
  sort_keys(vkey);
  std::vector<int> v_new2old(vkey.size()), v_old2new(static_cast<std::size_t>(nv), -1);
  for (std::size_t k = 0; k < vkey.size(); ++k) {
    v_new2old[k] = static_cast<int>(vkey[k] & 0xFFFFFFFFU);
    v_old2new[static_cast<std::size_t>(v_new2old[k])] = static_cast<int>(k);
  }
  std::vector<std::uint64_t> tkey;
  tkey.reserve(static_cast<std::size_t>(n_live_tris));
  for (int t = 0; t < nt; ++t)
    if (!tdead[t])
      tkey.push_back(
          (static_cast<std::uint64_t>(code((p[tv[t][0]] + p[tv[t][1]] + p[tv[t][2]]) / 3.0)) << 32) |
          static_cast<std::uint32_t>(t));
  sort_keys(tkey);
  std::vector<int> t_new2old(tkey.size()), t_old2new(static_cast<std::size_t>(nt), -1);
  for (std::size_t k = 0; k < tkey.size(); ++k) {
    t_new2old[k] = static_cast<int>(tkey[k] & 0xFFFFFFFFU);
    t_old2new[static_cast<std::size_t>(t_new2old[k])] = static_cast<int>(k);
  }
  permute(p, v_new2old);
  permute(M, v_new2old);
  permute(x, v_new2old);
  permute(cls, v_new2old);
  permute(fixed, v_new2old);
  permute(vtri, v_new2old);
  if (!pole.empty()) permute(pole, v_new2old);
  for (int& t : vtri) t = t >= 0 ? t_old2new[static_cast<std::size_t>(t)] : -1;
  vdead.assign(v_new2old.size(), 0);
  vmark.assign(v_new2old.size(), 0);
  mark_counter = 0;
  permute(tv, t_new2old);
  permute(tn, t_new2old);
  permute(stamp, t_new2old);
  for (auto& tri : tv)
    for (int& v : tri) v = v_old2new[static_cast<std::size_t>(v)];
  for (auto& nb : tn)
    for (int& h : nb) h = h >= 0 ? 3 * t_old2new[static_cast<std::size_t>(h / 3)] + h % 3 : -1;
  tdead.assign(t_new2old.size(), 0);
  free_tris.clear();
}

}  // namespace aniquad::bg
