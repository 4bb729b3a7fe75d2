#include "mission/tasks/track.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/scenario.h"
#include "task_fixture.h"

namespace interceptor {
namespace {

using testing::TaskBench;

// The ball dead ahead, 10 m off (2 m beyond the tracking distance of 8 m): Algorithm 1's
// attraction is 0.6/s x 2 m = 1.2 m/s along the line of sight. Flying at that already, the view
// keeper leaves it alone, and with no bearing error there is no yaw rate.
struct TrackBench : TaskBench {
  TrackBench() : TaskBench(TaskKind::kTrack) { state.v_W = Vec3(1.2, 0, 0); }
};

TEST(TrackTask, FollowsTheBallByAlgorithmOne) {
  TrackBench b;
  b.Activate(0);
  b.SeeBallAt(b.state.p_W + Vec3(10, 0, 0), 0.02);
  const TaskOutput o = b.Update(0.02);
  EXPECT_NEAR(o.v_W.x(), 1.2, 1e-6);
  EXPECT_NEAR(o.v_W.y(), 0, 1e-6);
  EXPECT_NEAR(o.v_W.z(), 0, 1e-6);
  EXPECT_NEAR(o.yaw_rate, 0, 1e-6);
  EXPECT_EQ(o.priority, 2);
  EXPECT_FALSE(o.done || o.failed);
}

// Activated from the explore task's cruise (3 m/s along +y, turning at 0.2 rad/s) and no frame of
// the ball yet: the set-point goes on rather than a stop; from a hold, nothing is commanded.
TEST(TrackTask, StartsFromTheLastSetPointUntilTheLawHasACommand) {
  TrackBench b;
  VehicleCommand cruise;
  cruise.stamp = 0;
  cruise.mode = FlightMode::kVelocity;
  cruise.v_W = Vec3(0, 3, 0);
  cruise.yaw_rate = 0.2;
  b.Activate(0, cruise);
  b.know.last_ball_seen = 0.02;
  TaskOutput o = b.Update(0.02);
  EXPECT_NEAR((o.v_W - cruise.v_W).norm(), 0, 1e-12);
  EXPECT_NEAR(o.yaw_rate, 0.2, 1e-12);
  VehicleCommand hold;
  hold.stamp = 0;
  hold.mode = FlightMode::kHold;
  TrackBench h;
  h.Activate(0, hold);
  h.know.last_ball_seen = 0.02;
  o = h.Update(0.02);
  EXPECT_TRUE(o.v_W.isZero());
  EXPECT_EQ(o.yaw_rate, 0);
}

// Between frames the last command holds; under 2 m above the skids it climbs at 0.5 m/s at least.
TEST(TrackTask, HoldsTheLastCommandBetweenFramesAndKeepsOffTheGround) {
  TrackBench b;
  b.Activate(0);
  b.SeeBallAt(b.state.p_W + Vec3(10, 0, 0), 0.02);
  b.Update(0.02);
  b.percepts.hand = nullptr;
  b.state.p_W.z() = 1.5;
  const TaskOutput o = b.Update(0.04);
  EXPECT_NEAR(o.v_W.x(), 1.2, 1e-6);
  EXPECT_DOUBLE_EQ(o.v_W.z(), 0.5);
}

// The yaw law's derivative is taken over the hand camera's frame interval, from the scenario: at
// 10 Hz, a bearing that goes from 0.10 to 0.12 rad between two frames gives
// 1.8 x 0.12 + 0.15 x 0.02 / 0.1 = 0.246 rad/s (at a fixed 1/30 s it was 0.306).
TEST(TrackTask, TheYawDerivativeOverTheConfiguredFrameInterval) {
  TrackBench b;
  Scenario s = LoadDefaultScenario();
  s.cameras.hand.rate = 10;
  b.cfg.hand_frame_dt = MakeMissionConfig(s, s.uavs[0], 0, GrabStrategy::kStandoff).hand_frame_dt;
  EXPECT_DOUBLE_EQ(b.cfg.hand_frame_dt, 0.1);
  b.Activate(0);
  const auto bearing = [&](double a) -> Vec3 { return b.state.p_W + 10 * Vec3(std::cos(a), std::sin(a), 0); };
  b.SeeBallAt(bearing(0.10), 0.1);
  EXPECT_NEAR(b.Update(0.1).yaw_rate, 1.8 * 0.10, 1e-9);
  b.SeeBallAt(bearing(0.12), 0.2);
  EXPECT_NEAR(b.Update(0.2).yaw_rate, 1.8 * 0.12 + 0.15 * 0.02 / 0.1, 1e-9);
}

TEST(TrackTask, FailsWithBallLostThreeSecondsUnseen) {
  TrackBench b;
  b.Activate(0);
  b.SeeBallAt(b.state.p_W + Vec3(10, 0, 0), 1.0);
  b.Update(1.0);
  b.percepts.hand = nullptr;
  EXPECT_FALSE(b.Update(3.9).failed);
  const TaskOutput o = b.Update(4.1);
  EXPECT_TRUE(o.failed);
  EXPECT_EQ(o.event, MissionEvent::kBallLost);
}

TEST(TrackTask, FailsWithBallOnGroundSeenLowForASecondAndAHalf) {
  TrackBench b;
  b.Activate(0);
  b.know.ball_low_since = 10.0;
  b.know.last_ball_seen = 11.4;
  EXPECT_FALSE(b.Update(11.45).failed);  // low for 1.45 s
  b.know.last_ball_seen = 11.6;
  const TaskOutput o = b.Update(11.6);
  EXPECT_TRUE(o.failed);
  EXPECT_EQ(o.event, MissionEvent::kBallOnGround);
}

TEST(TrackTask, DoneWhenThePathIsEstimated) {
  TrackBench b;
  b.Activate(0);
  b.know.last_ball_seen = 1;
  b.know.fit.good = true;
  const TaskOutput o = b.Update(1);
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kPathEstimated);
}

}  // namespace
}  // namespace interceptor
