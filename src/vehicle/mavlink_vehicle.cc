#include "vehicle/mavlink_vehicle.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cmath>
#include <limits>
#include <utility>

namespace interceptor::vehicle {
namespace mav = mavlink;

namespace {
constexpr double kHeartbeatPeriod_s = 1.0;  // MAVLink's heartbeat rule: 1 Hz
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string ResultName(std::uint8_t r) {
  switch (r) {
    case mav::kMavResultAccepted: return "accepted";
    case mav::kMavResultTemporarilyRejected: return "temporarily rejected";
    case mav::kMavResultDenied: return "denied";
    case mav::kMavResultUnsupported: return "unsupported";
    case mav::kMavResultFailed: return "failed";
    case mav::kMavResultInProgress: return "in progress";
    default: return "result " + std::to_string(r);
  }
}

std::string CommandName(const mav::CommandLong& c, Autopilot a) {
  switch (c.command) {
    case mav::kMavCmdComponentArmDisarm: return c.param1 > 0.5f ? "arm" : "disarm";
    case mav::kMavCmdNavTakeoff: return "take-off";
    case mav::kMavCmdNavLand: return "land";
    case mav::kMavCmdDoSetMode: return std::string("mode ") + ToString(RequestedMode(a, c));
    default: return "command " + std::to_string(c.command);
  }
}
}  // namespace

const char* ToString(LinkHealth h) {
  switch (h) {
    case LinkHealth::kNeverHeard: return "never_heard";
    case LinkHealth::kOk: return "ok";
    case LinkHealth::kStale: return "stale";
    case LinkHealth::kLost: return "lost";
  }
  return "?";
}

MavlinkVehicle::MavlinkVehicle(MavlinkVehicleOptions o)
    : o_(std::move(o)), encoder_(o_.target_system, mav::kMavCompIdOnboardComputer, o_.key), parser_(o_.key) {
  if (o_.unix_us_at_zero == 0)
    o_.unix_us_at_zero = static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count());
  report_.state.p_W = o_.p_W_origin;
}

std::uint64_t MavlinkVehicle::UnixUs(double now_s) const {
  return o_.unix_us_at_zero + static_cast<std::uint64_t>(std::max(0.0, now_s) * 1e6);
}

template <class M>
void MavlinkVehicle::Send(const M& msg, double now_s, std::vector<std::uint8_t>& out) {
  const auto frame = encoder_.Encode(msg, UnixUs(now_s));
  bytes_sent_ += frame.size();
  out.insert(out.end(), frame.begin(), frame.end());
}

// --- The autopilot's frames -----------------------------------------------------------------------

void MavlinkVehicle::Receive(std::span<const std::uint8_t> bytes, double now_s) {
  bytes_received_ += bytes.size();
  std::vector<mav::Frame> frames;
  parser_.Feed(bytes, frames);
  for (const mav::Frame& f : frames) OnFrame(f, now_s);
}

void MavlinkVehicle::OnFrame(const mav::Frame& f, double now_s) {
  if (f.sysid != o_.target_system || f.compid != mav::kMavCompIdAutopilot1) return;
  report_.heard_s = now_s;
  VehicleState& s = report_.state;
  if (auto hb = mav::Decode<mav::Heartbeat>(f)) {
    report_.heartbeat_seen = true;
    report_.mode = ModeOf(o_.autopilot, hb->custom_mode);
    s.armed = (hb->base_mode & mav::kMavModeFlagSafetyArmed) != 0;
    s.dead = hb->system_status == mav::kMavStateFlightTermination;
    acked_mode_.reset();  // the autopilot's own word on its mode from now on
  } else if (auto lp = mav::Decode<mav::LocalPositionNed>(f)) {
    s.p_W = o_.p_W_origin + NedToEnu(Vec3(lp->x, lp->y, lp->z));
    s.v_W = NedToEnu(Vec3(lp->vx, lp->vy, lp->vz));
    report_.position_s = now_s;
    s.stamp = now_s;
  } else if (auto aq = mav::Decode<mav::AttitudeQuaternion>(f)) {
    const Quat q_NF(aq->q1, aq->q2, aq->q3, aq->q4);
    s.R_WB = AttitudeNedFrdToEnuFlu(q_NF.normalized().toRotationMatrix());
    s.w_B = R_FrdFromFlu() * Vec3(aq->rollspeed, aq->pitchspeed, aq->yawspeed);
    s.yaw = std::atan2(s.R_WB(1, 0), s.R_WB(0, 0));
  } else if (auto es = mav::Decode<mav::ExtendedSysState>(f)) {
    if (es->landed_state != mav::kMavLandedStateUndefined) {
      report_.landed = es->landed_state == mav::kMavLandedStateOnGround;
      s.airborne = !report_.landed;
    }
  } else if (auto ss = mav::Decode<mav::SysStatus>(f)) {
    report_.battery_fraction = ss->battery_remaining >= 0 ? ss->battery_remaining / 100.0 : -1.0;
  } else if (auto ack = mav::Decode<mav::CommandAck>(f)) {
    OnAck(*ack, now_s);
  } else if (auto text = mav::Decode<mav::StatusText>(f)) {
    notes_.push_back("autopilot: " + std::string(text->text.data(), strnlen(text->text.data(), text->text.size())));
  }
}

