#include "mission/tasks/grab_standby.h"

#include <gtest/gtest.h>

#include "task_fixture.h"

namespace interceptor {
namespace {

using testing::TaskBench;

// The role's standby point (0, -10, 6) with nothing known of the ball: flown to at the go-to law
// (0.9/s on 10 m, capped at the vehicle's speed), facing where it flies (more than 4 m away).
TEST(GrabStandbyTask, FliesToTheRolesStandbyPoint) {
  TaskBench b(TaskKind::kGrabStandby);
  b.state.p_W = Vec3(0, 0, 6);
  b.cfg.max_speed = 5;
  b.Activate(0);
  const TaskOutput o = b.Update(0.02);
  EXPECT_NEAR(o.v_W.y(), -5, 1e-9);
  EXPECT_NEAR(o.v_W.x(), 0, 1e-9);
  EXPECT_LT(o.yaw_rate, 0);  // yaw 0 to -90 degrees: a right turn
  EXPECT_FALSE(o.done || o.failed || o.event);
}

// The assignment's point wins over the role's, and is moved 5.1 m clear of where the ball flew.
TEST(GrabStandbyTask, TheAssignedPointMovedClearOfTheBallsTrack) {
  TaskBench b(TaskKind::kGrabStandby);
  b.point_W = Vec3(10, 0, 6);
  b.know.ball_track_W = {Vec3(8, 0, 7)};
  b.state.p_W = Vec3(13.1, 0, 6);  // where the clearance puts it
  b.Activate(0);
  const TaskOutput o = b.Update(0.02);
  EXPECT_NEAR(o.v_W.norm(), 0, 1e-9);
}

// Replanned every 2 s: a ball track learnt meanwhile moves the point only then.
TEST(GrabStandbyTask, ReplansEveryTwoSeconds) {
  TaskBench b(TaskKind::kGrabStandby);
  b.point_W = Vec3(10, 0, 6);
  b.state.p_W = Vec3(10, 0, 6);
  b.Activate(0);
  EXPECT_NEAR(b.Update(0).v_W.norm(), 0, 1e-9);
  b.know.ball_track_W = {Vec3(8, 0, 7)};
  EXPECT_NEAR(b.Update(1.9).v_W.norm(), 0, 1e-9);
  EXPECT_GT(b.Update(2.1).v_W.x(), 2);  // to (13.1, 0, 6)
}

}  // namespace
}  // namespace interceptor
