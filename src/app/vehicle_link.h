// How an agent reaches its vehicle: straight to the simulated world (native), or over MAVLink 2
// to an autopilot: an emulated PX4 or ArduPilot (vehicle/emulated_autopilot) that flies the
// world's vehicle (SimulatedAutopilot), or whatever answers at the agent's --vehicle URL
// (RemoteMavlinkVehicle), every frame encoded, checksummed and parsed as on a real link.
// InProcessVehicleLink joins the two MAVLink ends inside one process (`interceptor run`); in
// distributed mode the simulator serves a SimulatedAutopilot per vehicle over UDP and each agent
// process flies a RemoteMavlinkVehicle (app/distributed.cc).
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
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/vehicle.h"
#include "sim/world.h"
#include "vehicle/byte_link.h"
#include "vehicle/emulated_autopilot.h"
#include "vehicle/mavlink_vehicle.h"

namespace interceptor {

// How the simulator's vehicles are reached: natively, over MAVLink 2 to an emulated PX4 or
// ArduPilot, or over PX4's DDS topics to an emulated PX4 (distributed only: it needs a domain).
enum class VehicleLinkKind { kNative, kMavlinkPx4, kMavlinkArduPilot, kPx4Dds };
const char* ToString(VehicleLinkKind k);
// Throws InputError naming `who` for anything but native, mavlink-px4, mavlink-ardupilot.
VehicleLinkKind ParseVehicleLinkKind(const std::string& text, const std::string& who);
// The kinds a process flies alone (run, campaign): px4-dds needs the processes on a domain.
VehicleLinkKind ParseInProcessVehicleLinkKind(const std::string& text, const std::string& who);
// The autopilot a MAVLink link kind emulates (nullopt: native).
std::optional<vehicle::Autopilot> AutopilotOf(VehicleLinkKind k);

// A vehicle's vehicle_link_loss faults from the scenario: when its link to the autopilot is cut.
class LinkCuts {
 public:
  LinkCuts(const Scenario& s, const std::string& uav);
  bool Cut(double t) const;

 private:
  std::vector<FaultConfig> cuts_;
};

// The simulator's end of a vehicle flown over MAVLink: the emulated autopilot on the simulated
// clock, flying the world's vehicle. Its local NED origin is where the vehicle was at
// construction (where an autopilot is powered on).
class SimulatedAutopilot {
 public:
  SimulatedAutopilot(vehicle::Autopilot a, const std::string& uav, std::uint8_t sysid, const sim::World& world,
                     std::optional<mavlink::SigningKey> key);
  // The frames due now.
  std::vector<std::uint8_t> Publish(const sim::World& world, double t);
  void Receive(std::span<const std::uint8_t> bytes, double t);
  // The autopilot's command onto the physics; the arm as the agent asked it (device I/O).
  void Apply(sim::World& world, bool extend_arm, double t);
  const vehicle::EmulatedAutopilot& autopilot() const { return autopilot_; }

 private:
  std::string uav_;
  vehicle::EmulatedAutopilot autopilot_;
};

// A vehicle the simulator serves over MAVLink 2 on UDP, on 127.0.0.1: vehicle `index` of the
// scenario (from 0, system id index + 1) talks from base_port + 40 + index to base_port + index,
// where its companion listens (PX4 SITL's layout: the offboard link of instance i is sent to
// 14540 + i); it answers whoever speaks to it last.
class ServedMavlinkVehicle {
 public:
  ServedMavlinkVehicle(vehicle::Autopilot a, const std::string& uav, int index, int base_port, const sim::World& world,
                       std::optional<mavlink::SigningKey> key);
  // Over another transport (PX4's DDS topics): system id index + 1.
  ServedMavlinkVehicle(vehicle::Autopilot a, const std::string& uav, int index, const sim::World& world,
                       std::unique_ptr<vehicle::ByteLink> link);
  // Sends the frames due now, unless the link is cut; returns the bytes sent in all.
  std::uint64_t Publish(const sim::World& world, double t, bool cut);
  // Takes what the companion sent: all `total` bytes when a lockstep states the count (false
  // when they did not come within timeout_s), else what is there now; lost while cut.
  bool Receive(std::optional<std::uint64_t> total, double timeout_s, double t, bool cut);
  void Apply(sim::World& world, bool extend_arm, double t) { autopilot_.Apply(world, extend_arm, t); }
  const vehicle::ByteLink& link() const { return *link_; }
  nlohmann::json Stats(double duration_s) const;

