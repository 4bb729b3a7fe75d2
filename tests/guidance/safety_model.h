// A point-mass stand-in for a vehicle under the autopilot emulation: the velocity follows the
// command with a first-order lag and an acceleration limit; the command is capped like the
// autopilot caps it. Used by the geofence and avoidance episode tests.
#pragma once

#include <algorithm>

#include "core/frames.h"

namespace interceptor::testing {

struct PointVehicle {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  double tau = 0.43;        // [s] as the autopilot's 1 s rise time
  double a_max = 5.0;       // [m/s^2] horizontal, as the autopilot emulation limits it
  double az_max = 4.0;      // [m/s^2] vertical, limited apart from the horizontal
  double v_cap = 30 / 3.6;  // [m/s] horizontal
  void Step(Vec3 cmd, double dt) {
    const double h = cmd.head<2>().norm();
    if (h > v_cap) cmd.head<2>() *= v_cap / h;
    cmd.z() = std::clamp(cmd.z(), -2.0, 3.0);
    Vec3 a = (cmd - v) / tau;
    const double ah = a.head<2>().norm();
    if (ah > a_max) a.head<2>() *= a_max / ah;
    a.z() = std::clamp(a.z(), -az_max, az_max);
    v += a * dt;
    p += v * dt;
  }
};

}  // namespace interceptor::testing