void MavlinkVehicle::OnAck(const mav::CommandAck& ack, double now_s) {
  if (!pending_ || ack.command != pending_->cmd.command) return;
  if (ack.result == mav::kMavResultInProgress) {
    pending_->sent_s = now_s;  // still working on it: wait, do not send again
    return;
  }
  const mav::CommandLong c = pending_->cmd;
  pending_.reset();
  if (ack.result != mav::kMavResultAccepted) {
    notes_.push_back("autopilot refused " + CommandName(c, o_.autopilot) + ": " + ResultName(ack.result));
    refused_until_s_ = now_s + o_.refused_backoff_s;
    return;
  }
  switch (c.command) {
    case mav::kMavCmdDoSetMode: acked_mode_ = RequestedMode(o_.autopilot, c); break;
    case mav::kMavCmdNavLand: acked_mode_ = AutopilotMode::kLand; break;
    case mav::kMavCmdNavTakeoff:
      takeoff_acked_ = true;
      if (o_.autopilot == Autopilot::kPx4) acked_mode_ = AutopilotMode::kTakeoff;
      break;
    case mav::kMavCmdComponentArmDisarm: report_.state.armed = c.param1 > 0.5f; break;
    default: break;
  }
}

// --- State ------------------------------------------------------------------------------------------

VehicleState MavlinkVehicle::State(double now_s) const {
  VehicleState s = report_.state;
  const double dt = now_s - report_.position_s;
  if (report_.position_s >= 0 && dt > 0 && dt <= o_.state_timeout_s) s.p_W += s.v_W * dt;
  return s;
}

LinkHealth MavlinkVehicle::Health(double now_s) const {
  if (report_.heard_s < 0) return LinkHealth::kNeverHeard;
  if (now_s - report_.heard_s > o_.link_timeout_s) return LinkHealth::kLost;
  if (report_.position_s < 0 || now_s - report_.position_s > o_.state_timeout_s) return LinkHealth::kStale;
  return LinkHealth::kOk;
}

std::string MavlinkVehicle::ArmRefusal(double now_s) const {
  if (Health(now_s) != LinkHealth::kOk)
    return std::string("the vehicle's state is not fresh (link ") + ToString(Health(now_s)) + ")";
  if (!report_.heartbeat_seen) return "no heartbeat from the autopilot yet";
  if (!std::isfinite(report_.state.p_W.squaredNorm())) return "the position estimate is not valid";
  if (o_.position_allowed && !o_.position_allowed(report_.state.p_W)) return "the vehicle is outside the geo-fence";
  const AutopilotMode m = acked_mode_.value_or(report_.mode);
  const bool expected =
      o_.autopilot == Autopilot::kArduPilot
          ? m == AutopilotMode::kOffboard
          : (m == AutopilotMode::kHold || m == AutopilotMode::kManual || m == AutopilotMode::kOffboard);
  if (!expected) return std::string("the autopilot is in mode ") + ToString(m) + ", not one this backend arms in";
  return "";
}

std::vector<std::string> MavlinkVehicle::TakeNotes() { return std::exchange(notes_, {}); }

// --- Commands ----------------------------------------------------------------------------------------

mav::CommandLong MavlinkVehicle::Command(std::uint16_t id, float p1, float p7) const {
  mav::CommandLong c;
  c.target_system = o_.target_system;
  c.target_component = mav::kMavCompIdAutopilot1;
  c.command = id;
  c.param1 = p1;
  c.param7 = p7;
  return c;
}

mav::CommandLong MavlinkVehicle::ModeCommand(AutopilotMode m) const {
  return SetModeCommand(o_.autopilot, m, o_.target_system);
}

void MavlinkVehicle::SendCommand(const mav::CommandLong& c, double now_s, std::vector<std::uint8_t>& out) {
  pending_ = Pending{c, now_s, 1};
  Send(c, now_s, out);
}

void MavlinkVehicle::ServicePending(double now_s, std::vector<std::uint8_t>& out) {
  if (!pending_ || now_s - pending_->sent_s < o_.command_retry_s - 1e-9) return;
  if (pending_->attempts >= o_.command_attempts) {
    notes_.push_back("no answer to " + CommandName(pending_->cmd, o_.autopilot) + " after " +
                     std::to_string(pending_->attempts) + " attempts");
    pending_.reset();
    refused_until_s_ = now_s + o_.refused_backoff_s;
    return;
  }
  ++pending_->attempts;
  pending_->sent_s = now_s;
  pending_->cmd.confirmation = static_cast<std::uint8_t>(pending_->attempts - 1);
  Send(pending_->cmd, now_s, out);
}

