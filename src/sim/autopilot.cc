#include "sim/autopilot.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "sim/mjcf.h"

namespace interceptor::sim {

namespace {
constexpr double kRiseToTimeConstant = 2.302585;  // ln(10): a first-order step reaches 90 % in 2.3 tau
constexpr double kVelocityIntegralGain = 0.3;     // [1/s] on the velocity error (drag, load)
constexpr double kIntegralLimit = 2.0;            // [m/s^2]
constexpr double kIntegrationBand = 0.5;          // [m/s] integrate the error only inside this band
constexpr double kCapLookahead = 0.4;             // [s] how far ahead the speed cap is enforced
constexpr double kMaxHorizontalAccel = 5.0;       // [m/s^2]
constexpr double kMaxVerticalAccel = 4.0;         // [m/s^2]
constexpr double kHoldPositionGain = 1.0;         // [1/s] position -> velocity in hold
constexpr double kCommandBound = 1e3;             // [m/s, rad/s] a velocity command's components, its yaw rate
constexpr double kAttitudeNaturalFreq = 14.0;     // [rad/s] inner loop
constexpr double kAttitudeDamping = 0.9;
constexpr double kYawNaturalFreq = 5.0;                         // [rad/s]
constexpr double kTakeoffSpeed = 1.5;                           // [m/s]
constexpr double kLandingSpeed = 0.8;                           // [m/s]
constexpr double kLandingSlowAltitude = 1.5;                    // [m] slow down for touchdown below this
constexpr double kTouchdownSpeed = 0.4;                         // [m/s]
constexpr double kDisarmDelay = 0.5;                            // [s] on the ground before the motors stop
constexpr double kAltitudeTolerance = 0.15;                     // [m]
constexpr double kSkidHeight = -AirframeGeometry::kLegBottomZ;  // [m] CoM above ground when resting
}  // namespace

AutopilotEmulator::AutopilotEmulator(const VehicleConfig& config, const Mat3& inertia_B)
    : cfg_(config), J_(inertia_B), kv_(kRiseToTimeConstant / config.velocity_rise) {}

Vec3 AutopilotEmulator::VelocityToAcceleration(const Vec3& v_sp_in, const VehicleState& s, double dt) {
  // Saturate the set-point: horizontal speed cap, climb and descent limits.
  Vec3 v_sp = v_sp_in;
  const double h = v_sp.head<2>().norm();
  if (h > cfg_.max_speed) v_sp.head<2>() *= cfg_.max_speed / h;
  v_sp.z() = std::clamp(v_sp.z(), -cfg_.max_descent, cfg_.max_climb);

  const Vec3 e = v_sp - s.v_W;
  // Integrate only near the set-point (conditional anti-windup): the integral is for steady
  // disturbances (drag, a load), not for the transient.
  for (int k = 0; k < 3; ++k)
    if (std::abs(e[k]) < kIntegrationBand) v_integral_[k] += kVelocityIntegralGain * kv_ * e[k] * dt;
  v_integral_ = v_integral_.cwiseMax(-kIntegralLimit).cwiseMin(kIntegralLimit);
  Vec3 a = kv_ * e + v_integral_;
  const double ah = a.head<2>().norm();
  if (ah > kMaxHorizontalAccel) a.head<2>() *= kMaxHorizontalAccel / ah;
  a.z() = std::clamp(a.z(), -kMaxVerticalAccel, kMaxVerticalAccel);
  // Never accelerate past the cap: the acceleration along the current horizontal velocity is
  // limited to what brings the speed to the cap over the attitude loop's lag.
  const Vec2 vh = s.v_W.head<2>();
  const double speed = vh.norm();
  if (speed > 1e-3) {
    const Vec2 dir = vh / speed;
    const double along = a.head<2>().dot(dir);
    const double allowed = (cfg_.max_speed - speed) / kCapLookahead;
    if (along > allowed) a.head<2>() -= (along - allowed) * dir;
  }
  return a;
}

AutopilotOutput AutopilotEmulator::AttitudeAndThrust(const Vec3& a_sp, double yaw_rate_sp, const VehicleState& s,
                                                     double dt) {
  AutopilotOutput out;
  // Thrust direction: tilt limited.
  Vec3 f = a_sp + Vec3(0, 0, kGravity);
  if (f.z() < 0.2 * kGravity) f.z() = 0.2 * kGravity;
  const double tilt = std::atan2(f.head<2>().norm(), f.z());
  if (tilt > cfg_.max_tilt) {
    const double hmax = f.z() * std::tan(cfg_.max_tilt);
    f.head<2>() *= hmax / f.head<2>().norm();
  }
  yaw_sp_ = WrapAngle(yaw_sp_ + std::clamp(yaw_rate_sp, -cfg_.max_yaw_rate, cfg_.max_yaw_rate) * dt);
  const Vec3 z_des = f.normalized();
  const Vec3 x_c(std::cos(yaw_sp_), std::sin(yaw_sp_), 0);
  Vec3 y_des = z_des.cross(x_c);
  if (y_des.norm() < 1e-6) y_des = s.R_WB.col(1);
  y_des.normalize();
  Mat3 R_des;
  R_des.col(0) = y_des.cross(z_des);
  R_des.col(1) = y_des;
  R_des.col(2) = z_des;

  // Geometric attitude control on SO(3) (Lee et al.), body frame.
  const Mat3 E = 0.5 * (R_des.transpose() * s.R_WB - s.R_WB.transpose() * R_des);
  const Vec3 e_R(E(2, 1), E(0, 2), E(1, 0));
  const Vec3 w_des = s.R_WB.transpose() * Vec3(0, 0, yaw_rate_sp);
  const Vec3 kR(kAttitudeNaturalFreq * kAttitudeNaturalFreq, kAttitudeNaturalFreq * kAttitudeNaturalFreq,
                kYawNaturalFreq * kYawNaturalFreq);
  const Vec3 kW(2 * kAttitudeDamping * kAttitudeNaturalFreq, 2 * kAttitudeDamping * kAttitudeNaturalFreq,
                2 * kAttitudeDamping * kYawNaturalFreq);
  const Vec3 alpha = -kR.cwiseProduct(e_R) - kW.cwiseProduct(s.w_B - w_des);
  const Vec3 tau_B = J_ * alpha + s.w_B.cross(J_ * s.w_B);
  const double thrust = cfg_.mass * f.dot(s.R_WB.col(2));
  out.force_W = std::max(0.0, thrust) * s.R_WB.col(2);
  out.torque_W = s.R_WB * tau_B;
  return out;
}

VehicleCommand AutopilotEmulator::Effective(const VehicleCommand& given, double t) const {
  VehicleCommand cmd = given;
  // A command with a non-finite number is no command: the vehicle holds, as for a stale one,
  // whatever its link checked before (Autopilot.ANonFiniteCommandIsHeldLikeAStaleOne).
  const bool finite = AllFinite(cmd);
  if (!finite) cmd = VehicleCommand{};
  const bool stale = !finite || cmd.stamp < 0 || t - cmd.stamp > cfg_.command_timeout;
  if (dead_) {
    cmd.mode = FlightMode::kLand;  // the autopilot's own fail-safe: land where it is
    cmd.extend_arm = false;
  } else if (stale) {
    cmd.mode = FlightMode::kHold;
    cmd.v_W.setZero();
    cmd.yaw_rate = 0;
  }
  return cmd;
}

AutopilotOutput AutopilotEmulator::Update(const VehicleState& s, const VehicleCommand& cmd_in, double t, bool on_ground,
                                          double dt) {
  if (!yaw_initialised_) {
    yaw_sp_ = s.yaw;
    yaw_initialised_ = true;
  }
  const VehicleCommand cmd = Effective(cmd_in, t);

  AutopilotOutput out;
  // On the ground and disarmed: arm only for a take-off.
  if (!armed_) {
    if (cmd.mode == FlightMode::kTakeoff && !dead_) {
      armed_ = true;
      takeoff_done_ = false;
      landing_done_ = false;
      v_integral_.setZero();
      yaw_sp_ = s.yaw;
    } else {
      out.active_mode = cmd.mode;
      out.armed = false;
      return out;  // motors off
    }
  }

  Vec3 v_sp = Vec3::Zero();
  double yaw_rate_sp = 0;
  const double altitude = s.p_W.z() - kSkidHeight;
  if (cmd.mode != FlightMode::kHold) holding_ = false;
  switch (cmd.mode) {
    case FlightMode::kTakeoff: {
      const double err = cmd.takeoff_altitude - altitude;
      v_sp.z() = std::clamp(kHoldPositionGain * err * 1.5, -kTakeoffSpeed, kTakeoffSpeed);
      if (std::abs(err) < kAltitudeTolerance) takeoff_done_ = true;
      break;
    }
    case FlightMode::kVelocity:
      // Bounded far beyond any vehicle's limits (which the loops below apply) so that no finite
      // command overflows them: fuzz/sample_fuzz.cc feeds it every double.
      v_sp = cmd.v_W.cwiseMax(-kCommandBound).cwiseMin(kCommandBound);
      yaw_rate_sp = std::clamp(cmd.yaw_rate, -kCommandBound, kCommandBound);
      break;
    case FlightMode::kLand: v_sp.z() = altitude > kLandingSlowAltitude ? -kLandingSpeed : -kTouchdownSpeed; break;
    case FlightMode::kHold:
      if (!holding_) {
        hold_p_W_ = s.p_W;
        holding_ = true;
      }
      v_sp = kHoldPositionGain * (hold_p_W_ - s.p_W);
      break;
  }
  const Vec3 a_sp = VelocityToAcceleration(v_sp, s, dt);
  out = AttitudeAndThrust(a_sp, yaw_rate_sp, s, dt);
  out.active_mode = cmd.mode;
  out.armed = true;
  // The manipulator extends only in the air, and retracts for landing.
  out.arm_target = (cmd.extend_arm && !on_ground && cmd.mode != FlightMode::kLand) ? kArmSlideExtended : 0.0;

  // Touchdown: on the ground while landing for a moment -> disarm.
  if (cmd.mode == FlightMode::kLand && on_ground) {
    if (touchdown_time_ < 0) touchdown_time_ = t;
    if (t - touchdown_time_ > kDisarmDelay) {
      armed_ = false;
      landing_done_ = true;
      out = AutopilotOutput{};
      out.active_mode = FlightMode::kLand;
    }
  } else {
    touchdown_time_ = -1;
  }
  return out;
}

}  // namespace interceptor::sim
