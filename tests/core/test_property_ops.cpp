// Seeded property tests: long random sequences of elementary operations on random meshes keep
// the mesh valid, its Euler characteristic and its (u,v) area; inverse pairs restore it; and
// compaction keeps everything. The seed is in every failure message (SCOPED_TRACE).
#include <gtest/gtest.h>

#include <cmath>

#include "mesher/core/convex.hpp"
#include "mesher/core/ops.hpp"
#include "mesher/core/ops_recover.hpp"
#include "mesher/core/validate.hpp"
#include "tests/support/random_grid.hpp"

namespace aniquad {
namespace {

using test::Rng;

enum Op { Swap, Split, Collapse, DeleteNode, Recover, Merge, SwapBack, SplitBack, RecoverBack, n_ops };
constexpr const char* kOpName[n_ops] = {"swap",  "split",     "collapse",       "delete_node", "recover",
                                        "merge", "swap+swap", "split+collapse", "recover+undo"};

struct Driver {
  Mesh& m;
  Rng& rng;
  int n0;  // target size

  // Live entities mostly (a few deleted ones test the Deleted refusals on the way).
  EdgeH random_edge() {
    EdgeH e(rng.below(m.n_edges_allocated()));
    for (int k = 0; k < 4 && m.is_deleted(e); ++k) e = EdgeH(rng.below(m.n_edges_allocated()));
    return e;
  }
  NodeH random_node() {
    NodeH n(rng.below(m.n_nodes_allocated()));
    for (int k = 0; k < 4 && m.is_deleted(n); ++k) n = NodeH(rng.below(m.n_nodes_allocated()));
    return n;
  }

  NodeData new_node(EdgeH e, double t) {
    const HalfedgeH h = Mesh::halfedge(e, 0);
    NodeData d;
    d.uv = (1.0 - t) * m.uv(m.from_node(h)) + t * m.uv(m.to_node(h));
    d.xyz = Vec3(d.uv.x(), d.uv.y(), 0.0);
    d.M = test::random_metric(rng);
    return d;
  }

