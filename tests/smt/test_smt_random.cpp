// Property tests: seeded random even-boundary triangulations convert to valid all-quad meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <string>

#include "mesher/core/validate.hpp"
#include "mesher/smt/smt.hpp"
#include "tests/smt/smt_test_util.hpp"
#include "tests/support/random_trimesh_gmsh.hpp"

namespace aniquad {
namespace {

void check_case(std::uint64_t seed, const SmtOptions& opt) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  Mesh m = test::random_trimesh(seed, test::random_tri_family(seed));
  const auto before = test::boundary_signature(m);
  const SmtResult r = convert_to_quads(m, opt);
  EXPECT_EQ(r.status, SmtStatus::Done) << r.message;
  EXPECT_EQ(m.n_triangles(), 0);
  EXPECT_GT(m.n_quads(), 0);
  int inverted = 0;
  m.for_each_face([&](FaceH f) { inverted += is_face_valid_uv(m, f) ? 0 : 1; });
  EXPECT_EQ(inverted, 0);
  int isolated = 0;  // a node no face uses (the FE matrix would be singular)
  m.for_each_node([&](NodeH n) { isolated += m.is_isolated(n) ? 1 : 0; });
  EXPECT_EQ(isolated, 0);
  const auto rep = validate(m);
  EXPECT_TRUE(rep.ok()) << rep.summary();
  EXPECT_EQ(test::boundary_signature(m), before);
}

// ANIQUAD_TEST_QUICK (set by `quickstart.sh test-asan`): fewer seeds, so that the sanitizer
// build (about 35x slower here) stays within the test timeout.
bool quick() {
  return std::getenv("ANIQUAD_TEST_QUICK") != nullptr;
}

TEST(SmtRandom, AllQuadValidBoundaryKept) {
  const std::uint64_t n = quick() ? 40 : 300;
  for (std::uint64_t seed = 1; seed <= n; ++seed) check_case(seed, {});
}

TEST(SmtRandom, LevelOptionAllQuad) {
  SmtOptions o;
  o.selection = BaseSelection::Level;
  const std::uint64_t n = quick() ? 30 : 100;
  for (std::uint64_t seed = 1000; seed < 1000 + n; ++seed) check_case(seed, o);
}

TEST(SmtRandom, Deterministic) {
  for (std::uint64_t seed = 7; seed < 27; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Mesh a = test::random_trimesh(seed, test::random_tri_family(seed));
    Mesh b = test::random_trimesh(seed, test::random_tri_family(seed));
    convert_to_quads(a);
    convert_to_quads(b);
    EXPECT_EQ(test::mesh_signature(a), test::mesh_signature(b));
  }
}

TEST(SmtRandom, OddBoundaryRefusedUntouched) {
  // Three triangles around a node of an odd (5-segment) boundary.
  std::vector<NodeData> nd(6);
  const double xs[6][2] = {{0, 0}, {1, 0}, {1.3, 0.8}, {0.5, 1.3}, {-0.3, 0.8}, {0.5, 0.5}};
  for (int i = 0; i < 6; ++i) {
    nd[i].uv = Vec2(xs[i][0], xs[i][1]);
    nd[i].cls = i < 5 ? Classification{NodeKind::Curve, 1, 0.0} : Classification{};
  }
  const std::vector<std::vector<int>> f{{0, 1, 5}, {1, 2, 5}, {2, 3, 5}, {3, 4, 5}, {4, 0, 5}};
  Mesh m = Mesh::from_index_faces(nd, f);
  const SmtResult r = convert_to_quads(m);
  EXPECT_EQ(r.status, SmtStatus::InvalidInput);
  EXPECT_NE(r.message.find("has 5 segments"), std::string::npos) << r.message;
  EXPECT_EQ(m.n_triangles(), 5);
  EXPECT_EQ(m.n_quads(), 0);
}

// With two side-edge weights the result is one of the two single-weight conversions, post-
// processed once: whether the runs are picked before the post-processing (the default) or
// after it (pick_before_post = false).
TEST(SmtRandom, SideWeightRunsPickOneCompleteRun) {
  for (const bool before : {true, false}) {
    for (std::uint64_t seed = 31; seed < 41; ++seed) {
      SCOPED_TRACE("seed " + std::to_string(seed) + (before ? " pick before post" : " post every run"));
      SmtOptions two;
      two.pick_before_post = before;
      ASSERT_EQ(two.side_length_weights.size(), 2u);
      Mesh m = test::random_trimesh(seed, test::random_tri_family(seed));
      convert_to_quads(m, two);
      const auto got = test::mesh_signature(m);
      int same = 0;
      for (const double w : two.side_length_weights) {
        SmtOptions one = two;
        one.side_length_weights = {w};
        Mesh s = test::random_trimesh(seed, test::random_tri_family(seed));
        convert_to_quads(s, one);
        same += test::mesh_signature(s) == got ? 1 : 0;
      }
      EXPECT_GE(same, 1);
    }
  }
}

// The fast preset keeps the guarantees (all quads, valid, boundary untouched, deterministic)
// and only the options it names: a Level selection stays.
TEST(SmtRandom, FastPresetAllQuadDeterministic) {
  SmtOptions o;
  o.selection = BaseSelection::Level;
  use_fast_preset(o);
  EXPECT_EQ(o.selection, BaseSelection::Level);
  EXPECT_EQ(o.side_length_weights, std::vector<double>{1.5});
  EXPECT_FALSE(o.post_options.optimize);
  SmtOptions fast;
  use_fast_preset(fast);
  const std::uint64_t n = quick() ? 20 : 100;
  for (std::uint64_t seed = 2000; seed < 2000 + n; ++seed) check_case(seed, fast);
  for (std::uint64_t seed = 2000; seed < 2005; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Mesh a = test::random_trimesh(seed, test::random_tri_family(seed));
    Mesh b = test::random_trimesh(seed, test::random_tri_family(seed));
    Mesh c = test::random_trimesh(seed, test::random_tri_family(seed));
    convert_to_quads(a, fast);
    convert_to_quads(b, fast);
    convert_to_quads(c);
    EXPECT_EQ(test::mesh_signature(a), test::mesh_signature(b));
    EXPECT_NE(test::mesh_signature(a), test::mesh_signature(c));  // the preset changes the result
  }
}

}  // namespace
}  // namespace aniquad
