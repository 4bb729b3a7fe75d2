// Landing in the take-off zone: above the spot (the assignment's, or where it took off) at
// kAltitude, the spot corrected by the zone's marking seen by the downward camera, then the
// autopilot's landing; gentle while carrying the ball. Done with landed once disarmed on the ground.
#pragma once

#include "mission/tasks/task.h"

namespace interceptor {

class LandTask final : public Task {
 public:
  static constexpr double kAltitude = 4.0;          // [m] hover above the spot before descending
  static constexpr double kAligned = 0.4;           // [m]
  static constexpr double kMaxPadCorrection = 1.5;  // [m] the most the zone's marking moves the spot
  static constexpr double kCarryAccel = 0.8;        // [m/s^2] speed changes while carrying the ball
  static constexpr double kCarrySpeed = 3.0;        // [m/s]
  static constexpr int kDescendingPriority = 5;     // in the autopilot's land mode: above every task's

  TaskKind kind() const override { return TaskKind::kLand; }
  void Activate(const TaskContext& c, const VehicleCommand& last_setpoint) override;
  TaskOutput Update(const TaskContext& c) override;

 private:
  bool descending_ = false;
  Vec3 spot_ = Vec3::Zero(), offset_ = Vec3::Zero(), last_cmd_ = Vec3::Zero();
};

}  // namespace interceptor