  bool swap() {
    const EdgeH e = random_edge();
    if (check_swap(m, e) != OpStatus::Ok) return false;
    apply_swap(m, e);
    return true;
  }
  bool split() {
    const EdgeH e = random_edge();
    if (m.is_deleted(e)) return false;
    const NodeData d = new_node(e, rng.uniform(0.2, 0.8));
    if (check_split(m, e, d.uv) != OpStatus::Ok) return false;
    apply_split(m, e, d);
    return true;
  }
  bool collapse() {
    const EdgeH e = random_edge();
    const HalfedgeH h = Mesh::halfedge(e, rng.below(2));
    if (m.is_deleted(h)) {
      EXPECT_EQ(check_collapse(m, h, m.uv(m.from_node(h))), OpStatus::Deleted);
      return false;
    }
    const NodeH a = m.from_node(h), b = m.to_node(h);
    const bool a_free = !m.is_boundary(a) && m.cls(a).kind == NodeKind::Surface;
    const Vec2 at = a_free && rng.uniform() < 0.5 ? Vec2(0.5 * (m.uv(a) + m.uv(b))) : m.uv(a);
    if (check_collapse(m, h, at) != OpStatus::Ok) return false;
    apply_collapse(m, h, at);
    return true;
  }
  bool delete_node() {
    const NodeH n = random_node();
    if (check_delete_node(m, n) != OpStatus::Ok) return false;
    apply_delete_node(m, n);
    return true;
  }
  /// A node two edges away from a, not joined to it.
  NodeH two_away(NodeH a) {
    if (m.is_deleted(a) || m.is_isolated(a)) return {};
    const auto out = m.outgoing(a);
    const NodeH x = m.to_node(out[static_cast<std::size_t>(rng.below(static_cast<int>(out.size())))]);
    const auto out2 = m.outgoing(x);
    const NodeH b = m.to_node(out2[static_cast<std::size_t>(rng.below(static_cast<int>(out2.size())))]);
    return b == a || m.find_halfedge(a, b).is_valid() ? NodeH() : b;
  }
  bool recover() {
    const NodeH a = random_node(), b = two_away(a);
    if (!b.is_valid()) return false;
    const Mesh before = m;
    const RecoverResult r = recover_edge(m, a, b);
    if (r.status != OpStatus::Ok) {
      EXPECT_EQ(test::mesh_difference(m, before), "")
          << "failed recovery " << a.idx << "-" << b.idx << " changed the mesh";
      return false;
    }
    EXPECT_TRUE(m.find_halfedge(a, b).is_valid());
    return r.n_swaps > 0;
  }
  bool merge() {
    if (4 * m.n_quads() > m.n_faces()) return false;  // keep most faces triangles
    if (rng.uniform() < 0.3) {                        // a valence-4 node's ring: the node goes
      const NodeH n = random_node();
      if (m.is_deleted(n) || m.is_boundary(n) || m.valence(n) != 4) return false;
      std::array<NodeH, 4> loop{};
      const auto out = m.outgoing(n);
      for (int i = 0; i < 4; ++i)
        loop[static_cast<std::size_t>(i)] = m.to_node(out[static_cast<std::size_t>(i)]);
      if (check_merge_quad(m, loop) != OpStatus::Ok) return false;
      apply_merge_quad(m, loop);
      EXPECT_TRUE(m.is_deleted(n));
      return true;
    }
    const EdgeH e = random_edge();
    if (m.is_deleted(e) || m.is_boundary(e)) return false;
    const HalfedgeH h = Mesh::halfedge(e, 0), o = Mesh::opposite(h);
    if (!m.is_triangle(m.face(h)) || !m.is_triangle(m.face(o))) return false;
    // f0 = (a,b,c), f1 = (b,a,d): their outer loop is a→d→b→c.
    const std::array<NodeH, 4> loop{m.from_node(h), m.to_node(m.next(o)), m.to_node(h), m.to_node(m.next(h))};
    if (check_merge_quad(m, loop) != OpStatus::Ok) return false;
    apply_merge_quad(m, loop);
    return true;
  }
  bool swap_back() {
    const EdgeH e = random_edge();
    if (check_swap(m, e) != OpStatus::Ok) return false;
    const Mesh before = m;
    const EdgeH ne = apply_swap(m, e);
    EXPECT_EQ(check_swap(m, ne), OpStatus::Ok);
    apply_swap(m, ne);
    EXPECT_EQ(test::mesh_difference(m, before), "") << "swapping edge " << e.idx << " twice";
    return true;
  }
  /// Every face round the ends of e strictly convex.
  [[nodiscard]] bool ends_convex(EdgeH e) const {
    for (const NodeH end : {m.from_node(Mesh::halfedge(e, 0)), m.to_node(Mesh::halfedge(e, 0))})
      for (const FaceH f : m.faces_around(end)) {
        const auto ns = m.face_nodes(f);
        std::array<Vec2, 4> q{};
        for (int i = 0; i < m.face_size(f); ++i)
          q[static_cast<std::size_t>(i)] = m.uv(ns[static_cast<std::size_t>(i)]);
        if (!is_convex(q.data(), m.face_size(f))) return false;
      }
    return true;
  }
  bool split_back() {
    const EdgeH e = random_edge();
    if (m.is_deleted(e)) return false;
    const NodeData d = new_node(e, rng.uniform(0.2, 0.8));
    if (check_split(m, e, d.uv) != OpStatus::Ok) return false;
    // The collapse back re-attaches faces to a and keeps a's: it needs every face round the
    // edge's ends strictly convex (convex.hpp), as every face the operations make is; the
    // random grid's may not be.
    if (!ends_convex(e)) return false;
    const Mesh before = m;
    const NodeH a = m.from_node(Mesh::halfedge(e, 0));
    const NodeH p = apply_split(m, e, d);
    const HalfedgeH back = m.find_halfedge(a, p);
    EXPECT_EQ(check_collapse(m, back, m.uv(a)), OpStatus::Ok);
    apply_collapse(m, back, m.uv(a));
    EXPECT_EQ(test::mesh_difference(m, before), "") << "dividing edge " << e.idx << " and collapsing back";
    return true;
  }
  bool recover_back() {
    const NodeH a = random_node(), b = two_away(a);
    if (!b.is_valid()) return false;
    const Mesh before = m;
    std::vector<SwapRecord> log;
    const RecoverResult r = recover_edge_logged(m, a, b, {}, &log);
    if (r.status != OpStatus::Ok || r.n_swaps == 0) return false;
    undo_swaps(m, log);
    EXPECT_EQ(test::mesh_difference(m, before), "")
        << "recovering " << a.idx << "-" << b.idx << " and undoing";
    return true;
  }

  bool run(Op op) {
    switch (op) {
      case Swap:
        return swap();
      case Split:
        return split();
      case Collapse:
        return collapse();
      case DeleteNode:
        return delete_node();
      case Recover:
        return recover();
      case Merge:
        return merge();
      case SwapBack:
        return swap_back();
      case SplitBack:
        return split_back();
      case RecoverBack:
        return recover_back();
      default:
        return false;
    }
  }

