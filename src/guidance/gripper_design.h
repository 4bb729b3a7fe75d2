// End-effector sizing from the collision cone (the paper's Section 4.2).
//
// The engagement is set up in the plane at the moment the ball is `range` away (0.5 m in the
// paper, the distance inside which the vehicle can no longer manoeuvre): the interceptor flies
// along the line of sight (pure pursuit has aligned it); the target's velocity is misaligned
// from that line by `misalignment`:
//   head-on     target comes toward the interceptor:  v_t = -V_t (cos a, sin a)
//   tail-chase  target flies away from it:            v_t = +V_t (cos a, sin a)
//   stationary  a balloon; the interceptor's own velocity is off the LOS by a: v_m = V_m (cos a, sin a)
// The least virtual-sphere radius R_eq follows from eq. virtualrad. The gripper radius follows from
//   eq. eqrad      R_eq = R_gripper - R_ball      (grabbing: the ball must fit inside)
//   eq. eqballoon  R_eq = R_gripper + R_balloon   (popping: a touch is enough)
#pragma once

#include <string>

#include "guidance/collision_cone.h"

namespace interceptor {

enum class Engagement { kHeadOn, kTailChase, kStationary };
const char* ToString(Engagement e);
bool ParseEngagement(const std::string& text, Engagement& e);

// Physical radii of Table 1: the ball is 10 cm across, a balloon 60 cm.
constexpr double kBallRadiusTable1 = 0.05;     // [m]
constexpr double kBalloonRadiusTable1 = 0.30;  // [m]
// The radii the paper's Section 4.2 fed its formulas with (a ball "of 100 mm", a balloon of 150 mm).
constexpr double kBallRadiusPaperSec42 = 0.100;     // [m]
constexpr double kBalloonRadiusPaperSec42 = 0.150;  // [m]

struct GripperDesignInput {
  double target_speed = 0;       // [m/s]
  double interceptor_speed = 0;  // [m/s]
  double misalignment = 0;       // [rad]
  double range = 0.5;            // [m] r0
  Engagement engagement = Engagement::kHeadOn;
  double target_radius = -1;  // [m]; negative = Table 1's physical radius for the engagement
};

struct GripperDesign {
  enum class Status { kOk, kNotClosing, kInvalidInput };
  Status status = Status::kOk;
  std::string reason;         // why, when status is not kOk
  LosVelocity los;            // relative-velocity components at r0
  double r_eq = 0;            // [m] least virtual-sphere radius (eq. virtualrad)
  double target_radius = 0;   // [m] used
  double gripper_radius = 0;  // [m] least effective gripper radius (eqrad / eqballoon), >= 0
  bool balloon = false;       // eqballoon was used
};

GripperDesign DesignGripper(const GripperDesignInput& in);

}  // namespace interceptor
