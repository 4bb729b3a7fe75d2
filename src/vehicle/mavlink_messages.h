// The MAVLink messages and enum values the vehicle backends use, written from MAVLink's message
// definitions (message_definitions/v1.0/minimal.xml and common.xml of github.com/mavlink/mavlink
// at commit de1e078a, 2026-07-22). Each struct lists its fields in the XML's order; the codec
// (mavlink_codec.h) derives the wire order, the lengths and CRC_EXTRA from that list.
//
// Units and frames are MAVLink's: LOCAL_NED positions and velocities (north, east, down) [m, m/s],
// FRD body rates [rad/s], quaternions w, x, y, z from NED to FRD. The conversion to W lives in
// core/frames (EnuToNed and its kin), called only by the backends.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <tuple>

#include "vehicle/mavlink_codec.h"

namespace interceptor::mavlink {

struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr std::string_view kName = "HEARTBEAT";
  std::uint8_t type = 0;       // MAV_TYPE
  std::uint8_t autopilot = 0;  // MAV_AUTOPILOT
  std::uint8_t base_mode = 0;  // MAV_MODE_FLAG bits
  std::uint32_t custom_mode = 0;
  std::uint8_t system_status = 0;  // MAV_STATE
  std::uint8_t mavlink_version = 3;
  static constexpr auto Fields() {
    return std::tuple{Base("type", &Heartbeat::type),
                      Base("autopilot", &Heartbeat::autopilot),
                      Base("base_mode", &Heartbeat::base_mode),
                      Base("custom_mode", &Heartbeat::custom_mode),
                      Base("system_status", &Heartbeat::system_status),
                      Base("mavlink_version", &Heartbeat::mavlink_version)};
  }
};

struct SysStatus {
  static constexpr std::uint32_t kId = 1;
  static constexpr std::string_view kName = "SYS_STATUS";
  std::uint32_t onboard_control_sensors_present = 0;
  std::uint32_t onboard_control_sensors_enabled = 0;
  std::uint32_t onboard_control_sensors_health = 0;
  std::uint16_t load = 0;              // [d%]
  std::uint16_t voltage_battery = 0;   // [mV], UINT16_MAX: unknown
  std::int16_t current_battery = -1;   // [cA], -1: unknown
  std::int8_t battery_remaining = -1;  // [%], -1: unknown
  std::uint16_t drop_rate_comm = 0;
  std::uint16_t errors_comm = 0;
  std::uint16_t errors_count1 = 0;
  std::uint16_t errors_count2 = 0;
  std::uint16_t errors_count3 = 0;
  std::uint16_t errors_count4 = 0;
  std::uint32_t onboard_control_sensors_present_extended = 0;
  std::uint32_t onboard_control_sensors_enabled_extended = 0;
  std::uint32_t onboard_control_sensors_health_extended = 0;
  static constexpr auto Fields() {
    using S = SysStatus;
    return std::tuple{
        Base("onboard_control_sensors_present", &S::onboard_control_sensors_present),
        Base("onboard_control_sensors_enabled", &S::onboard_control_sensors_enabled),
        Base("onboard_control_sensors_health", &S::onboard_control_sensors_health),
        Base("load", &S::load),
        Base("voltage_battery", &S::voltage_battery),
        Base("current_battery", &S::current_battery),
        Base("battery_remaining", &S::battery_remaining),
        Base("drop_rate_comm", &S::drop_rate_comm),
        Base("errors_comm", &S::errors_comm),
        Base("errors_count1", &S::errors_count1),
        Base("errors_count2", &S::errors_count2),
        Base("errors_count3", &S::errors_count3),
        Base("errors_count4", &S::errors_count4),
        Extension("onboard_control_sensors_present_extended", &S::onboard_control_sensors_present_extended),
        Extension("onboard_control_sensors_enabled_extended", &S::onboard_control_sensors_enabled_extended),
        Extension("onboard_control_sensors_health_extended", &S::onboard_control_sensors_health_extended)};
  }
};

