// Algorithm 1 on the ball in the hand camera, until the path is estimated: the tracking law on
// each new frame's ball, the last command held between frames; failed when the ball is unseen
// for kLostAfter or lies on the ground.
#pragma once

#include "guidance/los_laws.h"
#include "mission/tasks/task.h"

namespace interceptor {

class TrackTask final : public Task {
 public:
  static constexpr double kLostAfter = 3.0;  // [s]

  TaskKind kind() const override { return TaskKind::kTrack; }
  void Activate(const TaskContext& c, const VehicleCommand& last_setpoint) override;
  TaskOutput Update(const TaskContext& c) override;

 private:
  TrackingLaw law_;
  GuidanceCommand last_;
};

}  // namespace interceptor
