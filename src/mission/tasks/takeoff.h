// Take-off: climb to the mission's altitude with the manipulator out; done when there.
#pragma once

#include "mission/tasks/task.h"

namespace interceptor {

class TakeoffTask final : public Task {
 public:
  static constexpr double kAltitudeTolerance = 0.3;  // [m] below the take-off altitude counts as there

  TaskKind kind() const override { return TaskKind::kTakeoff; }
  void Activate(const TaskContext&, const VehicleCommand&) override {}
  TaskOutput Update(const TaskContext& c) override;
};

}  // namespace interceptor
