#include "vehicle/px4_dds.h"

#include <cmath>
#include <limits>
#include <string_view>

namespace interceptor::vehicle::px4 {

namespace mav = interceptor::mavlink;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

const char* Path(Topic t) {
  switch (t) {
    case Topic::kOffboardControlMode: return "fmu/in/offboard_control_mode";
    case Topic::kTrajectorySetpoint: return "fmu/in/trajectory_setpoint";
    case Topic::kVehicleCommand: return "fmu/in/vehicle_command";
    case Topic::kVehicleCommandAck: return "fmu/out/vehicle_command_ack";
    case Topic::kVehicleOdometry: return "fmu/out/vehicle_odometry";
    case Topic::kVehicleStatus: return "fmu/out/vehicle_status";
    case Topic::kVehicleLandDetected: return "fmu/out/vehicle_land_detected";
  }
  return "";
}

std::uint32_t Ms(std::uint64_t t_us) { return static_cast<std::uint32_t>(t_us / 1000); }
}  // namespace

std::uint8_t SystemIdOfNamespace(const std::string& ns) {
  constexpr std::string_view kPrefix = "px4_";
  if (!ns.starts_with(kPrefix) || ns.size() == kPrefix.size() || ns.size() > kPrefix.size() + 3) return 1;
  int n = 0;
  for (char c : ns.substr(kPrefix.size())) {
    if (c < '0' || c > '9') return 1;
    n = n * 10 + (c - '0');
  }
  return n < 255 ? static_cast<std::uint8_t>(n + 1) : 1;
}

std::string NamespaceOfInstance(int instance) { return instance == 0 ? "" : "px4_" + std::to_string(instance); }

bool ToAutopilot(Topic t) {
  switch (t) {
    case Topic::kOffboardControlMode:
    case Topic::kTrajectorySetpoint:
    case Topic::kVehicleCommand: return true;
    case Topic::kVehicleCommandAck:
    case Topic::kVehicleOdometry:
    case Topic::kVehicleStatus:
    case Topic::kVehicleLandDetected: return false;
  }
  return false;
}

std::string DdsTopicName(Topic t, const std::string& ns) { return "rt/" + (ns.empty() ? "" : ns + "/") + Path(t); }

const char* DdsTypeName(Topic t) {
  switch (t) {
    case Topic::kOffboardControlMode: return "px4_msgs::msg::dds_::OffboardControlMode_";
    case Topic::kTrajectorySetpoint: return "px4_msgs::msg::dds_::TrajectorySetpoint_";
    case Topic::kVehicleCommand: return "px4_msgs::msg::dds_::VehicleCommand_";
    case Topic::kVehicleCommandAck: return "px4_msgs::msg::dds_::VehicleCommandAck_";
    case Topic::kVehicleOdometry: return "px4_msgs::msg::dds_::VehicleOdometry_";
    case Topic::kVehicleStatus: return "px4_msgs::msg::dds_::VehicleStatus_";
    case Topic::kVehicleLandDetected: return "px4_msgs::msg::dds_::VehicleLandDetected_";
  }
  return "";
}

Qos AutopilotQos(Topic t) {
  if (ToAutopilot(t)) return {/*reliable=*/false, /*transient_local=*/false, /*depth=*/1};  // its readers
  return {/*reliable=*/false, /*transient_local=*/true, /*depth=*/1};                       // its writers
}

Qos CompanionQos(Topic t) {
  if (ToAutopilot(t)) return {/*reliable=*/true, /*transient_local=*/false, /*depth=*/10};  // our writers
  return {/*reliable=*/false, /*transient_local=*/true, /*depth=*/5};                       // our readers
}

AutopilotMode ModeOfNavState(std::uint8_t nav_state) {
  switch (nav_state) {
    case kNavStateOffboard: return AutopilotMode::kOffboard;
    case kNavStateAutoTakeoff: return AutopilotMode::kTakeoff;
    case kNavStateAutoLoiter: return AutopilotMode::kHold;
    case kNavStateAutoLand: return AutopilotMode::kLand;
    case kNavStateManual:
    case kNavStateAltctl:
    case kNavStatePosctl:
    case kNavStateStab: return AutopilotMode::kManual;
    default: return AutopilotMode::kUnknown;
  }
}

std::uint8_t NavStateOf(AutopilotMode m) {
  switch (m) {
    case AutopilotMode::kOffboard: return kNavStateOffboard;
    case AutopilotMode::kTakeoff: return kNavStateAutoTakeoff;
    case AutopilotMode::kHold: return kNavStateAutoLoiter;
    case AutopilotMode::kLand: return kNavStateAutoLand;
    case AutopilotMode::kManual: return kNavStatePosctl;
    case AutopilotMode::kUnknown: return kNavStateManual;
  }
  return kNavStateManual;
}

