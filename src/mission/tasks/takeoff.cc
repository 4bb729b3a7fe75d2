#include "mission/tasks/takeoff.h"

#include "mission/tasks/task_util.h"

namespace interceptor {

TaskOutput TakeoffTask::Update(const TaskContext& c) {
  TaskOutput o;
  o.mode = FlightMode::kTakeoff;
  o.takeoff_altitude = c.cfg.takeoff_altitude;
  if (c.state.airborne && tasks::Altitude(c.state) > c.cfg.takeoff_altitude - kAltitudeTolerance &&
      c.state.arm_extended) {
    o.done = true;
    o.event = MissionEvent::kTakeoffDone;
  }
  return o;
}

}  // namespace interceptor
