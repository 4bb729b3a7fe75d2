#include "vehicle/autopilot_modes.h"

#include <cmath>

namespace interceptor::vehicle {
namespace {

// PX4's main and sub modes (src/modules/commander/px4_custom_mode.h).
constexpr std::uint32_t kPx4Manual = 1, kPx4Posctl = 3, kPx4Auto = 4, kPx4Offboard = 6;
constexpr std::uint32_t kPx4AutoTakeoff = 2, kPx4AutoLoiter = 3, kPx4AutoLand = 6;
constexpr std::uint32_t Px4(std::uint32_t main, std::uint32_t sub = 0) { return main << 16 | sub << 24; }

// ArduPilot Copter's mode numbers (ArduCopter/mode.h).
constexpr std::uint32_t kApStabilize = 0, kApGuided = 4, kApLoiter = 5, kApLand = 9, kApBrake = 17;

}  // namespace

const char* ToString(Autopilot a) {
  switch (a) {
    case Autopilot::kPx4: return "px4";
    case Autopilot::kArduPilot: return "ardupilot";
  }
  return "?";
}

const char* ToString(AutopilotMode m) {
  switch (m) {
    case AutopilotMode::kUnknown: return "unknown";
    case AutopilotMode::kOffboard: return "offboard";
    case AutopilotMode::kTakeoff: return "takeoff";
    case AutopilotMode::kHold: return "hold";
    case AutopilotMode::kLand: return "land";
    case AutopilotMode::kManual: return "manual";
  }
  return "?";
}

std::uint32_t CustomMode(Autopilot a, AutopilotMode m) {
  if (a == Autopilot::kPx4) {
    switch (m) {
      case AutopilotMode::kOffboard: return Px4(kPx4Offboard);
      case AutopilotMode::kTakeoff: return Px4(kPx4Auto, kPx4AutoTakeoff);
      case AutopilotMode::kHold: return Px4(kPx4Auto, kPx4AutoLoiter);
      case AutopilotMode::kLand: return Px4(kPx4Auto, kPx4AutoLand);
      case AutopilotMode::kManual:
      case AutopilotMode::kUnknown: return Px4(kPx4Manual);
    }
  }
  switch (m) {
    case AutopilotMode::kOffboard:
    case AutopilotMode::kTakeoff: return kApGuided;
    case AutopilotMode::kHold: return kApBrake;
    case AutopilotMode::kLand: return kApLand;
    case AutopilotMode::kManual:
    case AutopilotMode::kUnknown: return kApStabilize;
  }
  return kApStabilize;
}

AutopilotMode ModeOf(Autopilot a, std::uint32_t custom_mode) {
  if (a == Autopilot::kPx4) {
    const std::uint32_t main = (custom_mode >> 16) & 0xFF, sub = (custom_mode >> 24) & 0xFF;
    if (main == kPx4Offboard) return AutopilotMode::kOffboard;
    if (main == kPx4Manual || main == kPx4Posctl) return AutopilotMode::kManual;
    if (main != kPx4Auto) return AutopilotMode::kUnknown;
    if (sub == kPx4AutoTakeoff) return AutopilotMode::kTakeoff;
    if (sub == kPx4AutoLoiter) return AutopilotMode::kHold;
    if (sub == kPx4AutoLand) return AutopilotMode::kLand;
    return AutopilotMode::kUnknown;
  }
  switch (custom_mode) {
    case kApGuided: return AutopilotMode::kOffboard;
    case kApBrake:
    case kApLoiter: return AutopilotMode::kHold;
    case kApLand: return AutopilotMode::kLand;
    case kApStabilize: return AutopilotMode::kManual;
    default: return AutopilotMode::kUnknown;
  }
}

mavlink::CommandLong SetModeCommand(Autopilot a, AutopilotMode m, std::uint8_t target_system) {
  mavlink::CommandLong c;
  c.target_system = target_system;
  c.target_component = mavlink::kMavCompIdAutopilot1;
  c.command = mavlink::kMavCmdDoSetMode;
  c.param1 = mavlink::kMavModeFlagCustomModeEnabled;
  const std::uint32_t custom = CustomMode(a, m);
  if (a == Autopilot::kPx4) {
    c.param2 = static_cast<float>((custom >> 16) & 0xFF);
    c.param3 = static_cast<float>((custom >> 24) & 0xFF);
  } else {
    c.param2 = static_cast<float>(custom);
  }
  return c;
}

AutopilotMode RequestedMode(Autopilot a, const mavlink::CommandLong& c) {
  if (c.command != mavlink::kMavCmdDoSetMode || !std::isfinite(c.param2) || c.param2 < 0)
    return AutopilotMode::kUnknown;
  const auto main = static_cast<std::uint32_t>(c.param2);
  if (a == Autopilot::kPx4) {
    const auto sub = std::isfinite(c.param3) && c.param3 > 0 ? static_cast<std::uint32_t>(c.param3) : 0u;
    return ModeOf(a, Px4(main, sub));
  }
  return ModeOf(a, main);
}

}  // namespace interceptor::vehicle
