#include "mission/tasks/grab.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "task_fixture.h"

namespace interceptor {
namespace {

using testing::TaskBench;

// A 3 m/s ball without a fitted path: Algorithm 2's pursuit along the hand camera's line of sight.
struct GrabBench : TaskBench {
  GrabBench() : TaskBench(TaskKind::kGrab) { know.ball_speed_estimate = 3; }
};

// Dead ahead, the pursuit flies at the target's speed plus its excess, straight at the ball.
TEST(GrabTask, PursuesASlowBallAlongTheLineOfSight) {
  GrabBench b;
  b.Activate(0);
  b.SeeBallAt(b.state.p_W + Vec3(6, 0, 0), 0.02);
  const TaskOutput o = b.Update(0.02);
  EXPECT_GT(o.v_W.x(), 3);
  EXPECT_NEAR(o.v_W.y(), 0, 1e-6);
  EXPECT_NEAR(o.yaw_rate, 0, 1e-6);
  EXPECT_EQ(o.priority, 3);
  EXPECT_FALSE(o.done || o.failed);
}

// From the track's last command (closing at 2 m/s, turning at -0.1 rad/s), before the pursuit's
// first frame: that command goes on.
TEST(GrabTask, PursuitStartsFromTheLastSetPoint) {
  GrabBench b;
  VehicleCommand chase;
  chase.stamp = 0;
  chase.mode = FlightMode::kVelocity;
  chase.v_W = Vec3(2, 0, 0.1);
  chase.yaw_rate = -0.1;
  b.Activate(0, chase);
  b.know.last_ball_seen = 0.02;
  const TaskOutput o = b.Update(0.02);
  EXPECT_NEAR((o.v_W - chase.v_W).norm(), 0, 1e-12);
  EXPECT_NEAR(o.yaw_rate, -0.1, 1e-12);
}

TEST(GrabTask, PursuitFailsWithBallLostOneAndAHalfSecondsUnseen) {
  GrabBench b;
  b.Activate(0);
  b.SeeBallAt(b.state.p_W + Vec3(6, 0, 0), 1.0);
  b.Update(1.0);
  b.percepts.hand = nullptr;
  EXPECT_FALSE(b.Update(2.4).failed);
  const TaskOutput o = b.Update(2.6);
  EXPECT_TRUE(o.failed);
  EXPECT_EQ(o.event, MissionEvent::kBallLost);
}

// The basket's switches on: the velocity is held (braking would throw the ball out), and the grab
// is confirmed once they have stayed on for 0.5 s.
TEST(GrabTask, GrabbedOnceTheSwitchesStayOnHalfASecond) {
  GrabBench b;
  b.Activate(0);
  b.state.v_W = Vec3(2, 1, 0);
  b.state.limit_switch = true;
  b.basket_since = 10.0;
  TaskOutput o = b.Update(10.4);
  EXPECT_FALSE(o.done);
  EXPECT_DOUBLE_EQ(o.v_W.x(), 2);
  EXPECT_DOUBLE_EQ(o.v_W.y(), 1);
  EXPECT_DOUBLE_EQ(o.yaw_rate, 0);
  o = b.Update(10.6);
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kGrabbed);
}

TEST(GrabTask, FailsWithBallOnGround) {
  GrabBench b;
  b.Activate(0);
  b.know.ball_low_since = 10.0;
  b.know.last_ball_seen = 11.6;
  const TaskOutput o = b.Update(11.6);
  EXPECT_TRUE(o.failed);
  EXPECT_EQ(o.event, MissionEvent::kBallOnGround);
}

// A fitted path with no stand-off place (an eight of 24 x 10 m turns everywhere but at its
// crossing, where the other leg passes): the ball is pursued, at any speed, instead of waited for
// at a point the path never offers.
TEST(GrabTask, PursuesWhereTheFittedPathHasNoStandoffPlace) {
  GrabBench b;
  FigureEightParams small;
  small.length = 24;
  small.width = 10;
  b.know.path.emplace(small);
  StandoffParams prm;
  prm.ball_drop = 0;
  ASSERT_TRUE(PlanStandoffs(*b.know.path, 0, 1.0, b.state.p_W, prm).empty());
  b.know.ball_speed_estimate = 7;
  b.Activate(0);
  b.SeeBallAt(b.state.p_W + Vec3(6, 0, 0), 0.02);
  const TaskOutput o = b.Update(0.02);
  EXPECT_GT(o.v_W.x(), 7);
  EXPECT_NEAR(o.v_W.y(), 0, 1e-6);
}

// Head-on (a 7 m/s ball round a fitted path that has stand-off places): a grabber that has not seen the ball for a lap and
// a half of the path (clamped to 20-90 s) gives it up.
TEST(GrabTask, HeadOnGivesUpABallUnseenForALapAndAHalf) {
  GrabBench b;
  b.know.path.emplace(FigureEightParams{});
  b.know.ball_speed_estimate = 7;
  b.know.last_ball_seen = 0;
  b.Activate(0);
  const double limit = std::clamp(1.5 * b.know.path->length() / 7, 20.0, 90.0);
  EXPECT_FALSE(b.Update(limit - 0.1).failed);
  const TaskOutput o = b.Update(limit + 0.1);
  EXPECT_TRUE(o.failed);
  EXPECT_EQ(o.event, MissionEvent::kBallLost);
}

}  // namespace
}  // namespace interceptor