struct AttitudeQuaternion {
  static constexpr std::uint32_t kId = 31;
  static constexpr std::string_view kName = "ATTITUDE_QUATERNION";
  std::uint32_t time_boot_ms = 0;
  float q1 = 1, q2 = 0, q3 = 0, q4 = 0;               // w, x, y, z of R_NF
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  // [rad/s] FRD
  std::array<float, 4> repr_offset_q{};
  static constexpr auto Fields() {
    using S = AttitudeQuaternion;
    return std::tuple{Base("time_boot_ms", &S::time_boot_ms),
                      Base("q1", &S::q1),
                      Base("q2", &S::q2),
                      Base("q3", &S::q3),
                      Base("q4", &S::q4),
                      Base("rollspeed", &S::rollspeed),
                      Base("pitchspeed", &S::pitchspeed),
                      Base("yawspeed", &S::yawspeed),
                      Extension("repr_offset_q", &S::repr_offset_q)};
  }
};

struct LocalPositionNed {
  static constexpr std::uint32_t kId = 32;
  static constexpr std::string_view kName = "LOCAL_POSITION_NED";
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0;     // [m] NED
  float vx = 0, vy = 0, vz = 0;  // [m/s] NED
  static constexpr auto Fields() {
    using S = LocalPositionNed;
    return std::tuple{Base("time_boot_ms", &S::time_boot_ms),
                      Base("x", &S::x),
                      Base("y", &S::y),
                      Base("z", &S::z),
                      Base("vx", &S::vx),
                      Base("vy", &S::vy),
                      Base("vz", &S::vz)};
  }
};

struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr std::string_view kName = "COMMAND_LONG";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint16_t command = 0;  // MAV_CMD
  std::uint8_t confirmation = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0, param5 = 0, param6 = 0, param7 = 0;
  static constexpr auto Fields() {
    using S = CommandLong;
    return std::tuple{Base("target_system", &S::target_system),
                      Base("target_component", &S::target_component),
                      Base("command", &S::command),
                      Base("confirmation", &S::confirmation),
                      Base("param1", &S::param1),
                      Base("param2", &S::param2),
                      Base("param3", &S::param3),
                      Base("param4", &S::param4),
                      Base("param5", &S::param5),
                      Base("param6", &S::param6),
                      Base("param7", &S::param7)};
  }
};

struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr std::string_view kName = "COMMAND_ACK";
  std::uint16_t command = 0;
  std::uint8_t result = 0;  // MAV_RESULT
  std::uint8_t progress = 0;
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  static constexpr auto Fields() {
    using S = CommandAck;
    return std::tuple{Base("command", &S::command),
                      Base("result", &S::result),
                      Extension("progress", &S::progress),
                      Extension("result_param2", &S::result_param2),
                      Extension("target_system", &S::target_system),
                      Extension("target_component", &S::target_component)};
  }
};

struct SetPositionTargetLocalNed {
  static constexpr std::uint32_t kId = 84;
  static constexpr std::string_view kName = "SET_POSITION_TARGET_LOCAL_NED";
  std::uint32_t time_boot_ms = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t coordinate_frame = 0;  // MAV_FRAME
  std::uint16_t type_mask = 0;        // POSITION_TARGET_TYPEMASK: the fields to ignore
  float x = 0, y = 0, z = 0;
  float vx = 0, vy = 0, vz = 0;
  float afx = 0, afy = 0, afz = 0;
  float yaw = 0, yaw_rate = 0;
  static constexpr auto Fields() {
    using S = SetPositionTargetLocalNed;
    return std::tuple{Base("time_boot_ms", &S::time_boot_ms),
                      Base("target_system", &S::target_system),
                      Base("target_component", &S::target_component),
                      Base("coordinate_frame", &S::coordinate_frame),
                      Base("type_mask", &S::type_mask),
                      Base("x", &S::x),
                      Base("y", &S::y),
                      Base("z", &S::z),
                      Base("vx", &S::vx),
                      Base("vy", &S::vy),
                      Base("vz", &S::vz),
                      Base("afx", &S::afx),
                      Base("afy", &S::afy),
                      Base("afz", &S::afz),
                      Base("yaw", &S::yaw),
                      Base("yaw_rate", &S::yaw_rate)};
  }
};