VehicleCommand ToVehicleCommand(const mav::CommandLong& c, std::uint64_t t_us, std::uint8_t source_system,
                                std::uint8_t source_component) {
  VehicleCommand v{};
  v.timestamp = t_us;
  v.param1 = c.param1;
  v.param2 = c.param2;
  v.param3 = c.param3;
  v.param4 = c.param4;
  v.param5 = c.param5;
  v.param6 = c.param6;
  v.param7 = c.param7;
  v.command = c.command;
  v.target_system = c.target_system;
  v.target_component = c.target_component;
  v.source_system = source_system;
  v.source_component = source_component;
  v.confirmation = c.confirmation;
  v.from_external = true;
  return v;
}

mav::CommandLong FromVehicleCommand(const VehicleCommand& v) {
  mav::CommandLong c;
  c.target_system = v.target_system;
  c.target_component = v.target_component;
  c.command = static_cast<std::uint16_t>(v.command);
  c.confirmation = v.confirmation;
  c.param1 = v.param1;
  c.param2 = v.param2;
  c.param3 = v.param3;
  c.param4 = v.param4;
  c.param5 = static_cast<float>(v.param5);
  c.param6 = static_cast<float>(v.param6);
  c.param7 = v.param7;
  return c;
}

TrajectorySetpoint ToTrajectorySetpoint(const mav::SetPositionTargetLocalNed& sp, std::uint64_t t_us) {
  TrajectorySetpoint t{};
  t.timestamp = t_us;
  const auto given = [&](std::uint16_t bits) { return (sp.type_mask & bits) == 0; };
  const std::array<float, 3> p = {sp.x, sp.y, sp.z}, v = {sp.vx, sp.vy, sp.vz}, a = {sp.afx, sp.afy, sp.afz};
  for (int i = 0; i < 3; ++i) {
    t.position[i] = given(mav::kIgnorePosition) ? p[static_cast<std::size_t>(i)] : kNaN;
    t.velocity[i] = given(mav::kIgnoreVelocity) ? v[static_cast<std::size_t>(i)] : kNaN;
    t.acceleration[i] = given(mav::kIgnoreAcceleration) ? a[static_cast<std::size_t>(i)] : kNaN;
    t.jerk[i] = kNaN;
  }
  t.yaw = given(mav::kIgnoreYaw) ? sp.yaw : kNaN;
  t.yawspeed = given(mav::kIgnoreYawRate) ? sp.yaw_rate : kNaN;
  return t;
}

OffboardControlMode VelocityControlMode(std::uint64_t t_us) {
  OffboardControlMode m{};
  m.timestamp = t_us;
  m.velocity = true;
  return m;
}

mav::SetPositionTargetLocalNed FromTrajectorySetpoint(const TrajectorySetpoint& t, std::uint8_t target_system) {
  mav::SetPositionTargetLocalNed sp;
  sp.time_boot_ms = Ms(t.timestamp);
  sp.target_system = target_system;
  sp.target_component = mav::kMavCompIdAutopilot1;
  sp.coordinate_frame = mav::kMavFrameLocalNed;
  const auto all_given = [](const float* f) {
    return std::isfinite(f[0]) && std::isfinite(f[1]) && std::isfinite(f[2]);
  };
  std::uint16_t mask = 0;
  if (!all_given(t.position)) mask |= mav::kIgnorePosition;
  if (!all_given(t.velocity)) mask |= mav::kIgnoreVelocity;
  if (!all_given(t.acceleration)) mask |= mav::kIgnoreAcceleration;
  if (!std::isfinite(t.yaw)) mask |= mav::kIgnoreYaw;
  if (!std::isfinite(t.yawspeed)) mask |= mav::kIgnoreYawRate;
  sp.type_mask = mask;
  const auto value = [](float f) { return std::isfinite(f) ? f : 0.0F; };
  sp.x = value(t.position[0]), sp.y = value(t.position[1]), sp.z = value(t.position[2]);
  sp.vx = value(t.velocity[0]), sp.vy = value(t.velocity[1]), sp.vz = value(t.velocity[2]);
  sp.afx = value(t.acceleration[0]), sp.afy = value(t.acceleration[1]), sp.afz = value(t.acceleration[2]);
  sp.yaw = value(t.yaw);
  sp.yaw_rate = value(t.yawspeed);
  return sp;
}

