// How an agent reaches its simulated vehicle inside one process: straight to the world (native),
// or over MAVLink 2 to an emulated PX4 or ArduPilot (vehicle/emulated_autopilot) that flies the
// world's vehicle, every frame encoded, checksummed and parsed as on a real link.
//
//   native             VehicleState from sim::World, the agent's VehicleCommand onto it
//   mavlink-px4        MavlinkVehicle <-> bytes <-> EmulatedAutopilot(PX4) -> the world
//   mavlink-ardupilot  the same with ArduPilot Copter's rules
//
// One tick: Read publishes the autopilot's frames due now and hands the companion's view of the
// vehicle to the agent; Write sends the agent's command and applies the autopilot's command for
// the physics. Both ends run on the simulated clock, so a run stays deterministic. The
// manipulator (arm out, basket switches) is not autopilot I/O: it goes the device's way, straight
// between the agent and the world, on every link.
//
// The scenario's vehicle_link_loss faults cut a vehicle's link both ways for their window: over
// MAVLink every frame is lost (the companion's state goes stale, the autopilot's failsafe acts);
// natively the agent sees the last state it had, marked stale, and its commands are lost (the
// simulator's flight controller holds once the last one is older than command_timeout). Either
// way VehicleState::link_ok is false and the agent holds.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/vehicle.h"
#include "sim/world.h"
#include "vehicle/emulated_autopilot.h"
#include "vehicle/mavlink_vehicle.h"

namespace interceptor {

enum class VehicleLinkKind { kNative, kMavlinkPx4, kMavlinkArduPilot };
const char* ToString(VehicleLinkKind k);
// Throws InputError naming `who` for anything but native, mavlink-px4, mavlink-ardupilot.
VehicleLinkKind ParseVehicleLinkKind(const std::string& text, const std::string& who);

class InProcessVehicleLink {
 public:
  // `sysid` is the vehicle's MAVLink system id; `allowed` the fence the companion arms inside.
  InProcessVehicleLink(VehicleLinkKind kind, const std::string& uav, std::uint8_t sysid, const sim::World& world,
                       std::function<bool(const Vec3&)> allowed);

  VehicleState Read(const sim::World& world, double t);
  void Write(sim::World& world, const VehicleCommand& cmd, double t);

  // The link's figures for the run's summary (null for native).
  nlohmann::json Stats(double duration_s) const;

 private:
  bool Cut(double t) const;

  VehicleLinkKind kind_;
  std::string uav_;
  std::vector<FaultConfig> cuts_;  // this vehicle's vehicle_link_loss faults
  VehicleState last_native_;       // what a cut native link keeps showing
  std::unique_ptr<vehicle::MavlinkVehicle> companion_;
  std::unique_ptr<vehicle::EmulatedAutopilot> autopilot_;
};

}  // namespace interceptor
