// A companion (MavlinkVehicle) and an autopilot (EmulatedAutopilot) joined by an in-memory link,
// with a point-mass vehicle under the autopilot for the vehicle tests: it climbs, moves and
// lands as the autopilot's VehicleCommand says, at the rates of the simulator's flight controller
// but without its dynamics.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "vehicle/emulated_autopilot.h"
#include "vehicle/mavlink_vehicle.h"

namespace interceptor::vehicle::testing {

struct PointMass {
  VehicleState s;
  double rest_z = 0;  // [m] its centre's height on the ground: take-off altitudes are above it
  double touchdown_s = -1;
  void Step(const VehicleCommand& c, double t, double dt) {
    if (!s.armed && c.mode == FlightMode::kTakeoff) s.armed = true;
    Vec3 v = Vec3::Zero();
    double yaw_rate = 0;
    if (s.armed) {
      switch (c.mode) {
        case FlightMode::kTakeoff:
          v.z() = std::clamp(2.0 * (c.takeoff_altitude + rest_z - s.p_W.z()), -1.5, 1.5);
          break;
        case FlightMode::kVelocity:
          v = c.v_W;
          yaw_rate = c.yaw_rate;
          break;
        case FlightMode::kHold: break;
        case FlightMode::kLand: v.z() = -0.8; break;
      }
    }
    if (!s.airborne && v.z() <= 0) v.setZero();
    s.v_W = v;
    s.p_W += v * dt;
    s.p_W.z() = std::max(rest_z, s.p_W.z());
    s.airborne = s.p_W.z() > rest_z + 0.05;
    s.yaw = WrapAngle(s.yaw + yaw_rate * dt);
    s.R_WB = RotZ(s.yaw);
    s.w_B = Vec3(0, 0, yaw_rate);
    if (s.armed && !s.airborne && c.mode == FlightMode::kLand) {
      if (touchdown_s < 0) touchdown_s = t;
      if (t - touchdown_s > 0.5) s.armed = false;
    } else {
      touchdown_s = -1;
    }
    s.stamp = t;
  }
};

struct Bench {
  static constexpr double kDt = 0.02;
  MavlinkVehicle companion;
  EmulatedAutopilot autopilot;
  PointMass body;
  double t = 0;
  bool uplink = true, downlink = true;  // cut either way to lose the link
  // A transport each way (tests/vehicle/byte_link_test.cc); none: the bytes go straight across.
  using Pipe = std::function<std::vector<std::uint8_t>(const std::vector<std::uint8_t>&)>;
  Pipe up_pipe, down_pipe;
  VehicleCommand physics;  // the autopilot's last command to the vehicle

  Bench(Autopilot a, const Vec3& p_W_start, std::optional<mavlink::SigningKey> key = std::nullopt)
      : companion(Options(a, p_W_start, key)), autopilot(a, 1, p_W_start, key) {
    body.s.p_W = p_W_start;
    body.rest_z = p_W_start.z();
  }
  static MavlinkVehicleOptions Options(Autopilot a, const Vec3& origin, std::optional<mavlink::SigningKey> key) {
    MavlinkVehicleOptions o;
    o.autopilot = a;
    o.target_system = 1;
    o.p_W_origin = origin;
    o.key = key;
    o.unix_us_at_zero = 1'767'225'600'000'000ULL;
    return o;
  }
  // One tick with the agent asking for `cmd`.
  void Tick(VehicleCommand cmd) {
    t += kDt;
    cmd.stamp = t;
    const auto up = companion.Command(cmd, t);
    if (uplink) autopilot.Receive(up_pipe ? up_pipe(up) : up, t);
    physics = autopilot.Update(t, body.s);
    body.Step(physics, t, kDt);
    const auto down = autopilot.Publish(t, body.s);
    if (downlink) companion.Receive(down_pipe ? down_pipe(down) : down, t);
  }
  void Fly(const VehicleCommand& cmd, double seconds) {
    for (double end = t + seconds; t < end - 1e-9;) Tick(cmd);
  }
  // Ticks until `done` or the time is up; true when done.
  template <class Done>
  bool FlyUntil(const VehicleCommand& cmd, double seconds, Done done) {
    for (double end = t + seconds; t < end - 1e-9;) {
      Tick(cmd);
      if (done()) return true;
    }
    return false;
  }
};

inline VehicleCommand Takeoff(double altitude) {
  VehicleCommand c;
  c.mode = FlightMode::kTakeoff;
  c.takeoff_altitude = altitude;
  return c;
}
inline VehicleCommand Velocity(const Vec3& v_W, double yaw_rate = 0) {
  VehicleCommand c;
  c.mode = FlightMode::kVelocity;
  c.v_W = v_W;
  c.yaw_rate = yaw_rate;
  return c;
}
inline VehicleCommand Mode(FlightMode m) {
  VehicleCommand c;
  c.mode = m;
  return c;
}

}  // namespace interceptor::vehicle::testing
