#include "mission/tasks/explore_grab.h"

#include "mission/tasks/task_util.h"

namespace interceptor {

using namespace tasks;

void ExploreGrabTask::Activate(const TaskContext& c, const VehicleCommand& /*last_setpoint*/) {
  next_ = (c.state.p_W - c.cfg.scan_W[0]).norm() < (c.state.p_W - c.cfg.scan_W[1]).norm() ? 0 : 1;
}

TaskOutput ExploreGrabTask::Update(const TaskContext& c) {
  TaskOutput o;
  const Vec3& goal = c.cfg.scan_W[next_];
  if ((goal - c.state.p_W).norm() < kArrived) next_ = 1 - next_;
  o.v_W = GoTo(goal, c.state, kCruise);
  o.yaw_rate = YawTo(YawOf(c.cfg.scan_facing_W), c.state);
  if (c.know.ball_hits >= kDetectHits) {
    o.event = MissionEvent::kBallDetected;
    o.done = true;
  }
  return o;
}

}  // namespace interceptor
