#include "mission/tasks/takeoff.h"

#include <gtest/gtest.h>

#include "task_fixture.h"

namespace interceptor {
namespace {

using testing::TaskBench;

TEST(TakeoffTask, AsksTheAutopilotToClimbToTheMissionAltitude) {
  TaskBench b(TaskKind::kTakeoff);
  b.cfg.takeoff_altitude = 6;
  b.state.airborne = false;
  b.state.p_W = Vec3(0, 0, 0.26);
  b.Activate(0);
  const TaskOutput o = b.Update(0.02);
  EXPECT_EQ(o.mode, FlightMode::kTakeoff);
  EXPECT_DOUBLE_EQ(o.takeoff_altitude, 6);
  EXPECT_TRUE(o.extend_arm);
  EXPECT_FALSE(o.done);
  EXPECT_FALSE(o.event);
}

// Done 0.3 m short of the altitude above the skids (6 m: CoM at 6.26 m), and only with the arm out.
TEST(TakeoffTask, DoneWithinTheToleranceWithTheArmOut) {
  TaskBench b(TaskKind::kTakeoff);
  b.cfg.takeoff_altitude = 6;
  b.Activate(0);
  b.state.p_W.z() = 0.26 + 5.69;
  EXPECT_FALSE(b.Update(1).done);
  b.state.p_W.z() = 0.26 + 5.71;
  b.state.arm_extended = false;
  EXPECT_FALSE(b.Update(2).done);
  b.state.arm_extended = true;
  const TaskOutput o = b.Update(3);
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kTakeoffDone);
}

}  // namespace
}  // namespace interceptor
