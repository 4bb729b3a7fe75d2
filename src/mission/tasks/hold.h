// Hold in the air (kHold), or rest on the ground with the arm in after landing (kIdle): both only
// ask the autopilot to hold; a disarmed vehicle stays down. Never done.
#pragma once

#include "mission/tasks/task.h"

namespace interceptor {

class HoldTask final : public Task {
 public:
  explicit HoldTask(TaskKind kind) : kind_(kind) {}
  TaskKind kind() const override { return kind_; }
  void Activate(const TaskContext&, const VehicleCommand&) override {}
  TaskOutput Update(const TaskContext&) override {
    TaskOutput o;
    o.mode = FlightMode::kHold;
    o.extend_arm = kind_ != TaskKind::kIdle;
    return o;
  }

 private:
  TaskKind kind_;
};

}  // namespace interceptor
