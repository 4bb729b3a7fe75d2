#include "mission/tasks/track.h"

#include <algorithm>

#include "mission/tasks/task_util.h"

namespace interceptor {

using namespace tasks;

void TrackTask::Activate(const TaskContext& c, const VehicleCommand& last_setpoint) {
  TrackingParams p;
  p.camera_tilt_down = c.cfg.hand_tilt_down;  // for the view keeper
  law_ = TrackingLaw(p);
  law_.Reset(c.state.v_W);                  // the keeper's limit starts from the vehicle's velocity
  last_ = ContinueSetpoint(last_setpoint);  // until the law's first command
}

TaskOutput TrackTask::Update(const TaskContext& c) {
  TaskOutput o;
  o.priority = 2;
  const Detection* ball = Find(c.percepts.hand, DetectionClass::kBall);
  if (ball)
    last_ = law_.Update(ball->center_px, ball->range, c.percepts.hand->K, c.percepts.hand->X_WC.R, c.state.yaw,
                        c.cfg.hand_frame_dt);
  if (BallOnGround(c)) {
    o.event = MissionEvent::kBallOnGround;
    o.failed = true;
    return o;
  }
  if (BallLostFor(c, kLostAfter, o)) return o;
  FollowLaw(last_, c.state, o);
  if (c.know.fit.good) {
    o.event = MissionEvent::kPathEstimated;
    o.done = true;
  }
  return o;
}

}  // namespace interceptor
