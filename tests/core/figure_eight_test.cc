#include "core/figure_eight.h"

#include <gtest/gtest.h>

#include <numbers>

namespace interceptor {
namespace {

TEST(FigureEight, LemniscateIsBoundedByLengthAndWidth) {
  const FigureEightPath path({PathShape::kLemniscate, Vec3(0, 0, 10), 50, 20, {}});
  double xmax = 0, ymax = 0;
  for (const Vec3& p : path.points()) {
    xmax = std::max(xmax, std::abs(p.x()));
    ymax = std::max(ymax, std::abs(p.y()));
    EXPECT_DOUBLE_EQ(p.z(), 10);
  }
  EXPECT_NEAR(xmax, 25, 1e-6);
  EXPECT_NEAR(ymax, 10, 1e-3);
  EXPECT_NEAR(path.DistanceTo(Vec3(0, 0, 10)), 0, 1e-6);  // the eight crosses its centre
}

TEST(FigureEight, RacetrackHasArcsOfHalfWidthAndStraightLegs) {
  const double L = 85, W = 31;  // CTU-MRS's simulated eight: arcs of 15.5 m radius, 85 m long
  const FigureEightPath path({PathShape::kRacetrack, Vec3::Zero(), L, W, {}});
  const double r = W / 2, c = L / 2 - r;
  const double alpha = std::asin(r / c), d = std::sqrt(c * c - r * r);
  const double expected = 4 * d + 2 * r * (std::numbers::pi + 2 * alpha);
  EXPECT_NEAR(path.length(), expected, 1e-3 * expected);
  for (const Vec3& p : path.points()) {
    // Every point is on one arc or on one of the two legs through the origin.
    const double arc = std::min(std::abs((p - Vec3(c, 0, 0)).norm() - r), std::abs((p - Vec3(-c, 0, 0)).norm() - r));
    const double leg = std::min(std::abs(p.x() * std::sin(alpha) - p.y() * std::cos(alpha)),
                                std::abs(p.x() * std::sin(alpha) + p.y() * std::cos(alpha)));
    EXPECT_LT(std::min(arc, leg), 1e-6);
  }
}

TEST(FigureEight, RacetrackNeedsRoomForTwoArcs) {
  EXPECT_FALSE(FigureEightInvalidReason({PathShape::kRacetrack, Vec3::Zero(), 30, 20, {}}).empty());
  EXPECT_TRUE(FigureEightInvalidReason({PathShape::kLemniscate, Vec3::Zero(), 30, 20, {}}).empty());
}

TEST(FigureEight, ArcLengthParametrisationIsUniform) {
  const FigureEightPath path({PathShape::kLemniscate, Vec3(1, 2, 3), 40, 16, {0.3, 0.2, 0.1}});
  const double ds = 0.5;
  for (double s = 0; s < path.length(); s += 7.3)
    EXPECT_NEAR((path.Position(s + ds) - path.Position(s)).norm(), ds, 2e-3);
  EXPECT_NEAR((path.Position(path.length() + 3) - path.Position(3)).norm(), 0, 1e-9);  // wraps
  EXPECT_NEAR(path.Tangent(5).norm(), 1, 1e-12);
}

TEST(FigureEight, TiltedPlaneKeepsShape) {
  const FigureEightParams p{PathShape::kLemniscate, Vec3(0, 0, 10), 50, 20, {0.4, 0.3, -0.2}};
  const FigureEightPath path(p);
  const Vec3 n = path.R_plane().col(2);
  for (const Vec3& q : path.points()) EXPECT_NEAR((q - p.center).dot(n), 0, 1e-9);
}

}  // namespace
}  // namespace interceptor