  /// Mostly swaps; divisions and removals steer the size back towards n0.
  Op pick() {
    const double r = rng.uniform();
    const bool small = m.n_nodes()<0.8 * n0, big = m.n_nodes()> 1.25 * n0;
    if (small && r < 0.3) return Split;
    if (big && r < 0.3) return rng.uniform() < 0.7 ? Collapse : DeleteNode;
    return static_cast<Op>(rng.below(n_ops));
  }
};

/// The faces of `before`, renumbered through old2new, equal those of `after`; uv kept.
void expect_compacted(const Mesh& before, const Mesh& after, const CompactionMaps& maps) {
  EXPECT_EQ(after.n_nodes_allocated(), before.n_nodes());
  EXPECT_EQ(after.n_faces_allocated(), before.n_faces());
  EXPECT_EQ(after.n_edges_allocated(), before.n_edges());
  std::vector<std::vector<int>> mapped;
  before.for_each_face([&](FaceH f) {
    const auto n = before.face_nodes(f);
    std::vector<int> v;
    for (int i = 0; i < before.face_size(f); ++i)
      v.push_back(maps.node_old2new[static_cast<std::size_t>(n[i].idx)]);
    const FaceH nf(maps.face_old2new[static_cast<std::size_t>(f.idx)]);
    EXPECT_EQ(after.face_nodes(nf)[0].idx, v[0]) << "face " << f.idx << " keeps its first node";
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
    mapped.push_back(std::move(v));
  });
  std::sort(mapped.begin(), mapped.end());
  EXPECT_EQ(mapped, test::canonical_faces(after));
  before.for_each_node([&](NodeH n) {
    const NodeH k(maps.node_old2new[static_cast<std::size_t>(n.idx)]);
    EXPECT_EQ(after.uv(k), before.uv(n));
    EXPECT_EQ(after.cls(k), before.cls(n));
    EXPECT_EQ(after.is_boundary(k), before.is_boundary(n));
  });
}

TEST(PropertyOps, RandomEditSequencesKeepTheMeshValid) {
  const ValidateOptions vopt{.strict_quads = false};  // merging may leave non-convex quads
  int applied[n_ops] = {};
  int n_applied = 0, n_compactions = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " (rerun with this seed to reproduce)");
    Mesh m = test::random_grid({.seed = seed,
                                .nx = 5 + static_cast<int>(seed % 4),
                                .ny = 5 + static_cast<int>(seed % 3),
                                .jitter = 0.3,
                                .quad_fraction = seed % 3 == 0 ? 0.2 : 0.0,
                                .n_flips = 100,
                                .n_splits = 20});
    Rng rng(seed * 1000003u);
    Driver drv{m, rng, m.n_nodes()};
    const int euler = test::euler_characteristic(m);
    ASSERT_EQ(euler, 1);
    const double area = test::total_area_uv(m);
    ASSERT_NEAR(area, 1.0, 1e-12);
    int n_seed = 0;
    for (int step = 0; step < 5000 && n_seed < 450; ++step) {
      const Op op = drv.pick();
      if (!drv.run(op)) continue;
      ++applied[op];
      ++n_applied;
      ++n_seed;
      SCOPED_TRACE("step " + std::to_string(step) + " (" + kOpName[op] + ")");
      const auto rep = validate(m, vopt);
      ASSERT_TRUE(rep.ok()) << rep.summary();
      ASSERT_EQ(test::euler_characteristic(m), euler);
      ASSERT_NEAR(test::total_area_uv(m), area, 1e-10);
      if (HasFailure()) return;
      if (n_seed % 150 == 0) {
        const Mesh before = m;
        const CompactionMaps maps = m.compact();
        ++n_compactions;
        expect_compacted(before, m, maps);
        const auto rc = validate(m, vopt);
        ASSERT_TRUE(rc.ok()) << "after compact():\n" << rc.summary();
      }
    }
  }
  for (int op = 0; op < n_ops; ++op) RecordProperty(kOpName[op], applied[op]);
  RecordProperty("applied", n_applied);
  EXPECT_GE(n_applied, 10000);
  for (int op = 0; op < n_ops; ++op) EXPECT_GE(applied[op], 200) << kOpName[op] << " applied too rarely";
  EXPECT_GT(n_compactions, 0);
}

}  // namespace
}  // namespace aniquad
