// validate(): every invariant of mesh.hpp, checked from the public interface only, and
// robust to arbitrary corruption (indices are range-checked before they are followed).
#include "mesher/core/validate.hpp"

#include <algorithm>
#include <sstream>
#include <utility>

#include "mesher/core/ops_util.hpp"

namespace aniquad {
namespace {

constexpr std::size_t kMaxViolations = 1000;

struct Checker {
  const Mesh& m;
  ValidationReport rep;
  std::vector<std::uint8_t> he_good;    // live, every reference in range and live
  std::vector<std::uint8_t> face_good;  // live, closed loop of the right size
  std::vector<int> n_out;               // outgoing live half-edges per node
  std::vector<int> n_bnd_out;           // of which boundary ones

  void add(Invariant what, std::string detail) {
    if (rep.violations.size() < kMaxViolations) rep.violations.push_back({what, std::move(detail)});
  }
  [[nodiscard]] bool node_live(NodeH n) const {
    return n.idx >= 0 && n.idx < m.n_nodes_allocated() && !m.is_deleted(n);
  }
  [[nodiscard]] bool he_live(HalfedgeH h) const {
    return h.idx >= 0 && h.idx < m.n_halfedges_allocated() && !m.is_deleted(h);
  }
  [[nodiscard]] bool face_live(FaceH f) const {
    return f.idx >= 0 && f.idx < m.n_faces_allocated() && !m.is_deleted(f);
  }
  static std::string he_name(HalfedgeH h) { return "half-edge " + std::to_string(h.idx); }

  void counts() {
    int nn = 0, ne = 0, nf = 0, nt = 0;
    m.for_each_node([&](NodeH) { ++nn; });
    m.for_each_edge([&](EdgeH) { ++ne; });
    m.for_each_face([&](FaceH f) {
      ++nf;
      nt += m.face_size(f) == 3 ? 1 : 0;
    });
    auto cmp = [&](const char* what, int flagged, int counter) {
      if (flagged != counter)
        add(Invariant::Counts, std::string(what) + ": counter says " + std::to_string(counter) +
                                   ", flags say " + std::to_string(flagged));
    };
    cmp("nodes", nn, m.n_nodes());
    cmp("edges", ne, m.n_edges());
    cmp("faces", nf, m.n_faces());
    cmp("triangles", nt, m.n_triangles());
  }

  void halfedges() {
    he_good.assign(static_cast<std::size_t>(m.n_halfedges_allocated()), 0);
    n_out.assign(static_cast<std::size_t>(m.n_nodes_allocated()), 0);
    n_bnd_out.assign(static_cast<std::size_t>(m.n_nodes_allocated()), 0);
    for (int i = 0; i < m.n_halfedges_allocated(); ++i) {
      const HalfedgeH h(i);
      if (m.is_deleted(h)) continue;
      const std::string name = he_name(h);
      bool good = true;
      auto dangle = [&](const char* what, int idx) {
        add(Invariant::Dangling,
            name + ": " + what + " " + std::to_string(idx) + " is deleted or out of range");
        good = false;
      };
      if (!node_live(m.to_node(h))) dangle("to-node", m.to_node(h).idx);
      if (!he_live(m.next(h))) dangle("next", m.next(h).idx);
      if (!he_live(m.prev(h))) dangle("prev", m.prev(h).idx);
      if (m.face(h).is_valid() && !face_live(m.face(h))) dangle("face", m.face(h).idx);
      he_good[i] = good ? 1 : 0;
    }
    for (int i = 0; i < m.n_halfedges_allocated(); ++i) {
      const HalfedgeH h(i);
      if (!he_good[i]) continue;
      const std::string name = he_name(h);
      if (m.prev(m.next(h)) != h || m.next(m.prev(h)) != h)
        add(Invariant::Reciprocity, name + ": next/prev do not invert each other");
      if (m.to_node(h) != m.from_node(m.next(h)))
        add(Invariant::Reciprocity, name + ": ends at node " + std::to_string(m.to_node(h).idx) +
                                        ", next starts at " + std::to_string(m.from_node(m.next(h)).idx));
      if (m.face(m.next(h)) != m.face(h))
        add(Invariant::Reciprocity, name + ": face " + std::to_string(m.face(h).idx) + ", next's face " +
                                        std::to_string(m.face(m.next(h)).idx));
      if (m.face(h).is_valid() && m.face(h) == m.face(Mesh::opposite(h)))
        add(Invariant::Manifold, "edge " + std::to_string(Mesh::edge(h).idx) + " has face " +
                                     std::to_string(m.face(h).idx) + " on both sides");
      const NodeH a = m.from_node(h);
      if (node_live(a)) {
        ++n_out[a.idx];
        if (m.is_boundary(h)) ++n_bnd_out[a.idx];
      }
    }
  }

