#include "mission/tasks/grab_standby.h"

#include "mission/tasks/task_util.h"

namespace interceptor {

using namespace tasks;

TaskOutput GrabStandbyTask::Update(const TaskContext& c) {
  TaskOutput o;
  const Vec3 base = c.point_W.value_or(c.cfg.standby_W);
  if (!planned_ || c.t - *planned_ > kReplanEvery || (base - base_).norm() > 1e-6) {
    base_ = base;
    point_ = ClearOfTargetPath(base, c.know);
    planned_ = c.t;
  }
  o.v_W = GoTo(point_, c.state, c.cfg.max_speed);
  // On the way, look where it flies: the cameras then see the drone in its way, which the
  // collision cone avoids. There, watch the ball if it can be seen, else the arena's centre.
  const Vec3 to_point(point_.x() - c.state.p_W.x(), point_.y() - c.state.p_W.y(), 0);
  const Vec3 look = to_point.norm() > kLookAhead    ? point_
                    : c.know.ball_ekf.initialised() ? c.know.ball_ekf.position()
                                                    : c.cfg.zone_center_W;
  o.yaw_rate = YawTo(YawOf(look - c.state.p_W), c.state);
  return o;
}

}  // namespace interceptor
