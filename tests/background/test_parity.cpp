#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "mesher/background/background.hpp"
#include "mesher/background/parity.hpp"
#include "tests/support/analytic_models.hpp"

namespace aniquad {
namespace {

/// Segments per patch boundary (a seam counted twice, as it appears twice in the loops).
std::map<int, long> boundary_segments(const CadModel& model, const CurveSet& cs) {
  std::map<int, int> n;
  for (const auto& d : cs.curves) n[d.curve] = d.n_segments();
  std::map<int, long> out;
  for (const auto& p : model.patches)
    for (const auto& loop : p.loops)
      for (const auto& u : loop) out[p.tag] += n.at(u.curve);
  return out;
}

/// A metric whose size grows along x: h(x) = h0 (1 + g x).
std::shared_ptr<MetricField> graded(double h0, double g) {
  return std::make_shared<test::FunctionMetric>(
      [h0, g](const Vec3& x) -> Mat3 {
        const double h = h0 * (1.0 + g * std::abs(x.x()));
        return Mat3::Identity() / (h * h);
      },
      "graded");
}

TEST(Parity, SingleOddLoopGetsExactlyOneSegment) {
  // Left side (h = 0.1): 10 segments, right side (h = 0.2): 5, bottom = top: odd in total.
  const CadModel model = test::unit_square();
  const auto field = graded(0.1, 1.0);
  BackgroundOptions no_parity;
  no_parity.solve_parity = false;
  const CurveSet before = discretise_curves(model, *field, no_parity);
  const CurveSet after = discretise_curves(model, *field);
  const long nb = boundary_segments(model, before).at(1), na = boundary_segments(model, after).at(1);
  ASSERT_EQ(nb % 2, 1) << nb;
  EXPECT_EQ(na, nb + 1);
  ASSERT_EQ(after.parity_added.size(), 1U);
  EXPECT_TRUE(after.parity_exact);
}

TEST(Parity, ChainsRingsHolesAndThreePatchCurvesEndEven) {
  const auto field = graded(0.07, 1.3);
  long total_odd = 0;
  for (const CadModel& model :
       {test::square_chain(3, false), test::square_chain(5, true), test::two_squares(),
        test::rectangle(1.0, 0.7, true), test::three_patch_book()}) {
    SCOPED_TRACE(model.source);
    BackgroundOptions no_parity;
    no_parity.solve_parity = false;
    const auto before = boundary_segments(model, discretise_curves(model, *field, no_parity));
    const CurveSet cs = discretise_curves(model, *field);
    for (const auto& [patch, n] : boundary_segments(model, cs)) EXPECT_EQ(n % 2, 0) << "patch " << patch;
    // Never more curves changed than patches were odd.
    long odd = 0;
    for (const auto& [patch, n] : before) odd += n % 2;
    EXPECT_LE(static_cast<long>(cs.parity_added.size()), odd);
    total_odd += odd;
  }
  EXPECT_GE(total_odd, 3) << "the metric should leave several patches odd before the solve";
}

/// Segments per boundary loop, in patch and loop order.
std::vector<long> loop_segments(const CadModel& model, const CurveSet& cs) {
  std::map<int, int> n;
  for (const auto& d : cs.curves) n[d.curve] = d.n_segments();
  std::vector<long> out;
  for (const auto& p : model.patches)
    for (const auto& loop : p.loops) {
      long k = 0;
      for (const auto& u : loop) k += n.at(u.curve);
      out.push_back(k);
    }
  return out;
}

// The SMT's fronts start from every boundary loop and need each of them even: a holed patch
// whose outer loop and hole are both odd (an even total) gets one more segment on each.
TEST(Parity, EveryLoopOfAHoledPatchEndsEven) {
  const CadModel model = test::rectangle(1.0, 0.7, true);
  BackgroundOptions no_parity;
  no_parity.solve_parity = false;
  int found = 0;
  for (int k = 0; k < 40; ++k) {
    const auto field = graded(0.04 + 0.002 * k, 1.3);
    const std::vector<long> before = loop_segments(model, discretise_curves(model, *field, no_parity));
    ASSERT_EQ(before.size(), 2U);
    if (before[0] % 2 == 0 || before[1] % 2 == 0) continue;  // want both odd
    ++found;
    const CurveSet cs = discretise_curves(model, *field);
    const std::vector<long> after = loop_segments(model, cs);
    SCOPED_TRACE("h0 index " + std::to_string(k));
    EXPECT_EQ(after[0] % 2, 0);
    EXPECT_EQ(after[1] % 2, 0);
    EXPECT_EQ(cs.parity_added.size(), 2U);  // one per loop: they share no curve
  }
  EXPECT_GE(found, 3) << "the sizes should leave both loops odd several times";
}

TEST(Parity, ThreePatchCurveFixesAllThreeAtOnce) {
  // Each page: bottom, outer, top, spine. Make every page odd with only the spine's count.
  ParityProblem pb;
  pb.curve_tags = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  pb.cost = {0.1, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  pb.patch_tags = {1, 2, 3};
  pb.patch_curves = {{0, 1, 2, 3}, {0, 4, 5, 6}, {0, 7, 8, 9}};
  pb.patch_odd = {true, true, true};
  const ParityResult r = solve_parity(pb);
  EXPECT_EQ(r.add, std::vector<int>{0});  // the spine alone fixes all three
  pb.cost[0] = 2.0;                       // now three separate curves are cheaper
  const ParityResult r2 = solve_parity(pb);
  EXPECT_EQ(r2.add, (std::vector<int>{1, 4, 7}));  // cheapest per page, ties to the lower tag
}

TEST(Parity, MinimalAgainstBruteForce) {
  for (unsigned seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    const int P = 1 + static_cast<int>(rng() % 6), C = 1 + static_cast<int>(rng() % 12);
    ParityProblem pb;
    for (int c = 0; c < C; ++c) {
      pb.curve_tags.push_back(100 - c);  // tags not in column order
      pb.cost.push_back(0.01 * static_cast<double>(rng() % 100));
    }
    std::vector<std::uint32_t> rows(static_cast<std::size_t>(P), 0);
    for (int p = 0; p < P; ++p) {
      pb.patch_tags.push_back(p + 1);
      std::vector<int> cs;
      for (int c = 0; c < C; ++c)
        if (rng() % 3 == 0) {
          cs.push_back(c);
          rows[p] |= 1U << c;
        }
      pb.patch_curves.push_back(cs);
      pb.patch_odd.push_back(rng() % 2 == 1 && !cs.empty());
    }
    double best = INFINITY;
    for (std::uint32_t x = 0; x < (1U << C); ++x) {
      bool ok = true;
      for (int p = 0; p < P && ok; ++p) ok = (std::popcount(rows[p] & x) % 2 == 1) == pb.patch_odd[p];
      if (!ok) continue;
      double cost = 0;
      for (int c = 0; c < C; ++c) cost += (x >> c & 1U) ? pb.cost[c] : 0.0;
      best = std::min(best, cost);
    }
    if (!std::isfinite(best)) {
      EXPECT_THROW((void)solve_parity(pb), std::runtime_error);
      continue;
    }
    const ParityResult r = solve_parity(pb);
    EXPECT_TRUE(r.exact);
    EXPECT_NEAR(r.cost, best, 1e-9);
    std::uint32_t x = 0;
    for (int c : r.add) x |= 1U << c;
    for (int p = 0; p < P; ++p)
      EXPECT_EQ(std::popcount(rows[p] & x) % 2 == 1, pb.patch_odd[p]) << "patch " << p;
  }
}

TEST(Parity, GreedyAboveTheEnumerationLimit) {
  ParityProblem pb;
  const int C = 40;
  for (int c = 0; c < C; ++c) {
    pb.curve_tags.push_back(c + 1);
    pb.cost.push_back(1.0 + 0.01 * ((c * 7) % 13));
  }
  pb.patch_tags = {1, 2};
  std::vector<int> a, b;
  for (int c = 0; c < C; ++c) (c < 25 ? a : b).push_back(c);
  pb.patch_curves = {a, b};
  pb.patch_odd = {true, true};
  const ParityResult r = solve_parity(pb);
  EXPECT_FALSE(r.exact);
  EXPECT_EQ(r.null_dim, C - 2);
  ASSERT_EQ(r.add.size(), 2U);  // one per patch, the cheapest of each
  EXPECT_LT(r.add[0], 25);
  EXPECT_GE(r.add[1], 25);
  EXPECT_NEAR(r.cost, 2.0, 1e-12);
}

TEST(Parity, OddPatchWithOnlySeamsIsAnErrorNamingIt) {
  ParityProblem pb;
  pb.curve_tags = {1, 2};
  pb.cost = {0.1, 0.1};
  pb.patch_tags = {4, 7};
  pb.patch_curves = {{0, 1}, {}};
  pb.patch_odd = {false, true};
  try {
    (void)solve_parity(pb);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("patch 7"), std::string::npos) << e.what();
  }
}

TEST(Parity, SeamCylinderIsAlwaysEvenOnItsSeam) {
  // Bottom and top circles are closed (3 segments at least), the seam counts twice.
  const CadModel model = test::seam_cylinder(1.0, 2.0);
  const auto field = test::isotropic_metric(0.3);
  const CurveSet cs = discretise_curves(model, *field);
  EXPECT_EQ(boundary_segments(model, cs).at(1) % 2, 0);
  for (int tag : cs.parity_added) EXPECT_NE(tag, 3) << "the seam never changes parity";
}

TEST(Parity, OneMoreSegmentCost) {
  EXPECT_NEAR(one_more_segment_cost(10.0, 10), std::abs(10.0 / 11 - 1.0) + 1e-6, 1e-12);
  EXPECT_NEAR(one_more_segment_cost(1.45, 1), 1e-6, 1e-12);  // one more helps: clamped at 0
}

}  // namespace
}  // namespace aniquad
