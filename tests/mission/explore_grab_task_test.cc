#include "mission/tasks/explore_grab.h"

#include <gtest/gtest.h>

#include "mission/tasks/task_util.h"
#include "task_fixture.h"

namespace interceptor {
namespace {

using testing::TaskBench;

// From (15, 0, 10) the nearer end of the scan (-20..20 along x) is +20: 5 m away, so the go-to
// law (0.9/s) saturates at the cruise speed, 3 m/s along +x.
TEST(ExploreGrabTask, StartsTowardTheNearerEndAtCruiseSpeed) {
  TaskBench b(TaskKind::kExploreGrab);
  b.state.p_W = Vec3(15, 0, 10);
  b.Activate(0);
  const TaskOutput o = b.Update(0.02);
  EXPECT_NEAR(o.v_W.x(), tasks::kCruise, 1e-9);
  EXPECT_NEAR(o.v_W.y(), 0, 1e-9);
  // Facing +y (the arena's inside) from yaw 0: a left turn at the yaw law's limit.
  EXPECT_NEAR(o.yaw_rate, tasks::kYawRateMax, 1e-9);
  EXPECT_FALSE(o.done);
}

// Within 0.8 m of an end the scan turns back: that tick still closes on the end it reached
// (0.9/s x 0.5 m), the next flies to the other.
TEST(ExploreGrabTask, TurnsBackAtAnEnd) {
  TaskBench b(TaskKind::kExploreGrab);
  b.state.p_W = Vec3(19.5, 0, 10);
  b.Activate(0);
  EXPECT_NEAR(b.Update(0.02).v_W.x(), 0.45, 1e-9);
  EXPECT_NEAR(b.Update(0.04).v_W.x(), -tasks::kCruise, 1e-9);
}

TEST(ExploreGrabTask, DoneOnThreeSightingsInARow) {
  TaskBench b(TaskKind::kExploreGrab);
  b.Activate(0);
  b.know.ball_hits = 2;
  EXPECT_FALSE(b.Update(1).done);
  b.know.ball_hits = 3;
  const TaskOutput o = b.Update(2);
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kBallDetected);
}

}  // namespace
}  // namespace interceptor
