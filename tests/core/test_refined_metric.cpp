#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesher/core/metric.hpp"
#include "mesher/core/refined_metric.hpp"

namespace aniquad {
namespace {

// An anisotropic constant field: sizes 0.1, 0.4, 0.2 along x, y, z.
class ConstantField final : public MetricField {
 public:
  [[nodiscard]] Mat3 at(const Vec3& /*x*/) const override {
    return metric::from_sizes(Mat3::Identity(), Vec3(0.1, 0.4, 0.2));
  }
  [[nodiscard]] std::string describe() const override { return "constant"; }
};

TEST(RefinedNear, ScaleIsAPlateauGradedToOneAtTwiceTheRadius) {
  const ConstantField base;
  const RefinedNear f(base, {{Vec3(0, 0, 0), 1.0, 3.0}});
  EXPECT_DOUBLE_EQ(f.scale(Vec3(0, 0, 0)), 3.0);
  EXPECT_DOUBLE_EQ(f.scale(Vec3(0.99, 0, 0)), 3.0);
  EXPECT_NEAR(f.scale(Vec3(0, 1.5, 0)), 2.0, 1e-12);  // halfway down the ramp
  EXPECT_DOUBLE_EQ(f.scale(Vec3(0, 0, 2.0)), 1.0);
  EXPECT_DOUBLE_EQ(f.scale(Vec3(5, 5, 5)), 1.0);
}

TEST(RefinedNear, MetricIsTheBaseScaledBySquareAndKeepsItsAxes) {
  const ConstantField base;
  const RefinedNear f(base, {{Vec3(1, 0, 0), 0.5, 2.0}});
  const Mat3 m = f.at(Vec3(1, 0, 0));
  EXPECT_TRUE(m.isApprox(base.at(Vec3(1, 0, 0)) * 4.0));
  EXPECT_NEAR(smallest_size(m), 0.05, 1e-12);  // 0.1 halved
  EXPECT_TRUE(f.at(Vec3(9, 0, 0)).isApprox(base.at(Vec3(9, 0, 0))));
}

TEST(RefinedNear, OverlappingSpotsTakeTheLargestScaleNotTheProduct) {
  const ConstantField base;
  const RefinedNear f(base, {{Vec3(0, 0, 0), 1.0, 2.0}, {Vec3(0.5, 0, 0), 1.0, 4.0}});
  EXPECT_DOUBLE_EQ(f.scale(Vec3(0.25, 0, 0)), 4.0);
  EXPECT_EQ(f.spots().size(), 2U);
}

TEST(RefinedNear, DescribeNamesTheLargestFactorAndTheSpotCount) {
  const ConstantField base;
  const RefinedNear f(base, {{Vec3(0, 0, 0), 1.0, 2.0}, {Vec3(3, 0, 0), 1.0, 4.0}});
  EXPECT_EQ(f.describe(), "constant, sizes divided by up to 4 near 2 points (surface repair)");
}

TEST(RefinedNear, RejectsBadSpots) {
  const ConstantField base;
  EXPECT_THROW(RefinedNear(base, {{Vec3(0, 0, 0), 0.0, 2.0}}), std::invalid_argument);
  EXPECT_THROW(RefinedNear(base, {{Vec3(0, 0, 0), 1.0, 0.5}}), std::invalid_argument);
  EXPECT_THROW(RefinedNear(base, {{Vec3(NAN, 0, 0), 1.0, 2.0}}), std::invalid_argument);
}

TEST(SmallestSize, IsTheSmallestOfTheSizes) {
  EXPECT_NEAR(smallest_size(metric::from_sizes(Mat3::Identity(), Vec3(0.3, 0.02, 1.0))), 0.02, 1e-12);
  EXPECT_NEAR(smallest_size(metric::isotropic(0.7)), 0.7, 1e-12);
}

}  // namespace
}  // namespace aniquad
