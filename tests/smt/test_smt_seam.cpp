// Frontal segment seaming with and without a transition (Fig. 10) and merging-front splitting
// at a narrow region (Fig. 11), on hand-built mixed meshes, then a full conversion of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "mesher/core/validate.hpp"
#include "mesher/smt/former.hpp"
#include "tests/smt/smt_test_util.hpp"

namespace aniquad {
namespace {

void expect_valid(const Mesh& m) {
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  m.for_each_face([&](FaceH f) {
    const auto ns = m.face_nodes(f);
    std::array<Vec2, 4> p;
    for (int i = 0; i < m.face_size(f); ++i) p[i] = m.uv(ns[i]);
    EXPECT_TRUE(is_convex(p.data(), m.face_size(f))) << "face " << f.idx;
  });
}

std::vector<int> loop_sizes(const Mesh& m) {
  std::vector<int> s;
  for (const auto& l : smt::front_loops(m)) s.push_back(static_cast<int>(l.size()));
  std::sort(s.begin(), s.end());
  return s;
}

// A front corner at n = (0, 0) with frontal angle `deg`: the segment x→n of length 1 along the
// u axis and n→y of length ly, two triangles (x, n, y), (x, y, p) in the wedge, a quad right of
// each segment, y's star closed by a fifth. mirror: reflected in the u axis (faces reversed), so that the
// long segment is the one entering n.
struct Corner {
  Mesh m;
  NodeH n;
};
Corner corner(double deg, double ly, bool mirror) {
  const double a = -deg * std::numbers::pi / 180.0;
  const Vec2 d(std::cos(a), std::sin(a)), r(d.y(), -d.x());  // n→y and its right
  const Vec2 y = ly * d;
  std::vector<Vec2> p{{0, 0}, {1, 0}, y, y + Vec2(0.6, 0.8), y + r, r, {1, 1}, {0, 1}, y + Vec2(1.2, -0.5)};
  // 0 n, 1 x, 2 y, 3 p (closing the wedge), 4 D, 5 C, 6, 7: the quad above x→n, 8: the quad
  // (y, D, 8, p) closing y's star (y is the only free node)
  std::vector<std::vector<int>> f{{1, 0, 2}, {1, 2, 3}, {2, 0, 5, 4}, {0, 1, 6, 7}, {2, 4, 8, 3}};
  if (mirror) {
    for (Vec2& q : p) q.y() = -q.y();
    for (auto& face : f) std::reverse(face.begin(), face.end());
  }
  Corner c{test::mesh_from(p, f, {2}), NodeH(0)};
  return c;
}

// seam_at at the corner with default options; the counts and the nodes it reports touched.
struct Seamed {
  bool ok = false;
  SmtCounts cnt;
  std::vector<NodeH> touched;
};
Seamed seam(Corner& c) {
  test::SmtRun run(c.m);
  Seamed r;
  r.ok = smt::seam_at(run.c, c.n, r.touched).is_valid();
  r.cnt = run.cnt;
  return r;
}

TEST(SmtSeam, PlainSeamJoinsSegmentsOfSimilarLength) {
  Corner c = corner(20.0, 1.5, false);
  const auto bnd = test::boundary_signature(c.m);
  const Seamed run = seam(c);
  ASSERT_TRUE(run.ok);
  EXPECT_EQ(run.cnt.seams, 1);
  EXPECT_EQ(run.cnt.transition_seams, 0);
  expect_valid(c.m);
  EXPECT_EQ(c.m.n_quads(), 3);  // y merged into x (fixed): both triangles gone
  EXPECT_EQ(c.m.n_triangles(), 0);
  EXPECT_EQ(test::boundary_signature(c.m), bnd);
}

TEST(SmtSeam, TransitionHalvesTheLongSegmentFirst) {
  for (const bool mirror : {false, true}) {
    SCOPED_TRACE(mirror ? "long segment entering the corner" : "long segment leaving the corner");
    Corner c = corner(20.0, 3.0, mirror);  // lengths 1 and 3: ratio above 2.5
    const auto bnd = test::boundary_signature(c.m);
    const int nodes0 = c.m.n_nodes();
    const std::vector<int> loops0 = loop_sizes(c.m);
    const Seamed run = seam(c);
    ASSERT_TRUE(run.ok);
    EXPECT_EQ(run.cnt.transition_seams, 1);
    EXPECT_EQ(run.cnt.seams, 1);
    expect_valid(c.m);
    // the midpoint was created and merged into x (fixed): the node count is back
    EXPECT_EQ(c.m.n_nodes(), nodes0);
    EXPECT_EQ(c.m.n_quads(), 3);
    EXPECT_EQ(test::boundary_signature(c.m), bnd);
    // the long segment's quad now ends at the seam: its far half went back to the triangles
    EXPECT_EQ(loops0, std::vector<int>({4}));
    EXPECT_EQ(loop_sizes(c.m), std::vector<int>({4}));
    EXPECT_GE(run.touched.size(), 4u);
    // the quad at the corner has its side on the short segment's end now (no flat quad)
    c.m.for_each_face([&](FaceH f) {
      if (c.m.is_quad(f)) {
        EXPECT_GT(smt::min_angle(c.m, f), 15.0 * std::numbers::pi / 180.0) << f.idx;
      }
    });
  }
}

TEST(SmtSeam, NoSeamWhenDisabledTooDifferentOrTooOpen) {
  struct Case {
    double deg, ly;
    bool transitions;
  };
  for (const Case k : {Case{20.0, 3.0, false}, Case{20.0, 6.0, true}, Case{40.0, 1.5, true}}) {
    Corner c = corner(k.deg, k.ly, false);
    const auto sig = test::mesh_signature(c.m);
    test::SmtRun run(c.m);
    run.opt.transition_seams = k.transitions;
    std::vector<NodeH> touched;
    EXPECT_FALSE(smt::seam_at(run.c, c.n, touched).is_valid()) << k.deg << " " << k.ly;
    EXPECT_EQ(test::mesh_signature(c.m), sig);
    EXPECT_EQ(run.cnt.seams + run.cnt.transition_seams, 0);
  }
}

// Two rows of 4 unit quads (u in [0, 4]) with a strip of triangles of height `gap` between
// them; the strip's ends have `left` and `right` segments. The nodes along the strip are free.
struct Strip {
  Mesh m;
  NodeH n, o;  // (2, 1) and (2, 1 + gap)
};
Strip strip(double gap, int left, int right) {
  std::vector<Vec2> p;
  auto id = [](int i, int row) { return row * 5 + i; };  // rows: v = 0, 1, 1 + gap, 2 + gap
  for (const double v : {0.0, 1.0, 1.0 + gap, 2.0 + gap})
    for (int i = 0; i <= 4; ++i) p.emplace_back(i, v);
  std::vector<std::vector<int>> f;
  for (int i = 0; i < 4; ++i) {
    f.push_back({id(i, 0), id(i + 1, 0), id(i + 1, 1), id(i, 1)});
    f.push_back({id(i, 2), id(i + 1, 2), id(i + 1, 3), id(i, 3)});
  }
  // the end cells: fans over the extra end nodes
  std::vector<int> lv, rv;
  for (int k = 1; k < left; ++k)
    lv.push_back(static_cast<int>(p.size())), p.emplace_back(0.0, 1.0 + gap * (1.0 - double(k) / left));
  for (int k = 1; k < right; ++k)
    rv.push_back(static_cast<int>(p.size())), p.emplace_back(4.0, 1.0 + gap * double(k) / right);
  {  // left: (0,1) (1,1) (1,1+g) (0,1+g) lv… — fan from (1,1)
    std::vector<int> poly{id(1, 2), id(0, 2)};
    poly.insert(poly.end(), lv.begin(), lv.end());
    poly.push_back(id(0, 1));
    for (std::size_t k = 0; k + 1 < poly.size(); ++k) f.push_back({id(1, 1), poly[k], poly[k + 1]});
  }
  {  // right: (3,1) (4,1) rv… (4,1+g) (3,1+g) — fan from (3,1)
    std::vector<int> poly{id(4, 1)};
    poly.insert(poly.end(), rv.begin(), rv.end());
    poly.push_back(id(4, 2));
    poly.push_back(id(3, 2));
    for (std::size_t k = 0; k + 1 < poly.size(); ++k) f.push_back({id(3, 1), poly[k], poly[k + 1]});
  }
  f.push_back({id(1, 1), id(2, 1), id(2, 2)});
  f.push_back({id(1, 1), id(2, 2), id(1, 2)});
  f.push_back({id(2, 1), id(3, 1), id(3, 2)});
  f.push_back({id(2, 1), id(3, 2), id(2, 2)});
  const std::vector<int> inner{id(1, 1), id(2, 1), id(3, 1), id(1, 2), id(2, 2), id(3, 2)};
  Strip s{test::mesh_from(p, f, inner), NodeH(id(2, 1)), NodeH(id(2, 2))};
  return s;
}

TEST(SmtFrontSplit, NarrowStripIsDividedIntoTwoEvenLoops) {
  Strip s = strip(0.3, 2, 2);
  ASSERT_TRUE(validate(s.m).ok());
  ASSERT_EQ(loop_sizes(s.m), std::vector<int>({12}));
  const auto bnd = test::boundary_signature(s.m);
  const int tris0 = s.m.n_triangles();
  test::SmtRun run(s.m);
  const NodeH k = smt::split_front_at(run.c, s.n);
  ASSERT_TRUE(k.is_valid());
  EXPECT_EQ(run.cnt.front_splits, 1);
  expect_valid(s.m);
  EXPECT_EQ(s.m.n_triangles(), tris0 - 2);  // the two slender triangles on n–o
  EXPECT_EQ(s.m.n_quads(), 8);
  EXPECT_NEAR(s.m.uv(k).x(), 2.0, 1e-12);
  EXPECT_NEAR(s.m.uv(k).y(), 1.15, 1e-12);
  EXPECT_EQ(loop_sizes(s.m), std::vector<int>({6, 6}));
  EXPECT_EQ(test::boundary_signature(s.m), bnd);
}

TEST(SmtFrontSplit, RefusedWhenALoopWouldBeOddOrTheRegionIsWide) {
  struct Case {
    double gap;
    int left, right;
  };
  // k = 5 segments from n to o: two odd loops; a gap of 0.6 is not narrow
  for (const Case c : {Case{0.3, 3, 1}, Case{0.6, 2, 2}}) {
    Strip s = strip(c.gap, c.left, c.right);
    const auto sig = test::mesh_signature(s.m);
    test::SmtRun run(s.m);
    EXPECT_FALSE(smt::split_front_at(run.c, s.n).is_valid()) << c.gap << " " << c.left;
    EXPECT_EQ(test::mesh_signature(s.m), sig);
  }
}

TEST(SmtFrontSplit, StripsConvertToAllQuads) {
  for (const double gap : {0.3, 0.6})
    for (const bool splitting : {true, false}) {
      Strip s = strip(gap, 2, 2);
      const auto bnd = test::boundary_signature(s.m);
      SmtOptions opt;
      opt.front_splitting = splitting;
      const SmtResult r = convert_to_quads(s.m, opt);
      EXPECT_EQ(r.status, SmtStatus::Done) << r.message;
      // the narrow strip is divided before its first base when asked, never the wide one
      EXPECT_EQ(r.counts.front_splits > 0, splitting && gap < 0.5) << gap;
      EXPECT_EQ(s.m.n_triangles(), 0);
      expect_valid(s.m);
      EXPECT_EQ(test::boundary_signature(s.m), bnd);
    }
}

}  // namespace
}  // namespace aniquad
