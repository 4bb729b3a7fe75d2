#include "app/vehicle_link.h"

#include <stdexcept>

#include "core/error.h"
#include "vehicle/px4_dds_link.h"

namespace interceptor {

const char* ToString(VehicleLinkKind k) {
  switch (k) {
    case VehicleLinkKind::kNative: return "native";
    case VehicleLinkKind::kMavlinkPx4: return "mavlink-px4";
    case VehicleLinkKind::kMavlinkArduPilot: return "mavlink-ardupilot";
    case VehicleLinkKind::kPx4Dds: return "px4-dds";
  }
  return "?";
}

VehicleLinkKind ParseVehicleLinkKind(const std::string& text, const std::string& who) {
  for (VehicleLinkKind k : {VehicleLinkKind::kNative, VehicleLinkKind::kMavlinkPx4, VehicleLinkKind::kMavlinkArduPilot,
                            VehicleLinkKind::kPx4Dds})
    if (text == ToString(k)) return k;
  throw InputError(who + ": --vehicles must be native, mavlink-px4, mavlink-ardupilot or px4-dds (not " + text + ")");
}

VehicleLinkKind ParseInProcessVehicleLinkKind(const std::string& text, const std::string& who) {
  const VehicleLinkKind k = ParseVehicleLinkKind(text, who);
  if (k == VehicleLinkKind::kPx4Dds)
    throw InputError(who +
                     ": --vehicles px4-dds flies over a DDS domain: interceptor sim --serve --vehicles px4-dds, "
                     "and each agent with --vehicle px4:dds[:px4_N]");
  return k;
}

std::optional<vehicle::Autopilot> AutopilotOf(VehicleLinkKind k) {
  switch (k) {
    case VehicleLinkKind::kNative: return std::nullopt;
    case VehicleLinkKind::kMavlinkPx4: return vehicle::Autopilot::kPx4;
    case VehicleLinkKind::kMavlinkArduPilot: return vehicle::Autopilot::kArduPilot;
    case VehicleLinkKind::kPx4Dds: return vehicle::Autopilot::kPx4;
  }
  return std::nullopt;
}

LinkCuts::LinkCuts(const Scenario& s, const std::string& uav) {
  for (const FaultConfig& f : s.faults)
    if (f.kind == FaultKind::kVehicleLinkLoss && f.uav == uav) cuts_.push_back(f);
}

bool LinkCuts::Cut(double t) const {
  for (const FaultConfig& f : cuts_)
    if (t >= f.at && (!f.until || t < *f.until)) return true;
  return false;
}

// ---------------------------------------------------------------- the simulator's end

SimulatedAutopilot::SimulatedAutopilot(vehicle::Autopilot a, const std::string& uav, std::uint8_t sysid,
                                       const sim::World& world, std::optional<mavlink::SigningKey> key)
    : uav_(uav), autopilot_(a, sysid, world.State(uav).p_W, key) {}

std::vector<std::uint8_t> SimulatedAutopilot::Publish(const sim::World& world, double t) {
  return autopilot_.Publish(t, world.State(uav_));
}

void SimulatedAutopilot::Receive(std::span<const std::uint8_t> bytes, double t) { autopilot_.Receive(bytes, t); }

void SimulatedAutopilot::Apply(sim::World& world, bool extend_arm, double t) {
  VehicleCommand physics = autopilot_.Update(t, world.State(uav_));
  physics.extend_arm = extend_arm;
  world.SetCommand(uav_, physics);
}

ServedMavlinkVehicle::ServedMavlinkVehicle(vehicle::Autopilot a, const std::string& uav, int index, int base_port,
                                           const sim::World& world, std::optional<mavlink::SigningKey> key)
    : autopilot_(a, uav, static_cast<std::uint8_t>(index + 1), world, key),
      link_(std::make_unique<vehicle::UdpLink>(vehicle::UdpLinkOptions{"127.0.0.1", base_port + 40 + index, "127.0.0.1",
                                                                       base_port + index, /*follow_sender=*/true})) {}

ServedMavlinkVehicle::ServedMavlinkVehicle(vehicle::Autopilot a, const std::string& uav, int index,
                                           const sim::World& world, std::unique_ptr<vehicle::ByteLink> link)
    : autopilot_(a, uav, static_cast<std::uint8_t>(index + 1), world, std::nullopt), link_(std::move(link)) {}

std::vector<std::unique_ptr<ServedMavlinkVehicle>> ServeFleet(VehicleLinkKind kind, const sim::World& world,
                                                              int base_port, const std::string& keys_dir,
                                                              int participant) {
  std::vector<std::unique_ptr<ServedMavlinkVehicle>> fleet;
  const std::optional<vehicle::Autopilot> a = AutopilotOf(kind);
  if (!a) return fleet;
  for (std::size_t i = 0; i < world.uav_ids().size(); ++i) {
    const std::string& id = world.uav_ids()[i];
    if (kind == VehicleLinkKind::kPx4Dds) {
      if (participant <= 0) throw InputError("--vehicles px4-dds is served on a DDS domain: sim --serve");
      const int instance = static_cast<int>(i);
      fleet.push_back(std::make_unique<ServedMavlinkVehicle>(
          *a, id, instance, world,
          std::make_unique<vehicle::Px4DdsLink>(participant, vehicle::px4::NamespaceOfInstance(instance),
                                                vehicle::Px4DdsSide::kAutopilot,
                                                static_cast<std::uint8_t>(instance + 1))));
      continue;
    }
    std::optional<mavlink::SigningKey> key;
    if (!keys_dir.empty()) key = mavlink::ReadSigningKeyFile(keys_dir + "/" + id + ".key", 0);
    fleet.push_back(std::make_unique<ServedMavlinkVehicle>(*a, id, static_cast<int>(i), base_port, world, key));
  }
  return fleet;
}

std::uint64_t ServedMavlinkVehicle::Publish(const sim::World& world, double t, bool cut) {
  const std::vector<std::uint8_t> frames = autopilot_.Publish(world, t);
  if (!cut) link_->Send(frames);
  return link_->bytes_sent();
}

bool ServedMavlinkVehicle::Receive(std::optional<std::uint64_t> total, double timeout_s, double t, bool cut) {
  std::vector<std::uint8_t> bytes;
  if (total) {
    if (!link_->ReceiveUntil(bytes, *total, timeout_s)) return false;
  } else {
    link_->Receive(bytes, 0);
  }
  if (!cut) autopilot_.Receive(bytes, t);
  return true;
}

nlohmann::json ServedMavlinkVehicle::Stats(double duration_s) const {
  nlohmann::json j = MavlinkLinkStats(link_->bytes_received(), autopilot_.autopilot(), 0, duration_s);
  if (const auto* udp = dynamic_cast<const vehicle::UdpLink*>(link_.get()))
    j["port"] = udp->local_port();
  else
    j["link"] = link_->Describe();
  return j;
}

// ---------------------------------------------------------------- the companion's end

std::unique_ptr<vehicle::ByteLink> OpenCompanionLink(const vehicle::VehicleEndpoint& e, int participant) {
  if (e.IsMavlink()) return vehicle::OpenByteLink(e);
  if (e.kind != vehicle::EndpointKind::kPx4Dds) return nullptr;
  INTERCEPTOR_CHECK(participant > 0, "px4:dds needs the process on a DDS domain");
  return std::make_unique<vehicle::Px4DdsLink>(participant, e.ns, vehicle::Px4DdsSide::kCompanion,
                                               vehicle::px4::SystemIdOfNamespace(e.ns));
}

vehicle::MavlinkVehicleOptions CompanionOptions(vehicle::Autopilot a, std::uint8_t sysid, const Vec3& p_W_origin,
                                                std::function<bool(const Vec3&)> allowed,
                                                std::optional<mavlink::SigningKey> key) {
  vehicle::MavlinkVehicleOptions o;
  o.autopilot = a;
  o.target_system = sysid;
  o.p_W_origin = p_W_origin;
  o.position_allowed = std::move(allowed);
  o.key = key;
  o.unix_us_at_zero = 1'767'225'600'000'000ULL;
  return o;
}

VehicleState CompanionState(const vehicle::MavlinkVehicle& c, double t, const VehicleState& device) {
  VehicleState s = c.State(t);
  s.link_ok = c.Health(t) == vehicle::LinkHealth::kOk;
  s.arm_extended = device.arm_extended;
  s.limit_switch = device.limit_switch;
  return s;
}

nlohmann::json MavlinkLinkStats(std::uint64_t uplink_bytes, const vehicle::EmulatedAutopilot& a,
                                std::uint64_t bad_frames, double duration_s) {
  const double d = std::max(duration_s, 1e-9);
  const auto& st = a.stats();
  return {{"uplink_bytes_per_s", static_cast<double>(uplink_bytes) / d},
          {"downlink_bytes_per_s", static_cast<double>(st.bytes_out) / d},
          {"setpoints", st.setpoints},
          {"commands", st.commands},
          {"refusals", st.refusals},
          {"offboard_losses", st.offboard_losses},
          {"guided_timeouts", st.guided_timeouts},
          {"bad_frames", bad_frames + a.parser_stats().bad_checksum}};
}

RemoteMavlinkVehicle::RemoteMavlinkVehicle(std::unique_ptr<vehicle::ByteLink> link, const Vec3& p_W_origin,
                                           std::function<bool(const Vec3&)> allowed,
                                           std::optional<mavlink::SigningKey> key, std::uint64_t unix_us_at_zero)
    : link_(std::move(link)),
      p_W_origin_(p_W_origin),
      allowed_(std::move(allowed)),
      key_(key),
      unix_us_at_zero_(unix_us_at_zero) {}

void RemoteMavlinkVehicle::MeetTheAutopilot(std::span<const std::uint8_t> bytes) {
  early_.insert(early_.end(), bytes.begin(), bytes.end());
  std::vector<mavlink::Frame> frames;
  sniffer_.Feed(bytes, frames);
  for (const mavlink::Frame& f : frames) {
    const std::optional<mavlink::Heartbeat> hb = mavlink::Decode<mavlink::Heartbeat>(f);
    if (!hb || f.compid != mavlink::kMavCompIdAutopilot1) continue;
    std::optional<vehicle::Autopilot> a;
    if (hb->autopilot == mavlink::kMavAutopilotPx4) a = vehicle::Autopilot::kPx4;
    if (hb->autopilot == mavlink::kMavAutopilotArdupilotmega) a = vehicle::Autopilot::kArduPilot;
    if (!a) continue;  // a ground station, a gimbal: not the autopilot this end flies
    vehicle::MavlinkVehicleOptions o = CompanionOptions(*a, f.sysid, p_W_origin_, allowed_, key_);
    if (unix_us_at_zero_ > 0) o.unix_us_at_zero = unix_us_at_zero_;
    companion_.emplace(o);
    return;
  }
}

VehicleState RemoteMavlinkVehicle::Read(double t, const VehicleState& device, std::optional<std::uint64_t> total,
                                        double timeout_s) {
  std::vector<std::uint8_t> bytes;
  if (total) {
    if (!link_->ReceiveUntil(bytes, *total, timeout_s))
      throw std::runtime_error("vehicle link " + link_->Describe() + ": the simulator sent " + std::to_string(*total) +
                               " bytes, " + std::to_string(link_->bytes_received()) + " arrived in " +
                               std::to_string(timeout_s) +
                               " s (does --vehicle name the port the simulator serves this vehicle on?)");
  } else {
    link_->Receive(bytes, 0);
  }
  if (!companion_) {
    MeetTheAutopilot(bytes);
    if (companion_) companion_->Receive(early_, t);
  } else {
    companion_->Receive(bytes, t);
  }
  if (companion_) return CompanionState(*companion_, t, device);
  VehicleState never_heard;
  never_heard.p_W = p_W_origin_;
  never_heard.link_ok = false;
  never_heard.stamp = t;
  never_heard.arm_extended = device.arm_extended;
  never_heard.limit_switch = device.limit_switch;
  return never_heard;
}

void RemoteMavlinkVehicle::Write(const VehicleCommand& cmd, double t) {
  if (!companion_) return;  // no autopilot heard: no one to address
  link_->Send(companion_->Command(cmd, t));
}

// ---------------------------------------------------------------- both ends in one process

InProcessVehicleLink::InProcessVehicleLink(VehicleLinkKind kind, const std::string& uav, std::uint8_t sysid,
                                           const sim::World& world, std::function<bool(const Vec3&)> allowed)
    : kind_(kind), uav_(uav), cuts_(world.scenario(), uav) {
  last_native_ = world.State(uav);
  const std::optional<vehicle::Autopilot> a = AutopilotOf(kind);
  if (!a) return;
  autopilot_ = std::make_unique<SimulatedAutopilot>(*a, uav, sysid, world, std::nullopt);
  companion_ = std::make_unique<vehicle::MavlinkVehicle>(
      CompanionOptions(*a, sysid, world.State(uav).p_W, std::move(allowed), std::nullopt));
}

VehicleState InProcessVehicleLink::Read(const sim::World& world, double t) {
  const VehicleState physical = world.State(uav_);
  if (kind_ == VehicleLinkKind::kNative) {
    if (!cuts_.Cut(t)) return last_native_ = physical;
    VehicleState stale = last_native_;
    stale.link_ok = false;
    return stale;
  }
  const auto frames = autopilot_->Publish(world, t);
  if (!cuts_.Cut(t)) companion_->Receive(frames, t);
  return CompanionState(*companion_, t, physical);
}

void InProcessVehicleLink::Write(sim::World& world, const VehicleCommand& cmd, double t) {
  if (kind_ == VehicleLinkKind::kNative) {
    if (!cuts_.Cut(t)) world.SetCommand(uav_, cmd);
    return;
  }
  const auto frames = companion_->Command(cmd, t);
  if (!cuts_.Cut(t)) autopilot_->Receive(frames, t);
  autopilot_->Apply(world, cmd.extend_arm, t);
}

nlohmann::json InProcessVehicleLink::Stats(double duration_s) const {
  if (kind_ == VehicleLinkKind::kNative) return nullptr;
  return MavlinkLinkStats(companion_->bytes_sent(), autopilot_->autopilot(), companion_->parser_stats().bad_checksum,
                          duration_s);
}

}  // namespace interceptor
