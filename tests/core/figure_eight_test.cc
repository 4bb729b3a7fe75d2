#include "core/figure_eight.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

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

// Position(s) finds its segment by a walk from a table of stretches; the answer is the segment a
// binary search over the arc lengths gives, to the bit, at every vertex and between them.
TEST(FigureEight, PositionIsOnTheSegmentABinarySearchFinds) {
  for (const PathShape shape : {PathShape::kLemniscate, PathShape::kRacetrack}) {
    for (const int samples : {16, 720, FigureEightPath::kDefaultSamples}) {
      const FigureEightPath path({shape, Vec3(1, 2, 3), 60, 20, {0.3, 0.2, 0.1}}, samples);
      const std::vector<Vec3>& pts = path.points();
      const size_t n = pts.size();
      std::vector<double> cumulative(n + 1, 0.0);
      for (size_t i = 0; i < n; ++i) cumulative[i + 1] = cumulative[i] + (pts[(i + 1) % n] - pts[i]).norm();
      const auto reference = [&](double s) {
        const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), s);
        const size_t i =
            static_cast<size_t>(std::clamp(static_cast<int>(it - cumulative.begin()) - 1, 0, static_cast<int>(n) - 1));
        const double seg = cumulative[i + 1] - cumulative[i];
        const double frac = seg > 0 ? (s - cumulative[i]) / seg : 0.0;
        return Vec3(pts[i] + frac * (pts[(i + 1) % n] - pts[i]));
      };
      std::vector<double> queries;
      for (size_t i = 0; i < n; ++i) {
        queries.push_back(cumulative[i]);
        queries.push_back(std::nextafter(cumulative[i], 0.0));
        queries.push_back((cumulative[i] + cumulative[i + 1]) / 2);
      }
      for (int k = 0; k < 1000; ++k) queries.push_back(path.length() * k / 1000.0);
      for (const double s : queries) ASSERT_EQ(path.Position(s), reference(s)) << "s = " << s;
    }
  }
}

TEST(FigureEight, TiltedPlaneKeepsShape) {
  const FigureEightParams p{PathShape::kLemniscate, Vec3(0, 0, 10), 50, 20, {0.4, 0.3, -0.2}};
  const FigureEightPath path(p);
  const Vec3 n = path.R_plane().col(2);
  for (const Vec3& q : path.points()) EXPECT_NEAR((q - p.center).dot(n), 0, 1e-9);
}

}  // namespace
}  // namespace interceptor
