// Popping one balloon, after the paper's flow chart: approach a point kApproach short of it,
// servo through it on the hand camera (Algorithm 2 without the push), pass test, return to the
// approach point and look. Gone after the servo saw it: popped (told to the team with its point
// when it was seen kTeamPopSightings times); gone before the servo saw it: a teammate's pop. Still there: another attempt, up to kMaxAttempts. One pursuit law
// serves the whole servo, so that its yaw derivative acts between frames
// (tests/mission/pop_task_test.cc, PopTask.TheServosYawLawKeepsItsDerivative). The verdict on the
// balloon comes back in TaskOutput::balloon; the task never writes the knowledge.
#pragma once

#include <optional>

#include "guidance/los_laws.h"
#include "mission/tasks/task.h"

namespace interceptor {

class PopTask final : public Task {
 public:
  static constexpr double kApproach = 5.0;           // [m] start the servo this far from the balloon
  static constexpr double kSpeed = 1.8;              // [m/s]
  static constexpr double kUnseenPass = 1.0;         // [s] the balloon out of view this long, and passed
  static constexpr double kUnseenGiveUp = 4.0;       // [s] out of view this long: back to look, passed or not
  static constexpr double kLook = 1.5;               // [s] looking for the balloon back at the approach point
  static constexpr double kConfirmRadius = 2.0;      // [m] a balloon seen this close means it is still there
  static constexpr double kConfirmAngle = 0.35;      // [rad] ... or seen in its direction
  static constexpr double kConfirmRange = 15.0;      // [m] within this range
  static constexpr double kConfirmRangeShare = 0.3;  // ... and within kConfirmRadius + this share of the expected range
  static constexpr int kMaxAttempts = 2;
  static constexpr double kTimeout = 60;            // [s] the longest one balloon's pop may take
  static constexpr double kApproachTimeout = 40.0;  // [s] an unreachable balloon is abandoned

  PopTask();
  TaskKind kind() const override { return TaskKind::kPop; }
  // Picks the nearest believed balloon that is neither popped, nor given up, nor a teammate's claim.
  void Activate(const TaskContext& c, const VehicleCommand& last_setpoint) override;
  TaskOutput Update(const TaskContext& c) override;
  std::optional<Vec3> Claim(const Knowledge& know) const override;

 private:
  enum class Phase { kApproach, kServo, kReturn };
  // index: the balloon's record in the knowledge this tick (its verdict's index).
  void Approach(const TaskContext& c, const BalloonRecord& b, size_t index, TaskOutput& o);
  void Servo(const TaskContext& c, const BalloonRecord& b, TaskOutput& o);
  void Return(const TaskContext& c, const BalloonRecord& b, size_t index, TaskOutput& o);
  void GiveUp(size_t index, TaskOutput& o) const;

  int target_id_ = -1;  // the balloon's record id (-1: none to pop)
  Phase phase_ = Phase::kApproach;
  Vec3 approach_ = Vec3::Zero();
  BalloonPassTest pass_{Vec3::Zero(), Vec3::Zero()};
  PursuitLaw law_;
  GuidanceCommand last_;
  double last_seen_ = 0, phase_start_ = 0, started_ = 0;
  std::optional<double> look_start_;
  bool still_there_ = false;
  bool seen_ = false;  // the servo saw this balloon: gone afterwards, this vehicle burst it
};

// A balloon detection that is the balloon estimated at b_W: seen near the estimate, or in its
// direction at about its range (the estimate's error is mostly along the line of sight; a
// balloon standing farther behind it, in line, is another one: taken for this one, it failed the
// look after a pop and the popped balloon was given up).
bool IsThisBalloon(const Detections& h, const Detection& d, const Vec3& b_W);

}  // namespace interceptor
