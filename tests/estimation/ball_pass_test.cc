// The ball's pass through a stand-off point: which UAV is its drone, where it passed on earlier
// laps, and the predicted crossing of the point's plane from fixes on the straight before it.
#include "estimation/ball_pass.h"

#include <gtest/gtest.h>

#include <vector>

namespace interceptor {
namespace {

TEST(TetheredAbove, TheDroneWithinTheTethersLengthAcrossTheLineOfSight) {
  const Vec3 camera(0, 0, 5), ball(10, 0, 5);
  EXPECT_TRUE(TetheredAbove(ball + Vec3(0, 0, 1.5), ball, camera, 1.5));
  EXPECT_TRUE(TetheredAbove(ball + Vec3(0, 1.0, 1.0), ball, camera, 1.5));   // swung out sideways
  EXPECT_FALSE(TetheredAbove(ball + Vec3(0, 2.5, 0.5), ball, camera, 1.5));  // too far across
  EXPECT_FALSE(TetheredAbove(ball - Vec3(0, 0, 1.0), ball, camera, 1.5));    // below
}

TEST(LocalOffset, TheMedianOffsetOfTheMeasurementsNearAnArcLength) {
  const FigureEightPath path{FigureEightParams{}};
  std::vector<Vec3> track;
  for (int i = 0; i < 9; ++i) track.push_back(path.Position(10 + 0.1 * i) + Vec3(0, 0, i == 4 ? 5.0 : 0.4));
  EXPECT_NEAR(LocalOffset(path, track, 10.4).z(), 0.4, 1e-6);  // the outlier is not the median
  EXPECT_TRUE(LocalOffset(path, track, 40).isZero());          // nothing measured there
}

// A racetrack with 100 m straights; a stand-off point 20 m into a straight, facing the ball.
struct Straight {
  FigureEightPath path{FigureEightParams{PathShape::kRacetrack, Vec3(0, 0, 10), 140, 20, {}}};
  StandoffPoint point;
  Straight() {
    double s = 0;
    for (double a = 0; a < path.length(); a += 1)
      if (PathCurvature(path, a) < 1e-6 && PathCurvature(path, a - 20) < 1e-6) {
        s = a;
        break;
      }
    point.s = s;
    point.p_W = path.Position(s);
    point.facing_W = -path.Tangent(s);
  }
};

// Fixes of a ball hanging still under a drone that flies the straight at 7 m/s, 25 a second, from
// `from` to `to` metres before the point.
std::vector<TetherFix> StillBallFixes(const Straight& st, double from, double to, double* t_last, double* s_last) {
  std::vector<TetherFix> fixes;
  double t = 0;
  for (double d = from; d >= to; d -= 7.0 * 0.04, t += 0.04) {
    TetherFix f;
    f.t = t;
    f.ball_W = st.path.Position(st.point.s - d);
    f.has_drone = true;
    f.drone_W = f.ball_W + Vec3(0, 0, 1.5);
    fixes.push_back(f);
    *t_last = t;
    *s_last = st.point.s - d;
  }
  return fixes;
}

TEST(BallPassPredictor, KeepsOnlyFixesOnTheRunInNewerThanTheLast) {
  const Straight st;
  BallPassPredictor p(1.5);
  TetherFix f;
  f.t = 1;
  f.ball_W = st.point.p_W + 5 * st.point.facing_W;  // 5 m before the point, on its line
  p.AddFix(st.point, f);
  f.t = 0.5;  // older
  p.AddFix(st.point, f);
  f.t = 2;
  f.ball_W = st.point.p_W - 1 * st.point.facing_W;  // past the point
  p.AddFix(st.point, f);
  f.ball_W = st.point.p_W + 20 * st.point.facing_W;  // farther than 14 m
  p.AddFix(st.point, f);
  f.ball_W = st.point.p_W + 5 * st.point.facing_W + Vec3(0, 0, 4);  // 4 m off the line
  p.AddFix(st.point, f);
  ASSERT_EQ(p.fixes().size(), 1u);
  EXPECT_EQ(p.fixes().front().t, 1);
  p.Reset();
  EXPECT_TRUE(p.fixes().empty());
}

// Hanging still, the ball crosses the point's plane where the path does.
TEST(BallPassPredictor, AStillBallUnderADroneOnTheStraightPassesThroughThePoint) {
  const Straight st;
  BallPassPredictor p(1.5);
  double t_last = 0, s_last = 0;
  for (const TetherFix& f : StillBallFixes(st, 12, 6, &t_last, &s_last)) p.AddFix(st.point, f);
  const PathMotion ball{s_last, 1, 7};
  const auto pass = p.Pass(t_last, st.path, ball, st.point);
  ASSERT_TRUE(pass.has_value());
  EXPECT_NEAR((*pass - st.point.p_W).norm(), 0, 0.1);
  // Stale fixes: the smoothed pass while it is fresh (0.5 s), then none.
  EXPECT_TRUE(p.Pass(t_last + 0.4, st.path, ball, st.point).has_value());
  EXPECT_FALSE(p.Pass(t_last + 1.0, st.path, ball, st.point).has_value());
}

TEST(BallPassPredictor, NothingWithoutFixes) {
  const Straight st;
  BallPassPredictor p(1.5);
  EXPECT_FALSE(p.Pass(0, st.path, PathMotion{}, st.point).has_value());
}

}  // namespace
}  // namespace interceptor