  void faces() {
    face_good.assign(static_cast<std::size_t>(m.n_faces_allocated()), 0);
    m.for_each_face([&](FaceH f) {
      const std::string name = "face " + std::to_string(f.idx);
      const int k = m.face_size(f);
      if (k != 3 && k != 4) {
        add(Invariant::FaceSize, name + " has size " + std::to_string(k));
        return;
      }
      const HalfedgeH h0 = m.halfedge(f);
      if (!he_live(h0)) {
        add(Invariant::Dangling,
            name + ": half-edge " + std::to_string(h0.idx) + " is deleted or out of range");
        return;
      }
      if (m.face(h0) != f) {
        add(Invariant::Reciprocity, name + ": its half-edge " + std::to_string(h0.idx) + " belongs to face " +
                                        std::to_string(m.face(h0).idx));
        return;
      }
      HalfedgeH h = h0;
      std::array<NodeH, 4> corner{};
      bool closed_early = false;
      for (int i = 0; i < k && !closed_early; ++i) {
        if (!he_good[h.idx] || !he_good[h.idx ^ 1]) return;  // reported as Dangling
        corner[i] = m.from_node(h);
        h = m.next(h);
        closed_early = h == h0 && i + 1 < k;
      }
      if (h != h0 || closed_early) {
        add(Invariant::FaceSize, name + " has size " + std::to_string(k) +
                                     " but its half-edge loop does not close after " + std::to_string(k) +
                                     " steps");
        return;
      }
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < i; ++j)
          if (corner[i] == corner[j]) {
            add(Invariant::Manifold, name + " uses node " + std::to_string(corner[i].idx) + " twice");
            return;
          }
      face_good[f.idx] = 1;
    });
  }

  void nodes() {
    m.for_each_node([&](NodeH n) {
      const std::string name = "node " + std::to_string(n.idx);
      const HalfedgeH h0 = m.halfedge(n);
      if (!h0.is_valid()) {
        if (n_out[n.idx] > 0)
          add(Invariant::Reciprocity,
              name + " has no half-edge but " + std::to_string(n_out[n.idx]) + " leave it");
        return;
      }
      if (!he_live(h0)) {
        add(Invariant::Dangling,
            name + ": half-edge " + std::to_string(h0.idx) + " is deleted or out of range");
        return;
      }
      if (m.from_node(h0) != n) {
        add(Invariant::Reciprocity, name + ": its half-edge " + std::to_string(h0.idx) + " leaves node " +
                                        std::to_string(m.from_node(h0).idx));
        return;
      }
      if (n_bnd_out[n.idx] > 1)
        add(Invariant::Manifold, name + " has " + std::to_string(n_bnd_out[n.idx]) + " boundary fans");
      if (n_bnd_out[n.idx] > 0 && !m.is_boundary(h0))
        add(Invariant::Reciprocity,
            name + " is on the boundary but its half-edge " + std::to_string(h0.idx) + " is not");
      // One fan: circulating covers every outgoing half-edge.
      int k = 0;
      HalfedgeH h = h0;
      do {
        if (!he_good[h.idx] || !he_good[m.prev(h).idx]) return;  // reported as Dangling
        ++k;
        h = m.ccw_rotated(h);
        if (m.from_node(h) != n) {
          add(Invariant::Reciprocity,
              name + ": circulation reaches a half-edge leaving node " + std::to_string(m.from_node(h).idx));
          return;
        }
      } while (h != h0 && k <= n_out[n.idx]);
      if (h != h0 || k != n_out[n.idx])
        add(Invariant::Manifold, name + ": circulation visits " + std::to_string(k) + " of its " +
                                     std::to_string(n_out[n.idx]) + " outgoing half-edges (several fans)");
    });
  }

