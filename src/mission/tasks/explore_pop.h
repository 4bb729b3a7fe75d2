// The popper's search for balloons: a lawn-mower grid of the role's waypoints, heading along the
// path, resumed from the nearest waypoint. Done with balloon_detected when a believed balloon
// (kBalloonSightings) is neither popped nor given up; with balloons_done when the team's
// confirmed pops reach the scenario's count, or after two rounds that found no new believed one.
#pragma once

#include "mission/tasks/task.h"

namespace interceptor {

class ExplorePopTask final : public Task {
 public:
  static constexpr int kBalloonSightings = 3;   // sightings before a balloon is believed
  static constexpr int kTeamPopSightings = 20;  // a pop the team counts: its balloon seen this often
  static constexpr int kEmptyRounds = 2;        // rounds without anything new end the popping

  TaskKind kind() const override { return TaskKind::kExplorePop; }
  void Activate(const TaskContext& c, const VehicleCommand& last_setpoint) override;
  TaskOutput Update(const TaskContext& c) override;

 private:
  size_t next_ = 0;
  int empty_rounds_ = 0, known_at_start_ = 0;
};

}  // namespace interceptor
