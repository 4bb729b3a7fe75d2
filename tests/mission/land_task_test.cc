#include "mission/tasks/land.h"

#include <gtest/gtest.h>

#include "task_fixture.h"

namespace interceptor {
namespace {

using testing::SeenAt;
using testing::TaskBench;

// Above the spot (2, 4) at 4 m over the skids, then the autopilot's landing, then landed once
// disarmed on the ground; the arm comes in for all of it.
TEST(LandTask, HoversAboveTheSpotThenLandsThenSaysLanded) {
  TaskBench b(TaskKind::kLand);
  b.state.p_W = Vec3(2, 0, 4.26);
  b.cfg.max_speed = 5;
  b.Activate(0);
  TaskOutput o = b.Update(0.02);
  EXPECT_EQ(o.mode, FlightMode::kVelocity);
  EXPECT_NEAR(o.v_W.y(), 0.9 * 4, 1e-9);
  EXPECT_FALSE(o.extend_arm);
  EXPECT_EQ(o.priority, 4);
  b.state.p_W = Vec3(2, 4, 4.26);  // there, at rest
  o = b.Update(0.04);
  EXPECT_EQ(o.mode, FlightMode::kVelocity);  // the tick it arrives
  o = b.Update(0.06);
  EXPECT_EQ(o.mode, FlightMode::kLand);
  EXPECT_EQ(o.priority, LandTask::kDescendingPriority);  // it cannot yield now: above every task's
  b.state.armed = b.state.airborne = false;
  o = b.Update(10);
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kLanded);
  EXPECT_EQ(o.mode, FlightMode::kHold);
}

// Carrying the ball the command changes by at most 0.8 m/s^2: 0.016 m/s in a 20 ms tick.
TEST(LandTask, GentleWithTheBallAboard) {
  TaskBench b(TaskKind::kLand);
  b.state.p_W = Vec3(2, -10, 4.26);
  b.state.limit_switch = true;
  b.Activate(0);
  const TaskOutput o = b.Update(0.02);
  EXPECT_NEAR(o.v_W.norm(), 0.8 * 0.02, 1e-12);
}

TEST(LandTask, TheAssignedSpotWins) {
  TaskBench b(TaskKind::kLand);
  b.point_W = Vec3(-3, 4, 0);
  b.state.p_W = Vec3(2, 4, 4.26);
  b.Activate(0);
  EXPECT_LT(b.Update(0.02).v_W.x(), -4);
}

// The zone's marking moves the spot (low-passed, a fifth per frame) when it is within 1.5 m of
// where it should be, and not at all when farther (a corner of the outline seen slantwise).
TEST(LandTask, TheZonesMarkingCorrectsTheSpotByAtMostOneAndAHalfMetres) {
  const auto eastward = [](const Vec3& marking_W) {
    TaskBench b(TaskKind::kLand);
    b.state.p_W = Vec3(2, 8, 4.3);  // 4 m north of the spot
    Detections down;
    down.X_WC.p = b.state.p_W;
    down.X_WC.R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // looking straight down
    down.items.push_back(SeenAt(down.X_WC, marking_W, DetectionClass::kLandingPad));
    b.percepts.down = &down;
    b.Activate(0);
    TaskOutput o;
    for (int i = 0; i < 20; ++i) o = b.Update(0.02 * i);
    EXPECT_LT(o.v_W.y(), -1);  // south, to the spot
    return o.v_W.x();
  };
  EXPECT_GT(eastward(Vec3(0.5, 4, 0)), 0.3);      // the spot moved 0.5 m east
  EXPECT_NEAR(eastward(Vec3(6, 4, 0)), 0, 1e-9);  // the spot stayed
}

}  // namespace
}  // namespace interceptor
