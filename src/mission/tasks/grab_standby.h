// Standing by for the ball: at the assignment's point (or the role's standby point) moved clear of
// the target's path, replanned every kReplanEvery; never done (the master or the agent ends it).
#pragma once

#include <optional>

#include "mission/tasks/task.h"

namespace interceptor {

class GrabStandbyTask final : public Task {
 public:
  static constexpr double kReplanEvery = 2.0;  // [s]
  static constexpr double kLookAhead = 4.0;    // [m] farther from its point, a vehicle faces where it flies

  TaskKind kind() const override { return TaskKind::kGrabStandby; }
  void Activate(const TaskContext&, const VehicleCommand&) override { planned_.reset(); }
  TaskOutput Update(const TaskContext& c) override;

 private:
  Vec3 base_ = Vec3::Zero(), point_ = Vec3::Zero();
  std::optional<double> planned_;  // [s] when point_ was planned
};

}  // namespace interceptor
