// validate(): accepts valid meshes and catches each kind of deliberately corrupted one.
#include <gtest/gtest.h>

#include <algorithm>

#include "mesher/core/ops.hpp"
#include "mesher/core/validate.hpp"
#include "tests/support/random_grid.hpp"
#include "tests/support/tiny_meshes.hpp"

namespace aniquad {

/// Reaches into a Mesh to break its invariants (friend of Mesh).
struct MeshCorruptor {
  static void set_next(Mesh& m, HalfedgeH h, HalfedgeH n) { m.he_next_[h.idx] = n; }
  static void set_to(Mesh& m, HalfedgeH h, NodeH n) { m.he_to_[h.idx] = n; }
  static void set_node_he(Mesh& m, NodeH n, HalfedgeH h) { m.node_he_[n.idx] = h; }
  static void set_face_size(Mesh& m, FaceH f, int k) { m.face_size_[f.idx] = static_cast<std::uint8_t>(k); }
  static void set_raw_next(Mesh& m, int h, int n) { m.he_next_[static_cast<std::size_t>(h)] = HalfedgeH(n); }
  static void set_raw_to(Mesh& m, int h, int n) { m.he_to_[static_cast<std::size_t>(h)] = NodeH(n); }
  static void bump_face_counter(Mesh& m) { ++m.n_live_faces_; }
  static void delete_node_flag(Mesh& m, NodeH n) {
    m.node_deleted_[n.idx] = 1;
    --m.n_live_nodes_;
  }
};

namespace {

bool only(const ValidationReport& r, Invariant what) {
  return !r.ok() && std::all_of(r.violations.begin(), r.violations.end(),
                                [&](const Violation& v) { return v.what == what; });
}

Mesh grid() {
  Mesh m = test::tri_grid(3, 3);
  test::classify_by_boundary(m);
  return m;
}

TEST(Validate, AcceptsValidMeshes) {
  EXPECT_TRUE(validate(grid()).ok()) << validate(grid()).summary();
  Mesh q = test::quad_grid(3, 2);
  test::classify_by_boundary(q);
  EXPECT_TRUE(validate(q).ok());
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Mesh r = test::random_grid({.seed = seed, .quad_fraction = 0.3, .n_flips = 200, .n_splits = 50});
    const auto rep = validate(r);
    EXPECT_TRUE(rep.ok()) << rep.summary();
  }
}

TEST(Validate, Reciprocity) {
  Mesh m = grid();
  const HalfedgeH h = m.halfedge(FaceH(4));
  MeshCorruptor::set_next(m, h, m.prev(h));  // next skips a side: next/prev disagree
  const auto rep = validate(m);
  ASSERT_FALSE(rep.ok());
  EXPECT_EQ(rep.violations.front().what, Invariant::Reciprocity) << rep.summary();
  Mesh n = grid();
  MeshCorruptor::set_node_he(n, NodeH(5), n.halfedge(NodeH(6)));  // leaves another node
  EXPECT_TRUE(only(validate(n), Invariant::Reciprocity)) << validate(n).summary();
}

TEST(Validate, FaceSize) {
  Mesh m = grid();
  MeshCorruptor::set_face_size(m, FaceH(2), 5);
  const auto rep = validate(m);
  ASSERT_FALSE(rep.ok());
  EXPECT_EQ(rep.violations.back().what, Invariant::FaceSize) << rep.summary();
  Mesh t = grid();
  MeshCorruptor::set_face_size(t, FaceH(2), 4);  // a triangle claiming 4 sides: loop closes early
  const auto r4 = validate(t);
  EXPECT_TRUE(std::any_of(r4.violations.begin(), r4.violations.end(), [](const Violation& v) {
    return v.what == Invariant::FaceSize;
  })) << r4.summary();
}

TEST(Validate, Manifold) {
  // Two separate triangles; node 5 is glued onto node 0: node 0 gets two boundary fans.
  Mesh m = test::make_mesh({{0, 0}, {1, 0}, {0, 1}, {-1, 0}, {0, -1}, {0, 0}}, {{0, 1, 2}, {3, 4, 5}});
  for (int h = 0; h < m.n_halfedges_allocated(); ++h)
    if (m.to_node(HalfedgeH(h)) == NodeH(5)) MeshCorruptor::set_to(m, HalfedgeH(h), NodeH(0));
  MeshCorruptor::delete_node_flag(m, NodeH(5));
  const auto rep = validate(m);
  EXPECT_TRUE(only(rep, Invariant::Manifold)) << rep.summary();
}

TEST(Validate, Dangling) {
  Mesh m = grid();
  MeshCorruptor::delete_node_flag(m, NodeH(5));  // node 5 is still used by its faces
  const auto rep = validate(m);
  EXPECT_TRUE(only(rep, Invariant::Dangling)) << rep.summary();
  Mesh o = grid();
  MeshCorruptor::set_to(o, HalfedgeH(3), NodeH(1000));  // out of range
  const auto r2 = validate(o);
  ASSERT_FALSE(r2.ok());
  EXPECT_EQ(r2.violations.front().what, Invariant::Dangling) << r2.summary();
}

TEST(Validate, Classification) {
  Mesh m = grid();
  m.set_cls(NodeH(1), {NodeKind::Surface, 1, 0.0});  // on the bottom side
  m.set_cls(NodeH(5), {NodeKind::Curve, 2, 0.3});    // interior
  const auto rep = validate(m);
  EXPECT_TRUE(only(rep, Invariant::Classification)) << rep.summary();
  EXPECT_EQ(rep.violations.size(), 2u);
  EXPECT_NE(rep.violations[0].detail.find("node 1"), std::string::npos) << rep.violations[0].detail;
  EXPECT_TRUE(validate(m, {.check_classification = false}).ok());
}

TEST(Validate, Orientation) {
  Mesh m = grid();
  m.set_uv(NodeH(5), Vec2(0.9, 0.9));  // far past its ring: some faces turn over
  const auto rep = validate(m);
  EXPECT_TRUE(only(rep, Invariant::Orientation)) << rep.summary();
  EXPECT_TRUE(validate(m, {.check_orientation = false}).ok());
  Mesh q = test::quad_grid(2, 2);  // a reflex quad is folded only for strict_quads
  test::classify_by_boundary(q);
  q.set_uv(NodeH(4), Vec2(0.2, 0.2));
  EXPECT_TRUE(only(validate(q), Invariant::Orientation));
  EXPECT_TRUE(validate(q, {.strict_quads = false}).ok());
}

TEST(Validate, Counts) {
  Mesh m = grid();
  MeshCorruptor::bump_face_counter(m);
  const auto rep = validate(m);
  ASSERT_TRUE(only(rep, Invariant::Counts)) << rep.summary();
  EXPECT_EQ(rep.violations[0].detail, "faces: counter says 19, flags say 18");
  EXPECT_EQ(rep.summary(), "Counts: faces: counter says 19, flags say 18\n");
}

TEST(Validate, RandomCorruptionsAreCaughtWithoutCrashing) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    test::Rng rng(seed);
    Mesh m = test::random_grid({.seed = seed, .nx = 4, .ny = 4, .quad_fraction = 0.3, .n_flips = 20});
    int h = rng.below(m.n_halfedges_allocated());
    while (m.is_deleted(HalfedgeH(h))) h = rng.below(m.n_halfedges_allocated());  // live ones only
    // Any other value breaks an invariant: only next(h) has prev h, and to_node(h) must be
    // from_node(next(h)); out-of-range values are dangling.
    const int value = rng.below(3) == 0 ? 100000 : (rng.below(2) == 0 ? -5 : -1);
    if (seed % 2 == 0) {
      const int n = seed % 6 == 0
                        ? value
                        : (m.next(HalfedgeH(h)).idx + 1 + rng.below(m.n_halfedges_allocated() - 1)) %
                              m.n_halfedges_allocated();
      MeshCorruptor::set_raw_next(m, h, n);
    } else {
      const int n = seed % 6 == 1 ? value
                                  : (m.to_node(HalfedgeH(h)).idx + 1 + rng.below(m.n_nodes_allocated() - 1)) %
                                        m.n_nodes_allocated();
      MeshCorruptor::set_raw_to(m, h, n);
    }
    EXPECT_FALSE(validate(m).ok());
  }
}

}  // namespace
}  // namespace aniquad

namespace aniquad {
namespace {

// Paranoid mode (ops.hpp): validate_if_paranoid, which every operation of the core and of the
// SMT calls after it, throws on a broken mesh naming the operation when on, and costs nothing
// when off.
TEST(Paranoid, ValidatesAfterAnOperationOnlyWhenOn) {
  Mesh m = grid();
  MeshCorruptor::set_node_he(m, NodeH(5), m.halfedge(NodeH(6)));
  const bool was = paranoid();
  set_paranoid(false);
  EXPECT_NO_THROW(validate_if_paranoid(m, "a test operation"));
  set_paranoid(true);
  try {
    validate_if_paranoid(m, "a test operation");
    ADD_FAILURE() << "no throw";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("a test operation left an invalid mesh"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(validate_if_paranoid(grid(), "a test operation"));
  set_paranoid(was);
}

}  // namespace
}  // namespace aniquad
