// Grabbing the ball: Algorithm 2 (pursuit along the hand camera's line of sight, the paper's), or,
// with the stand-off strategy round a fitted path that has stand-off places, head-on from
// stand-off points on the path (ours). Head-on, the grabber waits at its point, timing the
// ball by its tracked arc length; the hand camera's fixes of the ball (and of the drone above it)
// on the straight before the point are fitted to the tethered ball's model, and the basket is
// flown to where the model says the ball will cross, arriving as it does through the autopilot's
// lag; a second before the ball arrives the pass is judged (JudgePass), and a bad one is dodged
// (pass_given_up) instead of touched. Done with grabbed once the basket's switches stay on
// kGrabConfirm; failed with ball_lost, ball_on_ground, or grab_missed after kMaxAttempts passes.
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
  // Whether the fitted path has any stand-off place (feasible now or not), computed once a fit.
  bool HasStandoffPlaces(const TaskContext& c);
  static StandoffParams StandoffPlan(const TaskContext& c);
  PathMotion BallOnPath(const TaskContext& c) const;
  void PlanPoint(const TaskContext& c, const PathMotion& ball);
  void CollectFix(const TaskContext& c);
  Vec3 AimPoint(const TaskContext& c, const PathMotion& ball);
  void Approach(const TaskContext& c, const PathMotion& ball, const Vec3& goal, double ttg, TaskOutput& o);
  void Engage(const TaskContext& c, const Vec3& goal, double ttg, TaskOutput& o);
  void EndPass(MissionEvent why, TaskOutput& o);

  PursuitLaw pursuit_;
  GuidanceCommand last_;
  Phase phase_ = Phase::kApproach;
  StandoffSelector selector_;  // the stand-off point
  double engage_start_ = 0, activated_ = 0;
  BallPassPredictor pass_;              // the ball's pass through the point, from the fixes before it
  Vec3 point_offset_W_ = Vec3::Zero();  // [m] where the ball passes the stand-off point, from the fitted path
  int attempts_ = 0;
  bool places_known_ = false, has_places_ = false;
  bool judged_ = false;                // this engage's pass has been judged
  std::optional<double> dodge_until_;  // [s] dodging a pass given up until then
  Vec3 dodge_v_W_ = Vec3::Zero();
  std::optional<double> places_for_fit_;  // the fit (its time) that has_places_ is for
};

}  // namespace interceptor
