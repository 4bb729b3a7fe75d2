// Mission tasks (the paper's Section 5), one to a file as PX4 lays out its FlightTasks, each with
// a lifecycle: Activate() when it starts (from wherever the last task left the vehicle, and the
// set-point it was flying), Update()
// every control tick, Deactivate() when it ends. Update returns a set-point and, when it has one,
// the event it concluded and whether the task is done or failed. Tasks read the agent's knowledge
// and never write it: what they conclude about a balloon comes back as a verdict, which the agent
// applies (tests/mission/pop_task_test.cc checks both).
#pragma once

#include <memory>
#include <optional>

#include "core/detections.h"
#include "core/vehicle.h"
#include "mission/knowledge.h"
#include "mission/mission_config.h"
#include "msgs/vocabulary.h"

namespace interceptor {

struct Percepts {
  const Detections* hand = nullptr;  // this tick's new frame, or null
  const Detections* gimbal = nullptr;
  const Detections* down = nullptr;
};

struct TaskContext {
  double t = 0, dt = 0;
  const VehicleState& state;
  const Percepts& percepts;
  const MissionConfig& cfg;
  const Knowledge& know;
  std::optional<Vec3> point_W;         // the assignment's point, where it has one
  std::optional<double> basket_since;  // [s] since when the basket's switches are on, through dropouts
};

// What a pop concluded about the balloon it went for (index into Knowledge::balloons).
struct BalloonVerdict {
  size_t index = 0;
  bool popped = false;      // this vehicle burst it: its record is closed and its count goes up
  bool found_gone = false;  // gone before this vehicle reached it: the record is closed, no count
  bool attempt = false;     // one more look found it still there
  bool abandoned = false;   // given up: not to be tried again
};

struct TaskOutput {
  FlightMode mode = FlightMode::kVelocity;
  Vec3 v_W = Vec3::Zero();
  double yaw_rate = 0;
  double takeoff_altitude = 5;
  bool extend_arm = true;
  int priority = 0;                       // for avoidance while this task runs
  std::optional<MissionEvent> event;      // what happened this tick, if anything
  std::optional<Vec3> event_point_W;      // where (popped: the balloon)
  std::optional<BalloonVerdict> balloon;  // the pop's verdict, for the agent to apply
  bool done = false;
  bool failed = false;
};

class Task {
 public:
  virtual ~Task() = default;
  virtual TaskKind kind() const = 0;
  // last_setpoint: the command the vehicle was sent on the tick before (stamp < 0: none yet).
  virtual void Activate(const TaskContext& ctx, const VehicleCommand& last_setpoint) = 0;
  virtual TaskOutput Update(const TaskContext& ctx) = 0;
  virtual void Deactivate() {}
  // The balloon this task flies at, told to the team when it starts (a pop's claim).
  virtual std::optional<Vec3> Claim(const Knowledge& /*know*/) const { return std::nullopt; }
};

std::unique_ptr<Task> MakeTask(TaskKind kind);

// The verdict written into the knowledge it was concluded from.
void ApplyVerdict(const BalloonVerdict& v, Knowledge& know);

}  // namespace interceptor
