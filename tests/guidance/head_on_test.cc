// The head-on engagement's guidance against hand-worked cases.
#include "guidance/head_on.h"

#include <gtest/gtest.h>

#include <cmath>

namespace interceptor {
namespace {

// With a 90 % rise time of ln 10 s the lag's time constant is 1 s. From rest, 1 m to go in 1 s:
// k = 1 - 1/e and v = 1 / (1 - k) = e; the lagged response v (1 - exp(-t)) integrates over the
// second to v / e = 1 m.
TEST(LagCompensatedVelocity, FromRestArrivesThroughTheLagInTheTimeToGo) {
  const Vec3 v = LagCompensatedVelocity(Vec3(1, 0, 0), Vec3::Zero(), std::log(10.0), 1.0, 0.15, 10.0);
  EXPECT_NEAR(v.x(), std::exp(1.0), 1e-12);
  EXPECT_NEAR(v.y(), 0, 1e-12);
  // Simulated through the lag: there at T.
  double x = 0, u = 0;
  const double dt = 1e-5;
  for (double t = 0; t < 1.0 - 1e-12; t += dt) {
    u += (v.x() - u) * dt;
    x += u * dt;
  }
  EXPECT_NEAR(x, 1.0, 1e-3);
}

TEST(LagCompensatedVelocity, CappedAtTheMaximumSpeedAndTheMinimumLead) {
  EXPECT_NEAR(LagCompensatedVelocity(Vec3(10, 0, 0), Vec3::Zero(), 1.0, 0.5, 0.15, 4.0).norm(), 4.0, 1e-12);
  // No time to go: computed over the minimum lead.
  EXPECT_EQ(LagCompensatedVelocity(Vec3(0.1, 0, 0), Vec3::Zero(), 1.0, 0.0, 0.15, 100.0),
            LagCompensatedVelocity(Vec3(0.1, 0, 0), Vec3::Zero(), 1.0, 0.15, 0.15, 100.0));
}

// The ball 20 m into a straight, coming along it at 7 m/s; the vehicle 14 m ahead of it on its way.
TEST(StepAsideFromBall, SidewaysAwayFromTheBallsWayOnlyWhenItWouldMeetIt) {
  const FigureEightPath path({PathShape::kRacetrack, Vec3(0, 0, 10), 200, 40, {}});
  double s = 0;
  for (double a = 0; a < path.length(); a += 0.5)
    if (std::abs(path.Tangent(a).dot(path.Tangent(a + 40)) - 1) < 1e-9 &&
        std::abs(path.Tangent(a).dot(path.Tangent(a - 20)) - 1) < 1e-9) {
      s = a;
      break;
    }
  const Vec3 T = path.Tangent(s), N = Vec3::UnitZ().cross(T);
  const PathMotion ball{s, 1, 7};
  const auto aside = StepAsideFromBall(path, ball, path.Position(s) + 14 * T + 1 * N, Vec3::Zero());
  ASSERT_TRUE(aside.has_value());
  EXPECT_NEAR(aside->norm(), 3.0, 1e-9);
  EXPECT_NEAR(aside->dot(T), 0, 1e-6);
  EXPECT_NEAR(aside->dot(N), 3.0, 1e-6);  // away from the ball's way, on the side the vehicle is
  // 10 m to the side: clear.
  EXPECT_FALSE(StepAsideFromBall(path, ball, path.Position(s) + 14 * T + 10 * N, Vec3::Zero()).has_value());
}

// Facing +x (the ball coming down -x): a ball crossing at 1.5 m/s, or a basket 0.5 m across from
// the aim, is given up; along the axis or within the limits it is kept.
TEST(JudgePass, GivesUpABallSwingingAcrossOrABasketOffTheAim) {
  const Vec3 facing = Vec3::UnitX();
  EXPECT_EQ(JudgePass(facing, Vec3(-3, 0.3, 0.5), Vec3(0.1, 0.2, 0.1)), PassVerdict::kStay);
  EXPECT_EQ(JudgePass(facing, Vec3(-3, 1.5, 0), Vec3::Zero()), PassVerdict::kSwingAcross);
  EXPECT_EQ(JudgePass(facing, Vec3(-3, -1.5, 0), Vec3::Zero()), PassVerdict::kSwingAcross);
  EXPECT_EQ(JudgePass(facing, Vec3(-3, 0, 0), Vec3(0.3, -0.5, 0)), PassVerdict::kBasketOffAim);
  // Along the axis and up and down do not count as across.
  EXPECT_EQ(JudgePass(facing, Vec3(-6, 0, 2), Vec3(0.8, 0, 0.3)), PassVerdict::kStay);
}

// Away from the ball's closest approach, horizontally, at the speed asked: a ball passing 0.3 m
// to the vehicle's left (+y) is dodged to the right; one coming dead on, to the left of its way.
TEST(DodgeBall, AwayFromTheLineTheBallFlies) {
  const Vec3 left = DodgeBall(Vec3(3, 0.3, 0.2), Vec3(-3, 0, 0.5), 3.0);
  EXPECT_NEAR(left.x(), 0, 1e-9);
  EXPECT_NEAR(left.y(), -3.0, 1e-9);
  EXPECT_NEAR(left.z(), 0, 1e-12);
  const Vec3 dead_on = DodgeBall(Vec3(3, 0, 0), Vec3(-3, 0, 0), 2.0);
  EXPECT_NEAR(dead_on.y(), -2.0, 1e-9);  // the ball flies -x: its left is -y
  EXPECT_NEAR(dead_on.x(), 0, 1e-9);
  // A ball crossing from the right ahead of the vehicle (at +x, flying +y): dodged back, -x.
  const Vec3 crossing = DodgeBall(Vec3(1.0, -2, 0), Vec3(0, 3, 0), 3.0);
  EXPECT_NEAR(crossing.x(), -3.0, 1e-9);
  EXPECT_NEAR(crossing.y(), 0, 1e-9);
}

}  // namespace
}  // namespace interceptor