mav::SetPositionTargetLocalNed VelocitySetpoint(std::uint8_t target_system, const Vec3& v_W, double yaw_rate,
                                                double now_s) {
  mav::SetPositionTargetLocalNed sp;
  sp.time_boot_ms = static_cast<std::uint32_t>(std::max(0.0, now_s) * 1000.0);
  sp.target_system = target_system;
  sp.target_component = mav::kMavCompIdAutopilot1;
  sp.coordinate_frame = mav::kMavFrameLocalNed;
  sp.type_mask = mav::kVelocityYawRateMask;
  const Vec3 v_N = EnuToNed(v_W);
  sp.vx = static_cast<float>(v_N.x());
  sp.vy = static_cast<float>(v_N.y());
  sp.vz = static_cast<float>(v_N.z());
  sp.yaw_rate = static_cast<float>(YawRateEnuToNed(yaw_rate));
  return sp;
}

void MavlinkVehicle::SendSetpoint(const Vec3& v_W, double yaw_rate, double now_s, std::vector<std::uint8_t>& out) {
  Send(VelocitySetpoint(o_.target_system, v_W, yaw_rate, now_s), now_s, out);
}

std::optional<mav::CommandLong> MavlinkVehicle::TakeoffStep(const VehicleCommand& cmd, double now_s, Vec3& v_sp_W,
                                                            bool& stream) {
  const VehicleState& s = report_.state;
  const AutopilotMode mode = acked_mode_.value_or(report_.mode);
  const bool px4 = o_.autopilot == Autopilot::kPx4;
  stream = px4 && s.armed;  // PX4's proof of life ahead of OFFBOARD
  if (!s.armed) {
    takeoff_acked_ = false;
    if (!px4 && mode != AutopilotMode::kOffboard) return ModeCommand(AutopilotMode::kOffboard);
    if (!ArmRefusal(now_s).empty()) return std::nullopt;
    return Command(mav::kMavCmdComponentArmDisarm, 1);
  }
  if (!takeoff_acked_ && report_.landed) {
    mav::CommandLong c = Command(mav::kMavCmdNavTakeoff, 0, px4 ? kNaN : static_cast<float>(cmd.takeoff_altitude));
    if (px4) c.param4 = c.param5 = c.param6 = kNaN;  // yaw, latitude, longitude: the current ones
    return c;
  }
  if (!px4) return std::nullopt;  // ArduPilot climbs to the asked altitude inside GUIDED
  // PX4 holds at MIS_TAKEOFF_ALT after AUTO.TAKEOFF; from there a climb by set-points.
  if (mode == AutopilotMode::kTakeoff || report_.landed) return std::nullopt;
  const double error = cmd.takeoff_altitude - (s.p_W.z() - o_.p_W_origin.z());  // above home
  v_sp_W =
      Vec3(0, 0, std::abs(error) < o_.altitude_tolerance ? 0.0 : std::clamp(error, -o_.climb_speed, o_.climb_speed));
  if (mode != AutopilotMode::kOffboard) return ModeCommand(AutopilotMode::kOffboard);
  return std::nullopt;
}

std::vector<std::uint8_t> MavlinkVehicle::Command(const VehicleCommand& cmd, double now_s) {
  std::vector<std::uint8_t> out;
  if (now_s - last_heartbeat_s_ >= kHeartbeatPeriod_s - 1e-9) {
    last_heartbeat_s_ = now_s;
    mav::Heartbeat hb;
    hb.type = mav::kMavTypeOnboardController;
    hb.autopilot = mav::kMavAutopilotInvalid;
    hb.system_status = mav::kMavStateActive;
    Send(hb, now_s, out);
  }
  ServicePending(now_s, out);

  const VehicleState& s = report_.state;
  const AutopilotMode mode = acked_mode_.value_or(report_.mode);
  const bool px4 = o_.autopilot == Autopilot::kPx4;
  const bool flying = s.armed && !report_.landed;
  Vec3 v_sp_W = Vec3::Zero();
  double yaw_rate_sp = 0;
  bool stream = false;
  std::optional<mav::CommandLong> next;
  switch (cmd.mode) {
    case FlightMode::kVelocity:
      v_sp_W = cmd.v_W;
      yaw_rate_sp = cmd.yaw_rate;
      stream = s.armed;
      if (flying && mode != AutopilotMode::kOffboard) next = ModeCommand(AutopilotMode::kOffboard);
      break;
    case FlightMode::kTakeoff: next = TakeoffStep(cmd, now_s, v_sp_W, stream); break;
    case FlightMode::kHold:
      stream = px4 && s.armed;
      if (flying && mode != AutopilotMode::kHold) next = ModeCommand(AutopilotMode::kHold);
      break;
    case FlightMode::kLand:
      if (flying && mode != AutopilotMode::kLand) next = Command(mav::kMavCmdNavLand, 0, kNaN);
      break;
  }
  if (stream && Health(now_s) == LinkHealth::kOk) SendSetpoint(v_sp_W, yaw_rate_sp, now_s, out);
  if (next && !pending_ && now_s >= refused_until_s_) SendCommand(*next, now_s, out);
  return out;
}

}  // namespace interceptor::vehicle
