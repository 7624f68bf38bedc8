#include "mesher/smt/pole_fan.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "mesher/core/ops.hpp"

namespace aniquad::smt {
namespace {

/// The fan at boundary node p: ring nodes r₀…r_m (counter-clockwise) and its triangles
/// tᵢ = (p, rᵢ, rᵢ₊₁). Empty when a face of the fan is not a triangle.
struct Fan {
  std::vector<NodeH> ring;
  std::vector<FaceH> tri;
};

Fan fan_at(const Mesh& m, NodeH p) {
  Fan f;
  HalfedgeH h = m.ccw_rotated(m.halfedge(p));  // the first spoke with a face on its left
  for (int guard = 0; guard < 4096 && m.face(h).is_valid(); ++guard) {
    if (!m.is_triangle(m.face(h))) return {};
    f.ring.push_back(m.to_node(h));
    f.tri.push_back(m.face(h));
    h = m.ccw_rotated(h);
  }
  f.ring.push_back(m.to_node(h));
  return f;
}

/// The 3D angle at p between p→a and p→b.
double angle3(const Mesh& m, NodeH p, NodeH a, NodeH b) {
  const Vec3 u = m.xyz(a) - m.xyz(p), v = m.xyz(b) - m.xyz(p);
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

Vec3 normal3(const Mesh& m, NodeH a, NodeH b, NodeH c) {
  return (m.xyz(b) - m.xyz(a)).cross(m.xyz(c) - m.xyz(a));
}

bool positive_uv(const Mesh& m, NodeH a, NodeH b, NodeH c) {
  return signed_area(m.uv(a), m.uv(b), m.uv(c)) > 0.0;
}

/// Removes spoke p–r_j (1 ≤ j < m): (p, r_{j-1}, r_j) + (p, r_j, r_{j+1}) become
/// (p, r_{j-1}, r_{j+1}) + (r_{j-1}, r_j, r_{j+1}), both positive in (u,v) and on the side of
/// the old pair on the surface.
bool swap_spoke(Ctx& c, NodeH p, const Fan& f, std::size_t j) {
  Mesh& m = c.m;
  const NodeH a = f.ring[j - 1], b = f.ring[j], d = f.ring[j + 1];
  if (a == d || !positive_uv(m, p, a, d) || !positive_uv(m, a, b, d)) return false;
  const Vec3 ref = normal3(m, p, a, b) + normal3(m, p, b, d);
  if (!(normal3(m, p, a, d).dot(ref) > 0.0) || !(normal3(m, a, b, d).dot(ref) > 0.0)) return false;
  const std::array<FaceH, 2> old{f.tri[j - 1], f.tri[j]};
  set_faces(c, {{p, a, d}, {a, b, d}});
  m.replace_faces(old, c.new_faces);
  validate_if_paranoid(m, "pole fan swap");
  ++c.cnt.swaps;
  return true;
}

/// Splits the outer edge r_i–r_{i+1} of fan triangle i at its (u,v) midpoint: the fan gains a
/// triangle. The edge must be interior, its far triangle a triangle.
bool split_rim(Ctx& c, NodeH p, const Fan& f, std::size_t i) {
  Mesh& m = c.m;
  const NodeH a = f.ring[i], b = f.ring[i + 1];
  const HalfedgeH ba = m.find_halfedge(b, a);
  if (!ba.is_valid() || !m.face(ba).is_valid() || !m.is_triangle(m.face(ba))) return false;
  const NodeH o = m.to_node(m.next(ba));
  if (!positive_uv(m, b, a, o)) return false;  // then the four halves are positive too
  const std::array<NodeH, 2> parents{a, b};
  const std::array<double, 2> w{0.5, 0.5};
  const NodeH y = new_node(c, 0.5 * (m.uv(a) + m.uv(b)), parents.data(), w.data(), 2);
  const std::array<FaceH, 2> old{f.tri[i], m.face(ba)};
  set_faces(c, {{p, a, y}, {p, y, b}, {b, y, o}, {y, a, o}});
  m.replace_faces(old, c.new_faces);
  validate_if_paranoid(m, "pole fan split");
  ++c.cnt.splits;
  return true;
}

/// One pole: true when its quads were formed.
bool pole_fan(Ctx& c, NodeH p) {
  Mesh& m = c.m;
  Fan f = fan_at(m, p);
  if (f.tri.empty()) return false;
  const bool closed =
      m.cls(f.ring.front()) == m.cls(f.ring.back()) && m.cls(f.ring.front()).kind != NodeKind::Surface;
  double theta = 0.0;
  for (std::size_t i = 0; i < f.tri.size(); ++i) theta += angle3(m, p, f.ring[i], f.ring[i + 1]);
  const long k = std::max(closed ? 3L : 1L, std::lround(theta / (0.5 * std::numbers::pi)));
  const auto want = static_cast<std::size_t>(2 * k);
  for (int guard = 0; guard < 64 && f.tri.size() != want; ++guard) {
    bool done = false;
    if (f.tri.size() > want) {  // swap away the spoke between the two narrowest triangles
      std::vector<std::pair<double, std::size_t>> by;
      for (std::size_t j = 1; j + 1 < f.ring.size(); ++j)
        by.emplace_back(angle3(m, p, f.ring[j - 1], f.ring[j + 1]), j);
      std::sort(by.begin(), by.end());
      for (const auto& [a, j] : by)
        if ((done = swap_spoke(c, p, f, j))) break;
    } else {  // split the rim of the widest triangle
      std::vector<std::pair<double, std::size_t>> by;
      for (std::size_t i = 0; i < f.tri.size(); ++i)
        by.emplace_back(-angle3(m, p, f.ring[i], f.ring[i + 1]), i);
      std::sort(by.begin(), by.end());
      for (const auto& [a, i] : by)
        if ((done = split_rim(c, p, f, i))) break;
    }
    if (!done) return false;
    f = fan_at(m, p);
  }
  if (f.tri.size() != want) return false;
  for (std::size_t i = 0; i + 1 < f.tri.size(); i += 2) {
    const std::array<FaceH, 2> old{f.tri[i], f.tri[i + 1]};
    set_faces(c, {{p, f.ring[i], f.ring[i + 1], f.ring[i + 2]}});
    m.replace_faces(old, c.new_faces);
    validate_if_paranoid(m, "pole fan quads");
  }
  return true;
}

}  // namespace

int form_pole_fans(Ctx& c) {
  int quads = 0;
  std::vector<NodeH> poles;
  c.m.for_each_node([&](NodeH n) {
    if (c.m.is_pole(n) && c.m.is_boundary(n) && !c.m.is_isolated(n)) poles.push_back(n);
  });
  for (NodeH p : poles) {
    const int before = c.m.n_quads();
    if (pole_fan(c, p)) quads += c.m.n_quads() - before;
  }
  return quads;
}

}  // namespace aniquad::smt