 private:
  SimulatedAutopilot autopilot_;
  std::unique_ptr<vehicle::ByteLink> link_;
};

// The scenario's vehicles served, in scenario order, when `kind` has an autopilot (none
// natively): over MAVLink, vehicle i on base_port + 40 + i, signed with KEYS_DIR/<uav>.key when
// keys_dir is set; over PX4's DDS topics, vehicle i as PX4 instance i on `participant`'s domain
// (namespace px4_i, none for the first). The simulator's one way to serve a fleet.
std::vector<std::unique_ptr<ServedMavlinkVehicle>> ServeFleet(VehicleLinkKind kind, const sim::World& world,
                                                              int base_port, const std::string& keys_dir,
                                                              int participant = 0);

// The companion's link to the vehicle a URL names: a socket or a serial line for mavlink:*, PX4's
// topics on `participant`'s domain for px4:dds[:NS] (the system id PX4's convention gives NS);
// nullptr for sim.
std::unique_ptr<vehicle::ByteLink> OpenCompanionLink(const vehicle::VehicleEndpoint& e, int participant);

// The companion's options for a vehicle whose autopilot's origin lies at p_W_origin; signing
// timestamps run from the simulated clock's zero at 2026-01-01 (a lockstep is repeatable).
vehicle::MavlinkVehicleOptions CompanionOptions(vehicle::Autopilot a, std::uint8_t sysid, const Vec3& p_W_origin,
                                                std::function<bool(const Vec3&)> allowed,
                                                std::optional<mavlink::SigningKey> key);
// What the agent sees: the autopilot's report through the companion, its link's health, and the
// manipulator's own sensors (`device`: arm out, the basket's switch).
VehicleState CompanionState(const vehicle::MavlinkVehicle& c, double t, const VehicleState& device);
// A MAVLink link's figures for the summary: bytes each way per simulated second, the autopilot's
// counts, and the frames refused for a bad checksum at the ends this process holds.
nlohmann::json MavlinkLinkStats(std::uint64_t uplink_bytes, const vehicle::EmulatedAutopilot& a,
                                std::uint64_t bad_frames, double duration_s);

// An agent process's vehicle over a MAVLink transport (its --vehicle URL). The autopilot and its
// system id are learned from its first HEARTBEAT (MAV_AUTOPILOT_PX4 or _ARDUPILOTMEGA, from the
// autopilot's component); until then the state is never heard and nothing is sent.
class RemoteMavlinkVehicle {
 public:
  // unix_us_at_zero: the Unix time [us] at t = 0 for signing timestamps (0: the lockstep's fixed
  // epoch, CompanionOptions).
  RemoteMavlinkVehicle(std::unique_ptr<vehicle::ByteLink> link, const Vec3& p_W_origin,
                       std::function<bool(const Vec3&)> allowed, std::optional<mavlink::SigningKey> key,
                       std::uint64_t unix_us_at_zero = 0);
  // Takes what has arrived: until the link has received `total` bytes when a lockstep states
  // the count (throws std::runtime_error when they do not come within timeout_s), else what is
  // there now; then the state as of t.
  VehicleState Read(double t, const VehicleState& device, std::optional<std::uint64_t> total, double timeout_s);
  void Write(const VehicleCommand& cmd, double t);
  const vehicle::ByteLink& link() const { return *link_; }
  const vehicle::MavlinkVehicle* companion() const { return companion_ ? &*companion_ : nullptr; }

 private:
  void MeetTheAutopilot(std::span<const std::uint8_t> bytes);

  std::unique_ptr<vehicle::ByteLink> link_;
  Vec3 p_W_origin_;
  std::function<bool(const Vec3&)> allowed_;
  std::optional<mavlink::SigningKey> key_;
  std::uint64_t unix_us_at_zero_ = 0;
  mavlink::Parser sniffer_;  // until the first HEARTBEAT
  std::vector<std::uint8_t> early_;
  std::optional<vehicle::MavlinkVehicle> companion_;
};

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
  VehicleLinkKind kind_;
  std::string uav_;
  LinkCuts cuts_;
  VehicleState last_native_;  // what a cut native link keeps showing
  std::unique_ptr<vehicle::MavlinkVehicle> companion_;
  std::unique_ptr<SimulatedAutopilot> autopilot_;
};

}  // namespace interceptor
