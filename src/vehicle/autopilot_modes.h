// The flight modes of the two autopilots the MAVLink backend flies, as MAVLink carries them:
// HEARTBEAT.custom_mode and MAV_CMD_DO_SET_MODE's parameters.
//
//   PX4 (px4_custom_mode.h, v1.15): custom_mode = main_mode << 16 | sub_mode << 24;
//     main OFFBOARD 6, AUTO 4 with sub TAKEOFF 2, LOITER 3 (Hold), LAND 6; POSCTL 3, MANUAL 1.
//     DO_SET_MODE: param1 MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, param2 main, param3 sub.
//   ArduPilot Copter (ArduCopter/mode.h, Copter 4.5): custom_mode = the mode number;
//     GUIDED 4, LOITER 5, LAND 9, BRAKE 17, STABILIZE 0. DO_SET_MODE: param1 as above, param2 the number.
//     Copter takes off inside GUIDED (MAV_CMD_NAV_TAKEOFF): it has no take-off mode.
#pragma once

#include <cstdint>

#include "vehicle/mavlink_messages.h"

namespace interceptor::vehicle {

enum class Autopilot { kPx4, kArduPilot };
const char* ToString(Autopilot a);

// What the autonomy needs to know of the autopilot's mode.
enum class AutopilotMode {
  kUnknown,   // a mode the backend does not fly in
  kOffboard,  // PX4 OFFBOARD, ArduPilot GUIDED: the companion's set-points fly the vehicle
  kTakeoff,   // PX4 AUTO.TAKEOFF
  kHold,      // PX4 AUTO.LOITER, ArduPilot BRAKE or LOITER
  kLand,      // PX4 AUTO.LAND, ArduPilot LAND
  kManual,    // a pilot's mode (PX4 POSCTL/MANUAL, ArduPilot STABILIZE)
};
const char* ToString(AutopilotMode m);

std::uint32_t CustomMode(Autopilot a, AutopilotMode m);
AutopilotMode ModeOf(Autopilot a, std::uint32_t custom_mode);

// MAV_CMD_DO_SET_MODE for a mode, and the mode such a command asks for (kUnknown: none we know).
mavlink::CommandLong SetModeCommand(Autopilot a, AutopilotMode m, std::uint8_t target_system);
AutopilotMode RequestedMode(Autopilot a, const mavlink::CommandLong& set_mode);

}  // namespace interceptor::vehicle