VehicleOdometry ToOdometry(const mav::LocalPositionNed& p, const mav::AttitudeQuaternion& q, std::uint64_t t_us) {
  VehicleOdometry o{};
  o.timestamp = t_us;
  o.timestamp_sample = t_us;
  o.pose_frame = kPoseFrameNed;
  o.position[0] = p.x, o.position[1] = p.y, o.position[2] = p.z;
  o.q[0] = q.q1, o.q[1] = q.q2, o.q[2] = q.q3, o.q[3] = q.q4;
  o.velocity_frame = kVelocityFrameNed;
  o.velocity[0] = p.vx, o.velocity[1] = p.vy, o.velocity[2] = p.vz;
  o.angular_velocity[0] = q.rollspeed, o.angular_velocity[1] = q.pitchspeed, o.angular_velocity[2] = q.yawspeed;
  for (int i = 0; i < 3; ++i) o.position_variance[i] = o.orientation_variance[i] = o.velocity_variance[i] = 0;
  o.quality = 100;
  return o;
}

std::pair<mav::LocalPositionNed, mav::AttitudeQuaternion> FromOdometry(const VehicleOdometry& o) {
  mav::LocalPositionNed p;
  p.time_boot_ms = Ms(o.timestamp_sample);
  p.x = o.position[0], p.y = o.position[1], p.z = o.position[2];
  p.vx = o.velocity[0], p.vy = o.velocity[1], p.vz = o.velocity[2];
  mav::AttitudeQuaternion q;
  q.time_boot_ms = p.time_boot_ms;
  q.q1 = o.q[0], q.q2 = o.q[1], q.q3 = o.q[2], q.q4 = o.q[3];
  q.rollspeed = o.angular_velocity[0], q.pitchspeed = o.angular_velocity[1], q.yawspeed = o.angular_velocity[2];
  return {p, q};
}

VehicleStatus ToStatus(const mav::Heartbeat& hb, std::uint8_t system_id, std::uint64_t t_us) {
  VehicleStatus s{};
  s.timestamp = t_us;
  s.arming_state = (hb.base_mode & mav::kMavModeFlagSafetyArmed) ? kArmingStateArmed : kArmingStateDisarmed;
  s.nav_state = hb.system_status == mav::kMavStateFlightTermination
                    ? kNavStateTermination
                    : NavStateOf(ModeOf(Autopilot::kPx4, hb.custom_mode));
  s.nav_state_user_intention = s.nav_state;
  s.nav_state_timestamp = t_us;
  s.vehicle_type = kVehicleTypeRotaryWing;
  s.system_type = mav::kMavTypeQuadrotor;
  s.system_id = system_id;
  s.component_id = mav::kMavCompIdAutopilot1;
  s.pre_flight_checks_pass = true;
  s.power_input_valid = true;
  return s;
}

mav::Heartbeat FromStatus(const VehicleStatus& s) {
  mav::Heartbeat hb;
  hb.type = s.system_type;
  hb.autopilot = mav::kMavAutopilotPx4;
  const bool armed = s.arming_state == kArmingStateArmed;
  hb.base_mode =
      static_cast<std::uint8_t>(mav::kMavModeFlagCustomModeEnabled | (armed ? mav::kMavModeFlagSafetyArmed : 0));
  hb.custom_mode = CustomMode(Autopilot::kPx4, ModeOfNavState(s.nav_state));
  hb.system_status = s.nav_state == kNavStateTermination ? mav::kMavStateFlightTermination
                     : armed                             ? mav::kMavStateActive
                                                         : mav::kMavStateStandby;
  return hb;
}

VehicleLandDetected ToLandDetected(const mav::ExtendedSysState& es, std::uint64_t t_us) {
  VehicleLandDetected l{};
  l.timestamp = t_us;
  l.landed = es.landed_state == mav::kMavLandedStateOnGround;
  l.maybe_landed = l.ground_contact = l.at_rest = l.landed;
  return l;
}

mav::ExtendedSysState FromLandDetected(const VehicleLandDetected& l) {
  mav::ExtendedSysState es;
  es.landed_state = l.landed ? mav::kMavLandedStateOnGround : mav::kMavLandedStateInAir;
  return es;
}

VehicleCommandAck ToAck(const mav::CommandAck& a, std::uint64_t t_us) {
  VehicleCommandAck v{};
  v.timestamp = t_us;
  v.command = a.command;
  v.result = a.result;
  v.result_param1 = a.progress;
  v.result_param2 = a.result_param2;
  v.target_system = a.target_system;
  v.target_component = a.target_component;
  return v;
}

mav::CommandAck FromAck(const VehicleCommandAck& v) {
  mav::CommandAck a;
  a.command = static_cast<std::uint16_t>(v.command);
  a.result = v.result;
  a.progress = v.result_param1;
  a.result_param2 = v.result_param2;
  a.target_system = v.target_system;
  a.target_component = static_cast<std::uint8_t>(v.target_component);
  return a;
}

}  // namespace interceptor::vehicle::px4
