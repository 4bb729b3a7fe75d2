// Autopilot emulation for one multirotor, as a cascade on the rigid body (the DJI A3 / PX4
// offboard interface): velocity error -> acceleration -> tilt and thrust -> torques.
//
//   inputs  the vehicle state (W), the latest VehicleCommand, the time (50-500 Hz)
//   outputs a force and a torque on the body's centre of mass, both in W [N, N m]
//
// Limits: horizontal speed (the challenge's 30 km/h), climb and descent rates, tilt, yaw rate.
// A command older than command_timeout makes the vehicle hold its position, as PX4 leaves
// offboard. It knows its nominal mass only: a grabbed load or a gust shows up as a tracking
// error, which is what the adaptive add-on (Algorithm 4) is for.
#pragma once

#include "core/scenario.h"
#include "core/vehicle.h"

namespace interceptor::sim {

struct AutopilotOutput {
  Vec3 force_W = Vec3::Zero();   // [N] thrust (and ground hold-down while disarmed)
  Vec3 torque_W = Vec3::Zero();  // [N m]
  double arm_target = 0;         // [m] slide position of the manipulator
  FlightMode active_mode = FlightMode::kHold;
  bool armed = false;
};

class AutopilotEmulator {
 public:
  AutopilotEmulator(const VehicleConfig& config, const Mat3& inertia_B);

  // One control step. `on_ground` is true while the skids touch the ground.
  AutopilotOutput Update(const VehicleState& state, const VehicleCommand& command, double t, bool on_ground, double dt);

  // Cuts the motors for good (a dead vehicle lands where it is, then stays disarmed).
  void Kill() { dead_ = true; }
  // Starts armed and airborne, holding yaw (for scripted scenes that place a vehicle in the air).
  void ArmInAir(double yaw) {
    armed_ = true;
    yaw_sp_ = yaw;
    yaw_initialised_ = true;
    v_integral_.setZero();
  }
  bool dead() const { return dead_; }
  bool armed() const { return armed_; }
  double yaw_setpoint() const { return yaw_sp_; }

  static constexpr double kArmSlideExtended = 0.3;  // [m]

 private:
  // The command the loops fly: a dead vehicle lands; a stale or non-finite command holds.
  VehicleCommand Effective(const VehicleCommand& given, double t) const;
  Vec3 VelocityToAcceleration(const Vec3& v_sp, const VehicleState& s, double dt);
  AutopilotOutput AttitudeAndThrust(const Vec3& a_sp, double yaw_rate_sp, const VehicleState& s, double dt);

  VehicleConfig cfg_;
  Mat3 J_;                          // [kg m^2] body inertia
  double kv_;                       // [1/s] velocity loop gain from the rise time
  Vec3 v_integral_ = Vec3::Zero();  // [m/s^2] integral of the velocity error
  Vec3 hold_p_W_ = Vec3::Zero();    // [m] position held in kHold
  bool holding_ = false;
  double yaw_sp_ = 0;  // [rad]
  bool yaw_initialised_ = false;
  bool armed_ = false;
  bool dead_ = false;
  bool landing_done_ = false;
  double touchdown_time_ = -1;
  bool takeoff_done_ = false;
};

}  // namespace interceptor::sim
