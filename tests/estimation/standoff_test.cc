#include "estimation/standoff.h"

#include <gtest/gtest.h>

namespace interceptor {
namespace {

TEST(Standoff, PointsLieOnStraightStretchesFacingTheOncomingTarget) {
  const FigureEightPath path({PathShape::kRacetrack, Vec3(0, 0, 10), 60, 20, {}});
  const auto pts = PlanStandoffs(path, 0.0, 7.0, Vec3(0, 0, 2));
  ASSERT_FALSE(pts.empty());
  for (const auto& p : pts) {
    EXPECT_LT(p.curvature, 0.05);
    EXPECT_NEAR(p.p_W.z(), 10 - 1.5, 1e-9);  // at the ball's height
    // Facing against the target's direction of travel there: head-on.
    EXPECT_LT(p.facing_W.dot(path.Tangent(p.s)), -0.9);
    EXPECT_NEAR(p.time_to_go, std::fmod(p.s - 0.0 + path.length(), path.length()) / 7.0, 1e-9);
  }
  // Sorted: the first is feasible and the soonest of the feasible ones.
  EXPECT_TRUE(pts.front().feasible);
  for (size_t i = 1; i < pts.size(); ++i)
    if (pts[i].feasible) {
      EXPECT_GE(pts[i].time_to_go, pts.front().time_to_go);
    }
}

TEST(Standoff, ArcsHaveTheirRadiusCurvature) {
  const FigureEightPath path({PathShape::kRacetrack, Vec3::Zero(), 60, 20, {}});
  // Find a point on an arc: the curvature is 1 / 10 m.
  double max_k = 0;
  for (double s = 0; s < path.length(); s += 1) max_k = std::max(max_k, PathCurvature(path, s));
  EXPECT_NEAR(max_k, 0.1, 0.01);
}

TEST(Standoff, NoPointNearTheCrossingNorAtTheEndOfACurve) {
  // The lemniscate is straightest at its crossing, where the other leg passes through.
  const FigureEightPath path({PathShape::kLemniscate, Vec3(0, 0, 10), 50, 20, {}});
  StandoffParams prm;
  const auto pts = PlanStandoffs(path, 0.0, 7.0, Vec3(0, 0, 8.5), prm);
  ASSERT_FALSE(pts.empty());
  for (const auto& p : pts) {
    // Clear of the crossing at the centre (the other leg passes through it)...
    EXPECT_GT((p.p_W - Vec3(0, 0, 8.5)).head<2>().norm(), prm.clearance - 0.5);
    // ... and the target has flown straight for the run-in before it.
    for (double back = 1; back <= prm.run_in; back += 1) EXPECT_LE(PathCurvature(path, p.s - back), prm.max_curvature);
  }
}

// The selector keeps its point over replans while the planner still offers it, replans once a
// second at most, and chooses again once the point is dropped.
TEST(StandoffSelector, KeepsItsPointReplansOnceASecondAndChoosesAgainWhenDropped) {
  const FigureEightPath path({PathShape::kRacetrack, Vec3(0, 0, 10), 60, 20, {}});
  StandoffSelector sel(1.0);
  EXPECT_FALSE(sel.has_point());
  const Vec3 me(0, 0, 2);
  ASSERT_TRUE(sel.Update(0.0, path, PathMotion{0, 1, 7}, me, {}));
  const StandoffPoint first = sel.point();
  EXPECT_TRUE(first.feasible);
  // 0.5 s on: no replan.
  EXPECT_FALSE(sel.Update(0.5, path, PathMotion{3.5, 1, 7}, me, {}));
  EXPECT_EQ(sel.point().time_to_go, first.time_to_go);
  // 1.5 s on: replanned, the same point, its time to go updated.
  EXPECT_FALSE(sel.Update(1.5, path, PathMotion{10.5, 1, 7}, me, {}));
  EXPECT_NEAR(sel.point().s, first.s, 1e-9);
  EXPECT_NEAR(sel.point().time_to_go, first.time_to_go - 1.5, 1e-9);
  // Dropped: chosen again at once.
  sel.Drop();
  EXPECT_FALSE(sel.has_point());
  EXPECT_TRUE(sel.Update(1.6, path, PathMotion{11.2, 1, 7}, me, {}));
  EXPECT_TRUE(sel.has_point());
}

}  // namespace
}  // namespace interceptor
