#include "guidance/los_laws.h"

#include <gtest/gtest.h>

#include <numbers>

#include "core/units.h"

namespace interceptor {
namespace {

const CameraIntrinsics K = CameraIntrinsics::FromHorizontalFov(1280, 720, 70 * std::numbers::pi / 180);
// A forward-looking camera on a vehicle with yaw 0: C z = W x.
const Mat3 R_WC = R_BodyFromOpticalForward();

TEST(TrackingLaw, DeadAheadBeyondTheTrackingDistanceApproaches) {
  TrackingLaw law;  // D_track 8 m
  const GuidanceCommand c = law.Update(Vec2(K.cx, K.cy), 12.0, K, R_WC, 0.0, 0.05);
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.v_W.x(), 0.6 * 4.0, 1e-9);  // attract gain x (12 - 8)
  EXPECT_NEAR(c.v_W.y(), 0, 1e-9);
  EXPECT_NEAR(c.yaw_rate, 0, 1e-9);
}

TEST(TrackingLaw, InsideTheTrackingDistanceBacksOff) {
  TrackingLaw law;
  const GuidanceCommand c = law.Update(Vec2(K.cx, K.cy), 5.0, K, R_WC, 0.0, 0.05);
  EXPECT_NEAR(c.v_W.x(), -1.0 * 3.0, 1e-9);  // repulse gain x (5 - 8)
  EXPECT_NEAR(law.PotentialSpeed(8.0), 0, 1e-12);
}

TEST(TrackingLaw, OffAxisTurnsTowardTheTarget) {
  TrackingLaw law;
  // A target right of centre and above: the LOS has -y (right) and +z (up) in W.
  const GuidanceCommand c = law.Update(Vec2(K.cx + 200, K.cy - 100), 20.0, K, R_WC, 0.0, 0.05);
  EXPECT_GT(c.v_W.x(), 0);
  EXPECT_LT(c.v_W.y(), 0);
  EXPECT_GT(c.v_W.z(), 0);
  EXPECT_LT(c.yaw_rate, 0);  // turn right (clockwise seen from above)
  const double expected_yaw = std::atan2(-200.0, K.fx);
  EXPECT_NEAR(c.yaw_rate, std::max(-1.5, 1.8 * expected_yaw), 1e-6);
}

TEST(TrackingLaw, FromTheHoverSpeedsUpNoFasterThanThePitchThatKeepsTheTargetInView) {
  TrackingLaw law;
  // The target level, dead ahead: a 43-degree view leaves 21.5 - 3.4 (margin) degrees of pitch.
  const double half = K.VerticalFov() / 2;
  const double a = kGravity * std::tan(half - 0.06);
  EXPECT_NEAR(law.ViewLimits(0.0, half).accel, a, 1e-9);
  EXPECT_NEAR(a, 3.2, 0.05);
  law.Reset(Vec3::Zero());
  // The 4 m/s feed-forward asks for 4 m/s at once; the first 0.05 s gives a x 0.05.
  GuidanceCommand c = law.Update(Vec2(K.cx, K.cy), 8.0, K, R_WC, 0.0, 0.05, 4.0);
  EXPECT_NEAR(c.v_W.x(), a * 0.05, 1e-9);
  for (int i = 0; i < 40; ++i) c = law.Update(Vec2(K.cx, K.cy), 8.0, K, R_WC, 0.0, 0.05, 4.0);
  EXPECT_NEAR(c.v_W.x(), 4.0, 1e-9);  // 2 s later it has reached the law's speed
  // Slowing down pitches the nose up, which moves the target down the view: the same room.
  c = law.Update(Vec2(K.cx, K.cy), 2.0, K, R_WC, 0.0, 0.05, 0.0);
  EXPECT_NEAR(c.v_W.x(), 4.0 - a * 0.05, 1e-9);
}

TEST(TrackingLaw, ATargetHighInTheViewLeavesLittleRoomToSpeedUpAndMoreToSlowDown) {
  TrackingLaw law;
  const double half = K.VerticalFov() / 2;
  const TrackingLaw::ViewAccel high = law.ViewLimits(0.15, half);
  EXPECT_NEAR(high.accel, kGravity * std::tan(half - 0.06 - 0.15), 1e-9);
  EXPECT_NEAR(high.brake, kGravity * std::tan(half - 0.06 + 0.15), 1e-9);
  // A camera mounted 0.1 rad below body x has the level target 0.1 rad nearer its top already.
  TrackingParams tilted;
  tilted.camera_tilt_down = 0.1;
  EXPECT_NEAR(TrackingLaw(tilted).ViewLimits(0.0, half).accel, kGravity * std::tan(half - 0.06 - 0.1), 1e-9);
  // Above the view's reach the forward change falls to its floor, not to zero.
  EXPECT_NEAR(law.ViewLimits(0.8, half).accel, law.params().min_view_accel, 1e-9);
  // Sideways the command is not limited: the roll moves the target across the wider view.
  law.Reset(Vec3::Zero());
  const GuidanceCommand c = law.Update(Vec2(K.cx - 400, K.cy), 20.0, K, R_WC, 0.0, 0.05);
  const GuidanceCommand free = TrackingLaw().Update(Vec2(K.cx - 400, K.cy), 20.0, K, R_WC, 0.0, 0.05);
  EXPECT_NEAR(c.v_W.y(), free.v_W.y(), 1e-9);
  EXPECT_LT(c.v_W.x(), free.v_W.x());
}

TEST(YawRateLaw, TargetBehindSaturatesTheShortWayRound) {
  YawRateLaw yaw(2.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(yaw.Update(3.0, 0.0, 0.05), 1.0);
  EXPECT_DOUBLE_EQ(yaw.Update(-3.0, 0.0, 0.05), -1.0);
  EXPECT_NEAR(yaw.Update(std::numbers::pi - 0.1, -std::numbers::pi + 0.1, 0.05), -0.4, 1e-9);  // wraps
}

TEST(PursuitLaw, FliesTheLosAtTargetSpeedPlusExcess) {
  PursuitLaw law;  // excess 1.5
  const GuidanceCommand c = law.Update(Vec2(K.cx, K.cy), 10, 2.0, K, R_WC, 0.0, 0.05);
  EXPECT_NEAR(c.v_W.norm(), 3.5, 1e-9);
  EXPECT_NEAR(c.v_W.x(), 3.5, 1e-9);
  EXPECT_FALSE(law.pushing());
  // The ball fills the view: the terminal push adds speed.
  const GuidanceCommand p = law.Update(Vec2(K.cx, K.cy), 200, 2.0, K, R_WC, 0.0, 0.05);
  EXPECT_TRUE(law.pushing());
  EXPECT_NEAR(p.v_W.norm(), 4.5, 1e-9);
  // Off-axis: the velocity is along the pixel's ray.
  const GuidanceCommand o = law.Update(Vec2(K.cx - 300, K.cy), 10, 2.0, K, R_WC, 0.0, 0.05);
  EXPECT_NEAR(o.v_W.normalized().dot(R_WC * PixelRay(K, Vec2(K.cx - 300, K.cy))), 1, 1e-12);
  EXPECT_GT(o.yaw_rate, 0);
}

TEST(GuidanceLaws, RejectNonFiniteInput) {
  TrackingLaw t;
  PursuitLaw p;
  EXPECT_FALSE(t.Update(Vec2(NAN, 1), 5, K, R_WC, 0, 0.05).valid);
  EXPECT_FALSE(t.Update(Vec2(1, 1), -1, K, R_WC, 0, 0.05).valid);
  EXPECT_FALSE(p.Update(Vec2(1, 1), 5, NAN, K, R_WC, 0, 0.05).valid);
}

TEST(BalloonPassTest, SignChangeOnceTheBalloonIsBehind) {
  const Vec3 registered(0, 0, 2), balloon(10, 0, 2);
  BalloonPassTest test(registered, balloon);
  EXPECT_FALSE(test.Update(Vec3(0, 0, 2)));
  EXPECT_FALSE(test.Update(Vec3(5, 0, 2)));
  EXPECT_LT(test.last_dot(), 0);
  EXPECT_FALSE(test.Update(Vec3(9.5, 0.2, 2)));
  EXPECT_TRUE(test.Update(Vec3(11, 0.2, 2)));
}

TEST(NearestFirst, PicksTheClosestNotDone) {
  const std::vector<Vec3> b{Vec3(10, 0, 0), Vec3(3, 0, 0), Vec3(-5, 0, 0)};
  EXPECT_EQ(NearestFirst(Vec3::Zero(), b, {false, false, false}), 1);
  EXPECT_EQ(NearestFirst(Vec3::Zero(), b, {false, true, false}), 2);
  EXPECT_EQ(NearestFirst(Vec3::Zero(), b, {true, true, true}), -1);
}

}  // namespace
}  // namespace interceptor
