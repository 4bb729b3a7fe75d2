// Mission tasks (the paper's Section 5), each with a lifecycle as PX4's FlightTasks have:
// Activate() when it starts (from wherever the last task left the vehicle), Update() every
// control tick, Deactivate() when it ends. Update returns a set-point and, when it has one, an
// event (ball_detected, path_estimated, ball_lost, grabbed, popped, balloons_done, landed, ...)
// and whether the task is done or failed.
#pragma once

#include <memory>
#include <string>

#include "comms/messages.h"
#include "core/detections.h"
#include "core/vehicle.h"
#include "mission/knowledge.h"
#include "mission/mission_config.h"

namespace interceptor {

struct Percepts {
  const Detections* hand = nullptr;    // this tick's new frame, or null
  const Detections* gimbal = nullptr;
  const Detections* down = nullptr;
};

// A switch read through its dropouts: one that went off for less than `dropout` seconds is still
// on. The ball rattling in the basket lifts off the switches for a tenth of a second at a time;
// read raw, they never stayed on long enough to confirm a grab, and the vehicle went on
// searching for the ball it carried.
class DebouncedSwitch {
 public:
  explicit DebouncedSwitch(double dropout) : dropout_(dropout) {}
  // Since when the switch has been on [s] (-1: off).
  double Update(double t, bool on) {
    if (on) {
      if (since_ < 0) since_ = t;
      last_on_ = t;
    } else if (since_ >= 0 && t - last_on_ > dropout_) {
      since_ = -1;
    }
    return since_;
  }

 private:
  double dropout_;
  double since_ = -1, last_on_ = -1;
};

inline constexpr double kBasketSwitchDropout = 0.3;  // [s] the basket switches' dropouts bridged

struct TaskContext {
  double t = 0, dt = 0;
  const VehicleState& state;
  const Percepts& percepts;
  const MissionConfig& cfg;
  Knowledge& know;
  Vec3 point_W = Vec3::Zero();  // the assignment's point, where it has one
  double basket_since = -1;     // [s] since when the basket's switches are on, through dropouts (-1: off)
};

struct TaskOutput {
  FlightMode mode = FlightMode::kVelocity;
  Vec3 v_W = Vec3::Zero();
  double yaw_rate = 0;
  double takeoff_altitude = 5;
  bool extend_arm = true;
  int priority = 0;           // for avoidance while this task runs
  std::string event;          // what happened this tick, if anything
  Vec3 event_point_W = Vec3::Constant(std::nan(""));  // where (popped: the balloon)
  bool done = false;
  bool failed = false;
};

class Task {
 public:
  virtual ~Task() = default;
  virtual TaskKind kind() const = 0;
  virtual void Activate(const TaskContext& ctx) = 0;
  virtual TaskOutput Update(const TaskContext& ctx) = 0;
  virtual void Deactivate() {}
};

std::unique_ptr<Task> MakeTask(TaskKind kind);

}  // namespace interceptor