  void duplicate_edges() {
    std::vector<std::pair<std::pair<int, int>, int>> ends;
    m.for_each_edge([&](EdgeH e) {
      const HalfedgeH h = Mesh::halfedge(e, 0);
      if (!he_good[h.idx] || !he_good[h.idx ^ 1]) return;
      const int a = m.from_node(h).idx, b = m.to_node(h).idx;
      ends.push_back({{std::min(a, b), std::max(a, b)}, e.idx});
    });
    std::sort(ends.begin(), ends.end());
    for (std::size_t i = 1; i < ends.size(); ++i)
      if (ends[i].first == ends[i - 1].first)
        add(Invariant::Manifold, "edges " + std::to_string(ends[i - 1].second) + " and " +
                                     std::to_string(ends[i].second) + " both join nodes " +
                                     std::to_string(ends[i].first.first) + " and " +
                                     std::to_string(ends[i].first.second));
  }

  void classification() {
    m.for_each_node([&](NodeH n) {
      if (m.is_isolated(n) || !he_live(m.halfedge(n))) return;
      const bool bnd = n_bnd_out[n.idx] > 0;
      const NodeKind kind = m.cls(n).kind;
      if (bnd && kind == NodeKind::Surface)
        add(Invariant::Classification,
            "node " + std::to_string(n.idx) + " is on the boundary but classified Surface");
      if (!bnd && kind != NodeKind::Surface)
        add(Invariant::Classification, "node " + std::to_string(n.idx) + " is interior but classified on " +
                                           (kind == NodeKind::Curve ? "curve " : "vertex ") +
                                           std::to_string(m.cls(n).tag));
    });
  }

  void orientation(bool strict_quads) {
    m.for_each_face([&](FaceH f) {
      if (!face_good[f.idx]) return;
      const auto n = m.face_nodes(f);
      const int k = m.face_size(f);
      // The operations' own predicates (each implies a positive area), so that validate()
      // and the checks agree even on nearly degenerate faces.
      bool ok = false;
      if (k == 3) {
        ok = ops_util::tri_ok(m.uv(n[0]), m.uv(n[1]), m.uv(n[2]));
      } else {
        const Vec2 &p0 = m.uv(n[0]), &p1 = m.uv(n[1]), &p2 = m.uv(n[2]), &p3 = m.uv(n[3]);
        ok = strict_quads ? ops_util::quad_convex(p0, p1, p2, p3) : ops_util::quad_simple(p0, p1, p2, p3);
      }
      if (!ok) {
        const double area = face_area_uv(m, f);
        std::ostringstream s;
        s << "face " << f.idx << " is inverted or folded in (u,v): area " << area;
        add(Invariant::Orientation, s.str());
      }
    });
  }
};

}  // namespace

const char* to_string(Invariant i) {
  switch (i) {
    case Invariant::Reciprocity:
      return "Reciprocity";
    case Invariant::FaceSize:
      return "FaceSize";
    case Invariant::Manifold:
      return "Manifold";
    case Invariant::Dangling:
      return "Dangling";
    case Invariant::Classification:
      return "Classification";
    case Invariant::Orientation:
      return "Orientation";
    case Invariant::Counts:
      return "Counts";
  }
  return "Unknown";
}

std::string ValidationReport::summary() const {
  std::string s;
  for (std::size_t i = 0; i < violations.size() && i < 20; ++i)
    s += std::string(to_string(violations[i].what)) + ": " + violations[i].detail + "\n";
  if (violations.size() > 20) s += "... and " + std::to_string(violations.size() - 20) + " more\n";
  return s;
}

ValidationReport validate(const Mesh& m, const ValidateOptions& opt) {
  Checker c{m, {}, {}, {}, {}, {}};
  c.counts();
  c.halfedges();
  c.faces();
  c.nodes();
  c.duplicate_edges();
  if (opt.check_classification) c.classification();
  if (opt.check_orientation) c.orientation(opt.strict_quads);
  return std::move(c.rep);
}

}  // namespace aniquad