struct ExtendedSysState {
  static constexpr std::uint32_t kId = 245;
  static constexpr std::string_view kName = "EXTENDED_SYS_STATE";
  std::uint8_t vtol_state = 0;
  std::uint8_t landed_state = 0;  // MAV_LANDED_STATE
  static constexpr auto Fields() {
    using S = ExtendedSysState;
    return std::tuple{Base("vtol_state", &S::vtol_state), Base("landed_state", &S::landed_state)};
  }
};

struct StatusText {
  static constexpr std::uint32_t kId = 253;
  static constexpr std::string_view kName = "STATUSTEXT";
  std::uint8_t severity = 0;  // MAV_SEVERITY
  std::array<char, 50> text{};
  std::uint16_t id = 0;
  std::uint8_t chunk_seq = 0;
  static constexpr auto Fields() {
    using S = StatusText;
    return std::tuple{Base("severity", &S::severity), Base("text", &S::text), Extension("id", &S::id),
                      Extension("chunk_seq", &S::chunk_seq)};
  }
};

// Every message above: the parser checks a frame's CRC only for these.
using KnownMessages = std::tuple<Heartbeat, SysStatus, AttitudeQuaternion, LocalPositionNed, CommandLong, CommandAck,
                                 SetPositionTargetLocalNed, ExtendedSysState, StatusText>;

struct MessageInfo {
  std::uint32_t id = 0;
  std::string_view name;
  std::uint8_t crc_extra = 0;
  std::size_t base_length = 0;
  std::size_t full_length = 0;
};
// The table entry of a known message id, or nothing.
std::optional<MessageInfo> FindMessage(std::uint32_t id);

// --- Enum values (common.xml / minimal.xml) ------------------------------------------------------
enum MavType : std::uint8_t { kMavTypeGcs = 6, kMavTypeQuadrotor = 2, kMavTypeOnboardController = 18 };
enum MavAutopilot : std::uint8_t { kMavAutopilotArdupilotmega = 3, kMavAutopilotInvalid = 8, kMavAutopilotPx4 = 12 };
enum MavModeFlag : std::uint8_t { kMavModeFlagCustomModeEnabled = 1, kMavModeFlagSafetyArmed = 128 };
enum MavState : std::uint8_t {
  kMavStateStandby = 3,
  kMavStateActive = 4,
  kMavStateCritical = 5,
  kMavStateFlightTermination = 7
};
enum MavComponent : std::uint8_t { kMavCompIdAutopilot1 = 1, kMavCompIdOnboardComputer = 191 };
enum MavFrame : std::uint8_t { kMavFrameLocalNed = 1 };
enum MavLandedState : std::uint8_t {
  kMavLandedStateUndefined = 0,
  kMavLandedStateOnGround = 1,
  kMavLandedStateInAir = 2,
  kMavLandedStateTakeoff = 3,
  kMavLandedStateLanding = 4
};
enum MavSeverity : std::uint8_t { kMavSeverityWarning = 4, kMavSeverityInfo = 6 };
enum MavCmd : std::uint16_t {
  kMavCmdNavLand = 21,
  kMavCmdNavTakeoff = 22,
  kMavCmdDoSetMode = 176,
  kMavCmdComponentArmDisarm = 400,
};
enum MavResult : std::uint8_t {
  kMavResultAccepted = 0,
  kMavResultTemporarilyRejected = 1,
  kMavResultDenied = 2,
  kMavResultUnsupported = 3,
  kMavResultFailed = 4,
  kMavResultInProgress = 5,
};
// POSITION_TARGET_TYPEMASK bits (set: ignore that field).
inline constexpr std::uint16_t kIgnorePosition = 1 | 2 | 4;
inline constexpr std::uint16_t kIgnoreVelocity = 8 | 16 | 32;
inline constexpr std::uint16_t kIgnoreAcceleration = 64 | 128 | 256;
inline constexpr std::uint16_t kIgnoreYaw = 1024;
inline constexpr std::uint16_t kIgnoreYawRate = 2048;
// A velocity and yaw-rate set-point: position, acceleration and yaw ignored (0x5C7).
inline constexpr std::uint16_t kVelocityYawRateMask = kIgnorePosition | kIgnoreAcceleration | kIgnoreYaw;

}  // namespace interceptor::mavlink
