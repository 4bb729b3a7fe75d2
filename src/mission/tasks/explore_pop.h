// The popper's search for balloons: a lawn-mower grid of the role's waypoints, heading along the
// path, resumed from the nearest waypoint; a waypoint not neared for kStalled is passed over
// (tests/mission/explore_pop_task_test.cc, ExplorePopTask.AWaypointItCannotNearIsPassedOver).
// Done with balloon_detected when a believed balloon (kBalloonSightings) is neither popped nor
// given up; with balloons_done when the team's confirmed pops reach the scenario's count, or
// after two rounds that found no new believed one.
#pragma once

#include "mission/tasks/task.h"

namespace interceptor {

class ExplorePopTask final : public Task {
 public:
  static constexpr int kBalloonSightings = 3;   // sightings before a balloon is believed
  static constexpr int kTeamPopSightings = 20;  // a pop the team counts: its balloon seen this often
  static constexpr int kEmptyRounds = 2;        // rounds without anything new end the popping
  static constexpr double kStalled = 10.0;      // [s] no nearer to the waypoint this long: the next one
  static constexpr double kProgress = 0.5;      // [m] nearer by this much is progress

  TaskKind kind() const override { return TaskKind::kExplorePop; }
  void Activate(const TaskContext& c, const VehicleCommand& last_setpoint) override;
  TaskOutput Update(const TaskContext& c) override;

 private:
  size_t next_ = 0;
  int empty_rounds_ = 0, known_at_start_ = 0;
  double closest_ = 1e18, closest_t_ = 0;  // [m], [s] the nearest to the waypoint so far, and when
};

}  // namespace interceptor
