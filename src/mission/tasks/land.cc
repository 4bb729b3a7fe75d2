#include "mission/tasks/land.h"

#include <algorithm>
#include <cmath>

#include "mission/tasks/task_util.h"

namespace interceptor {

using namespace tasks;

void LandTask::Activate(const TaskContext& c, const VehicleCommand& /*last_setpoint*/) {
  descending_ = false;
  last_cmd_ = c.state.v_W;
  spot_ = c.point_W.value_or(c.cfg.landing_spot_W);
  offset_.setZero();
}

TaskOutput LandTask::Update(const TaskContext& c) {
  TaskOutput o;
  // First among the yielding: a landing vehicle descends slowly, often with the ball aboard.
  o.priority = 4;
  o.extend_arm = false;
  if (!c.state.armed && !c.state.airborne) {
    o.mode = FlightMode::kHold;
    o.event = MissionEvent::kLanded;
    o.done = true;
    return o;
  }
  // The marking, seen from above, corrects the spot for any drift of the position estimate. A
  // marking that would move the spot farther than any drift is something else (a corner of the
  // outline seen slantwise): tests/mission/land_task_test.cc.
  if (const Detection* pad = Find(c.percepts.down, DetectionClass::kLandingPad)) {
    const Vec3 seen = c.percepts.down->X_WC.apply(pad->range * pad->los_C);
    const Vec3 off(seen.x() - c.cfg.zone_center_W.x(), seen.y() - c.cfg.zone_center_W.y(), 0);
    if (off.norm() < kMaxPadCorrection) offset_ = 0.8 * offset_ + 0.2 * off;
  }
  if (descending_) {
    // In the autopilot's land mode the avoidance no longer acts: it cannot yield, so the others
    // yield to it (a grabber carrying the ball, landing at equal priority, took half the
    // manoeuvre and flew into it: seed 40133; tests/mission/land_task_test.cc).
    o.priority = kDescendingPriority;
    o.mode = FlightMode::kLand;
    return o;
  }
  const Vec3 spot = spot_ + offset_;
  const Vec3 above(spot.x(), spot.y(), kAltitude + kSkid);
  if (c.state.limit_switch) {
    // Carrying the ball: gentle, so that it stays in the basket.
    const Vec3 want = GoTo(above, c.state, kCarrySpeed);
    const Vec3 dv = want - last_cmd_;
    const double step = kCarryAccel * std::max(c.dt, 1e-3);
    last_cmd_ += dv.norm() > step ? Vec3(dv * (step / dv.norm())) : dv;
    o.v_W = last_cmd_;
  } else {
    o.v_W = GoTo(above, c.state, c.cfg.max_speed);
    last_cmd_ = c.state.v_W;
  }
  const Vec3 e = above - c.state.p_W;
  if (e.head<2>().norm() < kAligned && std::abs(e.z()) < 1.0 && c.state.v_W.norm() < 0.5) descending_ = true;
  return o;
}

}  // namespace interceptor
