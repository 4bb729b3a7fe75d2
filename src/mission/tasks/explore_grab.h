// Grabbers' search for the ball: a horizontal scan between the two ends of the role's scan line,
// the camera facing into the arena; done when the knowledge holds kDetectHits consecutive sightings.
#pragma once

#include "mission/tasks/task.h"

namespace interceptor {

class ExploreGrabTask final : public Task {
 public:
  static constexpr int kDetectHits = 3;  // consecutive frames to call a detection

  TaskKind kind() const override { return TaskKind::kExploreGrab; }
  // Starts toward the nearer end.
  void Activate(const TaskContext& c, const VehicleCommand& last_setpoint) override;
  TaskOutput Update(const TaskContext& c) override;

 private:
  size_t next_ = 0;
};

}  // namespace interceptor
