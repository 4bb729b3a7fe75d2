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

VehicleState InProcessVehicleLink::Read(const sim::World& world, double t) {
  const VehicleState physical = world.State(uav_);
  if (kind_ == VehicleLinkKind::kNative) return physical;
  companion_->Receive(autopilot_->Publish(t, physical), t);
  VehicleState s = companion_->State(t);
  s.arm_extended = physical.arm_extended;  // the device's way, not the autopilot's
  s.limit_switch = physical.limit_switch;
  return s;
}

void InProcessVehicleLink::Write(sim::World& world, const VehicleCommand& cmd, double t) {
  if (kind_ == VehicleLinkKind::kNative) return world.SetCommand(uav_, cmd);
  autopilot_->Receive(companion_->Command(cmd, t), t);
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
