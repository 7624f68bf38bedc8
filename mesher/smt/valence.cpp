#include "mesher/smt/valence.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mesher/core/ops.hpp"

namespace aniquad::smt {
namespace {

// The valence a node wants (see the file comment of valence.hpp).
int ideal_valence(const Mesh& m, NodeH n) {
  const HalfedgeH h = m.halfedge(n);
  if (!m.is_boundary(h)) return 4;
  // h = n→x is a boundary half-edge; prev(h) = y→n. The interior lies from n→y
  // counter-clockwise to n→x.
  const NodeH x = m.to_node(h), y = m.from_node(m.prev(h));
  const double theta = mangle(m, n, y, x);
  return std::max(1, static_cast<int>(std::lround(theta / (0.5 * std::numbers::pi)))) + 1;
}

int sq(int x) {
  return x * x;
}

double quad_min_sine(const Mesh& m, const std::array<NodeH, 4>& q) {
  double s = 1.0;
  for (int i = 0; i < 4; ++i) s = std::min(s, std::sin(mangle(m, q[i], q[(i + 1) % 4], q[(i + 3) % 4])));
  return s;
}

// Tries the two rotations of the edge of g (both sides quads); applies the better one when
// it lowers the valence cost. True when it rotated.
bool try_rotate(Ctx& c, HalfedgeH g, const RotateOptions& opt) {
  Mesh& m = c.m;
  const HalfedgeH o = Mesh::opposite(g);
  const FaceH q1 = m.face(g), q2 = m.face(o);
  if (!q1.is_valid() || !q2.is_valid() || !m.is_quad(q1) || !m.is_quad(q2)) return false;
  // Hexagon H = [b, q1c, q1d, a, q2c, q2d], the old diagonal H0–H3.
  const NodeH a = m.from_node(g), b = m.to_node(g);
  const NodeH q1c = m.to_node(m.next(g)), q1d = m.to_node(m.next(m.next(g)));
  const NodeH q2c = m.to_node(m.next(o)), q2d = m.to_node(m.next(m.next(o)));
  const std::array<NodeH, 6> H{b, q1c, q1d, a, q2c, q2d};
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      if (H[i] == H[j]) return false;
  // A pole's fan stays as pole_fan.hpp made it: its (u,v) valence says nothing of its quads
  // on the surface (a rotation there left two quads round a cone's apex).
  for (const NodeH n : H)
    if (m.is_pole(n)) return false;
  std::array<int, 6> val, want;
  for (int i = 0; i < 6; ++i) val[i] = m.valence(H[i]), want[i] = ideal_valence(m, H[i]);
  // a and b each lose an edge: an interior node keeps at least 3, a boundary one 2.
  for (int i : {0, 3})
    if (val[i] - 1 < (m.is_boundary(H[i]) ? 2 : 3)) return false;
  // The old quads' smallest sine only when a rotation lowers the cost (most edges stop here).
  double old_sine = -1.0;
  int base = 0;
  for (int i = 0; i < 6; ++i) base += sq(val[i] - want[i]);
  int best = -1, best_cost = base;
  std::array<std::array<NodeH, 4>, 2> best_q{};
  for (int k = 1; k <= 2; ++k) {  // the new diagonal H_k–H_(k+3)
    if (m.find_halfedge(H[k], H[k + 3]).is_valid()) continue;
    std::array<int, 6> v = val;
    --v[0], --v[3], ++v[k], ++v[k + 3];
    int cost = 0;
    for (int i = 0; i < 6; ++i) cost += sq(v[i] - want[i]);
    if (cost >= best_cost) continue;
    const std::array<NodeH, 4> n1{H[k], H[k + 1], H[k + 2], H[k + 3]};
    const std::array<NodeH, 4> n2{H[k + 3], H[(k + 4) % 6], H[(k + 5) % 6], H[k]};
    std::array<Vec2, 4> p1, p2;
    for (int i = 0; i < 4; ++i) p1[i] = m.uv(n1[i]), p2[i] = m.uv(n2[i]);
    if (!is_convex(p1.data(), 4) || !is_convex(p2.data(), 4)) continue;
    if (old_sine < 0.0)
      old_sine = std::min(quad_min_sine(m, m.face_nodes(q1)), quad_min_sine(m, m.face_nodes(q2)));
    const double s = std::min(quad_min_sine(m, n1), quad_min_sine(m, n2));
    if (s < std::min(opt.min_sine, old_sine)) continue;
    best = k, best_cost = cost, best_q = {n1, n2};
  }
  if (best < 0) return false;
  const std::array<FaceH, 2> old{q1, q2};
  c.new_faces.assign(2, {});
  for (int i = 0; i < 2; ++i) c.new_faces[i].assign(best_q[i].begin(), best_q[i].end());
  m.replace_faces(old, c.new_faces);
  validate_if_paranoid(m, "post edge rotation");
  return true;
}

}  // namespace

int rotate_edges(Ctx& c, const RotateOptions& opt) {
  Mesh& m = c.m;
  int done = 0;
  for (int sweep = 0; sweep < opt.sweeps; ++sweep) {
    int now = 0;
    const int ne = m.n_edges_allocated();  // new edges wait for the next sweep
    for (int e = 0; e < ne; ++e) {
      if (m.is_deleted(EdgeH(e)) || m.is_boundary(EdgeH(e))) continue;
      now += try_rotate(c, Mesh::halfedge(EdgeH(e), 0), opt) ? 1 : 0;
    }
    done += now;
    if (now == 0) break;
  }
  return done;
}

}  // namespace aniquad::smt
