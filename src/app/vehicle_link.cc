#include "app/vehicle_link.h"

#include "core/error.h"

namespace interceptor {

const char* ToString(VehicleLinkKind k) {
  switch (k) {
    case VehicleLinkKind::kNative: return "native";
    case VehicleLinkKind::kMavlinkPx4: return "mavlink-px4";
    case VehicleLinkKind::kMavlinkArduPilot: return "mavlink-ardupilot";
  }
  return "?";
}

VehicleLinkKind ParseVehicleLinkKind(const std::string& text, const std::string& who) {
  for (VehicleLinkKind k : {VehicleLinkKind::kNative, VehicleLinkKind::kMavlinkPx4, VehicleLinkKind::kMavlinkArduPilot})
    if (text == ToString(k)) return k;
  throw InputError(who + ": --vehicles must be native, mavlink-px4 or mavlink-ardupilot (not " + text + ")");
}

InProcessVehicleLink::InProcessVehicleLink(VehicleLinkKind kind, const std::string& uav, std::uint8_t sysid,
                                           const sim::World& world, std::function<bool(const Vec3&)> allowed)
    : kind_(kind), uav_(uav) {
  for (const FaultConfig& f : world.scenario().faults)
    if (f.kind == FaultKind::kVehicleLinkLoss && f.uav == uav) cuts_.push_back(f);
  last_native_ = world.State(uav);
  if (kind == VehicleLinkKind::kNative) return;
  const vehicle::Autopilot a =
      kind == VehicleLinkKind::kMavlinkPx4 ? vehicle::Autopilot::kPx4 : vehicle::Autopilot::kArduPilot;
  // The autopilot's local NED origin is where it was powered on: the vehicle's start.
  const Vec3 origin = world.State(uav).p_W;
  vehicle::MavlinkVehicleOptions o;
  o.autopilot = a;
  o.target_system = sysid;
  o.p_W_origin = origin;
  o.position_allowed = std::move(allowed);
  o.unix_us_at_zero = 1'767'225'600'000'000ULL;  // signing timestamps from the simulated clock
  companion_ = std::make_unique<vehicle::MavlinkVehicle>(o);
  autopilot_ = std::make_unique<vehicle::EmulatedAutopilot>(a, sysid, origin, std::nullopt);
}

bool InProcessVehicleLink::Cut(double t) const {
  for (const FaultConfig& f : cuts_)
    if (t >= f.at && (!f.until || t < *f.until)) return true;
  return false;
}

VehicleState InProcessVehicleLink::Read(const sim::World& world, double t) {
  const VehicleState physical = world.State(uav_);
  if (kind_ == VehicleLinkKind::kNative) {
    if (!Cut(t)) return last_native_ = physical;
    VehicleState stale = last_native_;
    stale.link_ok = false;
    return stale;
  }
  const auto frames = autopilot_->Publish(t, physical);
  if (!Cut(t)) companion_->Receive(frames, t);
  VehicleState s = companion_->State(t);
  s.link_ok = companion_->Health(t) == vehicle::LinkHealth::kOk;
  s.arm_extended = physical.arm_extended;  // the device's way, not the autopilot's
  s.limit_switch = physical.limit_switch;
  return s;
}

void InProcessVehicleLink::Write(sim::World& world, const VehicleCommand& cmd, double t) {
  if (kind_ == VehicleLinkKind::kNative) {
    if (!Cut(t)) world.SetCommand(uav_, cmd);
    return;
  }
  const auto frames = companion_->Command(cmd, t);
  if (!Cut(t)) autopilot_->Receive(frames, t);
  VehicleCommand physics = autopilot_->Update(t, world.State(uav_));
  physics.extend_arm = cmd.extend_arm;
  world.SetCommand(uav_, physics);
}

nlohmann::json InProcessVehicleLink::Stats(double duration_s) const {
  if (kind_ == VehicleLinkKind::kNative) return nullptr;
  const double d = std::max(duration_s, 1e-9);
  const auto& a = autopilot_->stats();
  return {{"uplink_bytes_per_s", static_cast<double>(companion_->bytes_sent()) / d},
          {"downlink_bytes_per_s", static_cast<double>(a.bytes_out) / d},
          {"setpoints", a.setpoints},
          {"commands", a.commands},
          {"refusals", a.refusals},
          {"offboard_losses", a.offboard_losses},
          {"guided_timeouts", a.guided_timeouts},
          {"bad_frames", companion_->parser_stats().bad_checksum + autopilot_->parser_stats().bad_checksum}};
}

}  // namespace interceptor
