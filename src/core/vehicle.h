// The vehicle interface: what the autonomy commands and what it reads back. It is shaped like
// the DJI A3 / PX4 offboard interface: a world-frame velocity and a yaw rate, plus take-off,
// land and arm extension. The simulator's autopilot emulation and a real autopilot bridge both
// take this type.
#pragma once

#include <cmath>
#include <string>

#include "core/frames.h"

namespace interceptor {

enum class FlightMode { kVelocity, kTakeoff, kLand, kHold };
const char* ToString(FlightMode m);

struct VehicleCommand {
  double stamp = -1;  // [s] when it was sent; commands older than 0.5 s make the vehicle hold
  FlightMode mode = FlightMode::kHold;
  Vec3 v_W = Vec3::Zero();      // [m/s] desired velocity in W (kVelocity)
  double yaw_rate = 0;          // [rad/s] desired yaw rate about W z
  double takeoff_altitude = 3;  // [m] above ground (kTakeoff)
  bool extend_arm = false;      // manipulator out (only honoured in the air)
};

// Every number of the command is finite (a NaN would pass any clamp and reach the physics).
inline bool AllFinite(const VehicleCommand& c) {
  return std::isfinite(c.stamp) && c.v_W.allFinite() && std::isfinite(c.yaw_rate) && std::isfinite(c.takeoff_altitude);
}

struct VehicleState {
  double stamp = 0;         // [s]
  Vec3 p_W = Vec3::Zero();  // [m] centre of mass in W
  Vec3 v_W = Vec3::Zero();  // [m/s]
  Mat3 R_WB = Mat3::Identity();
  Vec3 w_B = Vec3::Zero();  // [rad/s] body rates
  double yaw = 0;           // [rad] ENU heading of body x
  bool armed = false;
  bool airborne = false;
  bool arm_extended = false;
  bool limit_switch = false;  // the grabber's basket switches report a load of >= 50 g
  bool dead = false;          // the vehicle stopped taking commands (fault)
  // The state is fresh: false when the link to the autopilot is stale or lost (its frames stopped),
  // and the agent then holds (Agent::Step) while the autopilot's own failsafe is in charge.
  bool link_ok = true;
};

}  // namespace interceptor
