#include "mission/knowledge.h"

#include <gtest/gtest.h>

#include "core/camera_model.h"

namespace interceptor {
namespace {

// A camera at the origin looking along +z of C; W = C (identity pose): a detection's position is
// range * los.
Detections Frame(double t, const std::vector<Vec3>& uavs_W) {
  Detections d;
  d.t_capture = t;
  for (const Vec3& p : uavs_W) {
    Detection u;
    u.cls = DetectionClass::kUav;
    u.range = p.norm();
    u.los_C = p.normalized();
    d.items.push_back(u);
  }
  return d;
}

TEST(IntruderTrack, ATeammatesDetectionIsNoIntruder) {
  IntruderTrack k;
  k.Absorb(Frame(0.0, {Vec3(10, 0, 0)}), {Vec3(10.5, 0.5, 0)});
  EXPECT_FALSE(k.Fresh(0.0, 2.0));
  // The nearest detection that is not a teammate is taken.
  k.Absorb(Frame(0.1, {Vec3(10, 0, 0), Vec3(20, 0, 0), Vec3(0, 15, 0)}), {Vec3(10, 0, 0)});
  ASSERT_TRUE(k.Fresh(0.1, 2.0));
  EXPECT_NEAR((k.position() - Vec3(0, 15, 0)).norm(), 0, 1e-9);
  EXPECT_FALSE(k.Fresh(2.2, 2.0));
}

TEST(IntruderTrack, VelocityConvergesOnAStraightFlight) {
  IntruderTrack k;
  for (int i = 0; i <= 60; ++i) {
    const double t = i / 30.0;
    k.Absorb(Frame(t, {Vec3(5 + 3 * t, 10, 2)}), {});
  }
  EXPECT_NEAR(k.velocity().x(), 3.0, 0.01);
  EXPECT_NEAR(k.velocity().y(), 0.0, 1e-9);
  // Unseen for longer than the restart, the velocity starts again from zero.
  k.Absorb(Frame(10.0, {Vec3(0, 0, 5)}), {});
  EXPECT_EQ(k.velocity(), Vec3::Zero());
}

TEST(IntruderTrack, IgnoresNonFiniteAndRangelessDetections) {
  IntruderTrack k;
  Detections d = Frame(0.0, {Vec3(5, 0, 0)});
  d.items[0].range = 0;
  k.Absorb(d, {});
  EXPECT_FALSE(k.Fresh(0.0, 2.0));
}

// One ball detection at p_W in a camera at the origin looking along +z (W = C), captured at t.
Detections BallFrame(double t, const Vec3& p_W) {
  Detections d;
  d.t_capture = t;
  d.K = CameraIntrinsics::FromHorizontalFov(1280, 720, 1.2);
  Detection b;
  b.cls = DetectionClass::kBall;
  b.center_px = *ProjectToPixel(d.K, p_W);
  b.range = p_W.norm();
  b.los_C = p_W.normalized();
  b.radius_px = 10;
  d.items.push_back(b);
  return d;
}

// Two cameras see a ball flying straight at 4 m/s; the second one's frames arrive 0.1 s late,
// interleaved with the first one's. Fused in arrival order as if each were new, the late frames
// pulled the estimate back and the speed came out near half (2.2 for 3.9 m/s in a mission).
TEST(BallEstimate, LateFramesOfASecondCameraDoNotDragTheSpeedDown) {
  Knowledge k;
  const auto ball = [](double t) { return Vec3(-10 + 4 * t, 0, 12); };
  for (int i = 0; i <= 300; ++i) {
    const double t = i / 30.0;
    AbsorbDetections(k, BallFrame(t, ball(t)), Vec3::Zero(), true);
    if (i % 3 == 0 && t >= 0.1) AbsorbDetections(k, BallFrame(t - 0.1, ball(t - 0.1)), Vec3::Zero(), true);
  }
  EXPECT_NEAR(k.ball_ekf.state()(3), 4.0, 0.2);
  EXPECT_NEAR(k.ball_speed_estimate, 4.0, 0.3);
  EXPECT_NEAR((k.ball_ekf.position() - ball(10.0)).norm(), 0, 0.3);
  EXPECT_GT(k.ball_out_of_sequence, 90);
}

// A filter started from a fix with a poor range gated out the ball for good: seen for a fifth of a second at a time, it never
// got a track. After a few rejections in a row it starts again; on a known path, going a known
// way round, it starts with the path's heading.
TEST(BallEstimate, AFilterThatKeepsRejectingTheBallStartsAgainFromThePath) {
  FigureEightParams eight;
  eight.shape = PathShape::kRacetrack;
  eight.length = 56;
  eight.width = 20;
  eight.center = Vec3(0, 0, 12);
  const FigureEightPath path(eight);
  Knowledge k;
  std::vector<Vec3> track;
  for (double t = 0; t < 30; t += 0.1) track.push_back(path.Position(7.0 * t));
  PathFit fit;
  fit.good = true;
  fit.params = eight;
  AdoptPathFit(k, fit, track);
  ASSERT_EQ(k.ball_phase.direction(), 1);
  k.ball_speed_estimate = 7.0;
  // A first fix with its range a quarter short, then the ball where it is.
  const double s0 = 20;
  AbsorbDetections(k, BallFrame(0.0, 0.75 * path.Position(s0)), Vec3::Zero(), true);
  for (int i = 1; i < 8; ++i) {
    const double t = 0.04 * i;
    AbsorbDetections(k, BallFrame(t, path.Position(s0 + 7.0 * t)), Vec3::Zero(), true);
  }
  EXPECT_EQ(k.last_ball_seen, 0.28);
  EXPECT_LT((k.ball_ekf.position() - path.Position(s0 + 7.0 * 0.28)).norm(), 1.0);  // the range: 8 % of 20 m
  EXPECT_GT(k.ball_ekf.velocity().dot(path.Tangent(s0 + 7.0 * 0.28)), 5.0);
}

// After the last sighting the ball (and its drone) is carried on: along the fitted path at the
// estimated speed when the fit is good, by the motion model for a few seconds when there is none.
TEST(BallEstimate, IsPredictedAlongThePathOrByTheModelForAFewSeconds) {
  FigureEightParams eight;
  eight.length = 14;
  eight.width = 6;
  eight.center = Vec3(0, 0, 12);
  const FigureEightPath path(eight);
  constexpr double kSpeed = 2.0;
  Knowledge k;
  double t = 0;
  for (; t <= 12.0; t += 1.0 / 30) AbsorbDetections(k, BallFrame(t, path.Position(kSpeed * t)), Vec3::Zero(), true);
  const double t_last = k.ball_ekf_t;
  Vec3 p, v;
  // No path yet: the motion model, close to the truth a second on, and silent after its horizon.
  ASSERT_TRUE(PredictBall(k, t_last + 1.0, p, v));
  EXPECT_LT((p - path.Position(kSpeed * (t_last + 1.0))).norm(), 0.6);
  EXPECT_FALSE(PredictBall(k, t_last + 6.0, p, v));
  // A good fit: along the path, twenty seconds on.
  k.path.emplace(eight);
  k.fit.good = true;
  ASSERT_TRUE(PredictBall(k, t_last + 20.0, p, v));
  EXPECT_LT((p - path.Position(kSpeed * (t_last + 20.0))).norm(), 1.5);
  EXPECT_NEAR(v.norm(), kSpeed, 0.2);
  EXPECT_GT(v.dot(path.Tangent(kSpeed * (t_last + 20.0))), 0);
}

// After a grab the filter follows the ball into the basket; the drone flies on from where the
// ball last was clear of this vehicle. A ball knocked off its tether stood still in the filter
// while the drone flew on (seed 80162).
TEST(DroneEstimate, IsTheBallsLastStateClearOfTheBasket) {
  FigureEightParams eight;
  eight.length = 30;
  eight.width = 10;
  eight.center = Vec3(0, 0, 10);
  const FigureEightPath path(eight);
  constexpr double kSpeed = 3.0;
  Knowledge k;
  const Vec3 p_uav_W = path.Position(kSpeed * 6.0) + Vec3(0.5, 0, 0);  // where the ball meets the basket
  double t = 0;
  for (; t < 6.0; t += 1.0 / 30) AbsorbDetections(k, BallFrame(t, path.Position(kSpeed * t)), p_uav_W, true);
  ASSERT_TRUE(k.ball_clear.has_value());
  const double t_clear = k.ball_clear->t;
  // In the basket for two seconds: the filter stops there, the fix stays.
  for (; t < 8.0; t += 1.0 / 30) AbsorbDetections(k, BallFrame(t, p_uav_W + Vec3(-0.5, 0, 0)), p_uav_W, true);
  EXPECT_EQ(k.ball_clear->t, t_clear);
  EXPECT_LT(t_clear, 6.0 - 1.0 / kSpeed);
  Vec3 ball, drone, v;
  ASSERT_TRUE(PredictBall(k, 9.0, ball, v));
  EXPECT_LT((ball - p_uav_W).norm(), 1.0);
  // By the motion model a second and a half on, then along the fitted path.
  ASSERT_TRUE(PredictDrone(k, 7.5, drone, v));
  EXPECT_LT((drone - path.Position(kSpeed * 7.5)).norm(), 1.0);
  k.path.emplace(eight);
  k.fit.good = true;
  ASSERT_TRUE(PredictDrone(k, 20.0, drone, v));
  EXPECT_LT((drone - path.Position(kSpeed * 20.0)).norm(), 1.5);
  EXPECT_GT(v.dot(path.Tangent(kSpeed * 20.0)), 0.8 * kSpeed);
}

TEST(BalloonRecords, ATeammatesPopMarksTheNearestRecordOfThatBalloonOnly) {
  Knowledge k;
  BalloonRecord far;  // seen from 20 m: its estimate may be 3.5 m off
  far.p_W = Vec3(10, 0, 2);
  far.nearest_range = 20;
  BalloonRecord other;  // another balloon, 6 m on
  other.p_W = Vec3(16, 0, 2);
  other.nearest_range = 20;
  k.balloons = {far, other};
  EXPECT_FALSE(MarkPoppedByTeam(k, Vec3(30, 0, 2)));
  EXPECT_TRUE(MarkPoppedByTeam(k, Vec3(12.5, 0.5, 2)));
  EXPECT_TRUE(k.balloons[0].popped);
  EXPECT_FALSE(k.balloons[1].popped);
  EXPECT_EQ(k.popped, 0);  // not this vehicle's own pop
}

TEST(BalloonTally, EstimatesOfOneBalloonCountOnce) {
  BalloonTally t;
  t.Add(Vec3(0, 0, 2));
  t.Add(Vec3(1.0, 0.5, 2));  // the same balloon, seen from elsewhere
  t.Add(Vec3(6, 0, 2));
  EXPECT_EQ(t.count(), 2);
}

}  // namespace
}  // namespace interceptor
