// Grabbing the ball: Algorithm 2 (pursuit along the hand camera's line of sight, the paper's), or,
// with the stand-off strategy and a target faster than kPursueBelow round a fitted path, head-on
// from stand-off points on the path (ours). Head-on, the grabber waits at its point, timing the
// ball by its tracked arc length; the hand camera's fixes of the ball (and of the drone above it)
// on the straight before the point are fitted to the tethered ball's model, and the basket is
// flown to where the model says the ball will cross, arriving as it does through the autopilot's
// lag. Done with grabbed once the basket's switches stay on kGrabConfirm; failed with ball_lost,
// ball_on_ground, or grab_missed after kMaxAttempts passes.
#pragma once

#include <optional>
#include <vector>

#include "estimation/ball_pass.h"
#include "estimation/standoff.h"
#include "guidance/los_laws.h"
#include "mission/tasks/task.h"

namespace interceptor {

class GrabTask final : public Task {
 public:
  static constexpr double kPursueBelow = 5.0;    // [m/s] slower targets are pursued (Algorithm 2), faster met head-on
  static constexpr double kGrabConfirm = 0.5;    // [s] limit switches on this long
  static constexpr double kLostAfter = 1.5;      // [s] pursuit: the ball unseen this long
  static constexpr int kMaxAttempts = 10;        // head-on passes before the grab gives up
  static constexpr double kPassFitWindow = 0.6;  // [s] of the latest fixes that the tethered ball's model is fitted to

  GrabTask();
  TaskKind kind() const override { return TaskKind::kGrab; }
  void Activate(const TaskContext& c, const VehicleCommand& last_setpoint) override;
  TaskOutput Update(const TaskContext& c) override;

 private:
  enum class Phase { kApproach, kEngage };

  TaskOutput Pursuit(const TaskContext& c, TaskOutput& o);
  TaskOutput Standoff(const TaskContext& c, TaskOutput& o);
  PathMotion BallOnPath(const TaskContext& c) const;
  void PlanPoint(const TaskContext& c, const PathMotion& ball);
  void CollectFix(const TaskContext& c);
  Vec3 AimPoint(const TaskContext& c, const PathMotion& ball);
  void Approach(const TaskContext& c, const PathMotion& ball, const Vec3& goal, double ttg, TaskOutput& o);
  void Engage(const TaskContext& c, const Vec3& goal, double ttg, TaskOutput& o);

  PursuitLaw pursuit_;
  GuidanceCommand last_;
  Phase phase_ = Phase::kApproach;
  StandoffSelector selector_;  // the stand-off point
  double engage_start_ = 0, activated_ = 0;
  BallPassPredictor pass_;              // the ball's pass through the point, from the fixes before it
  Vec3 point_offset_W_ = Vec3::Zero();  // [m] where the ball passes the stand-off point, from the fitted path
  int attempts_ = 0;
};

}  // namespace interceptor
