#include "vehicle/emulated_autopilot.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace interceptor::vehicle {
namespace mav = mavlink;

namespace {
constexpr float kPx4ForceDisarm = 21196;  // MAV_CMD_COMPONENT_ARM_DISARM param2: force
constexpr double kHomeAmsl_m = 0;         // the emulated home's altitude above mean sea level
constexpr std::uint64_t kEmulatorUnixUsAtZero = 1'767'225'600'000'000ULL;  // 2026-01-01: signing clock at t = 0
}  // namespace

double EmulatedAutopilot::AltitudeAboveHome(const VehicleState& s) const { return s.p_W.z() - p_W_origin_.z(); }

bool EmulatedAutopilot::Schedule::Due(double now_s) {
  if (now_s < next_s - 1e-9) return false;
  next_s += period_s;
  if (next_s <= now_s) next_s = now_s + period_s;  // after a pause: no burst of late messages
  return true;
}

EmulatedAutopilot::EmulatedAutopilot(Autopilot a, std::uint8_t sysid, const Vec3& p_W_origin,
                                     std::optional<mav::SigningKey> key, EmulatedAutopilotRules rules)
    : autopilot_(a),
      sysid_(sysid),
      p_W_origin_(p_W_origin),
      rules_(rules),
      encoder_(sysid, mav::kMavCompIdAutopilot1, key),
      parser_(key),
      mode_(a == Autopilot::kPx4 ? AutopilotMode::kHold : AutopilotMode::kManual) {}

template <class M>
void EmulatedAutopilot::Queue(const M& msg) {
  const auto frame =
      encoder_.Encode(msg, kEmulatorUnixUsAtZero + static_cast<std::uint64_t>(std::max(0.0, now_s_) * 1e6));
  outbox_.insert(outbox_.end(), frame.begin(), frame.end());
}

void EmulatedAutopilot::Say(std::uint8_t severity, const std::string& text) {
  mav::StatusText st;
  st.severity = severity;
  std::copy_n(text.begin(), std::min(text.size(), st.text.size()), st.text.begin());  // unterminated when 50 long
  Queue(st);
}

void EmulatedAutopilot::SetMode(AutopilotMode m) {
  if (m != AutopilotMode::kHold || mode_ != AutopilotMode::kHold) failsafe_since_s_ = -1;
  if (m == AutopilotMode::kOffboard) velocity_target_ = false;  // GUIDED begins holding where it is
  mode_ = m;
}

// --- The companion's frames -------------------------------------------------------------------------

void EmulatedAutopilot::Receive(std::span<const std::uint8_t> bytes, double now_s) {
  now_s_ = now_s;
  stats_.bytes_in += bytes.size();
  std::vector<mav::Frame> frames;
  parser_.Feed(bytes, frames);
  for (const mav::Frame& f : frames) OnFrame(f, now_s);
}

void EmulatedAutopilot::OnFrame(const mav::Frame& f, double now_s) {
  if (auto sp = mav::Decode<mav::SetPositionTargetLocalNed>(f)) {
    if (sp->target_system != sysid_) return;
    if (sp->coordinate_frame != mav::kMavFrameLocalNed || sp->type_mask != mav::kVelocityYawRateMask) {
      Say(mav::kMavSeverityWarning, "Set-point ignored: LOCAL_NED velocity only");
      return;
    }
    ++stats_.setpoints;
    v_sp_W_ = NedToEnu(Vec3(sp->vx, sp->vy, sp->vz));
    yaw_rate_sp_ = YawRateNedToEnu(sp->yaw_rate);
    setpoint_s_ = now_s;
    setpoint_times_.push_back(now_s);
    while (!setpoint_times_.empty() && setpoint_times_.front() < now_s - rules_.offboard_window_s)
      setpoint_times_.pop_front();
    velocity_target_ = true;
  } else if (auto c = mav::Decode<mav::CommandLong>(f)) {
    if (c->target_system == sysid_) OnCommand(*c, now_s);
  }
}

bool EmulatedAutopilot::OffboardStreamHealthy(double now_s) const {
  if (now_s - setpoint_s_ > rules_.offboard_loss_timeout_s) return false;
  const auto recent = std::count_if(setpoint_times_.begin(), setpoint_times_.end(),
                                    [&](double t) { return t >= now_s - rules_.offboard_window_s; });
  return static_cast<double>(recent) > rules_.offboard_min_rate_hz * rules_.offboard_window_s;
}

std::uint8_t EmulatedAutopilot::OnArm(const mav::CommandLong& c) {
  if (c.param1 > 0.5f) {
    if (armed_) {
      Say(mav::kMavSeverityWarning, "Arming denied: already armed");
      return mav::kMavResultDenied;
    }
    if (airborne_) {
      Say(mav::kMavSeverityWarning, "Arming denied: not landed");
      return mav::kMavResultDenied;
    }
    if (autopilot_ == Autopilot::kArduPilot && mode_ != AutopilotMode::kOffboard) {
      Say(mav::kMavSeverityWarning, "Arm: mode not armable");
      return mav::kMavResultFailed;
    }
    armed_ = true;
    return mav::kMavResultAccepted;
  }
  const bool force = autopilot_ == Autopilot::kPx4 && c.param2 == kPx4ForceDisarm;
  if (airborne_ && !force) {
    Say(mav::kMavSeverityWarning, "Disarming denied: not landed");
    return mav::kMavResultDenied;
  }
  armed_ = false;
  takeoff_altitude_.reset();
  return mav::kMavResultAccepted;
}

std::uint8_t EmulatedAutopilot::OnSetMode(const mav::CommandLong& c, double now_s) {
  const AutopilotMode m = RequestedMode(autopilot_, c);
  if (m == AutopilotMode::kUnknown || m == AutopilotMode::kTakeoff) return mav::kMavResultUnsupported;
  if (autopilot_ == Autopilot::kPx4 && m == AutopilotMode::kOffboard && !OffboardStreamHealthy(now_s)) {
    Say(mav::kMavSeverityWarning, "Switching to Offboard is currently not available");
    return mav::kMavResultTemporarilyRejected;
  }
  if (autopilot_ == Autopilot::kArduPilot && m != AutopilotMode::kOffboard) takeoff_altitude_.reset();
  if (autopilot_ == Autopilot::kPx4) takeoff_altitude_.reset();
  SetMode(m);
  return mav::kMavResultAccepted;
}

std::uint8_t EmulatedAutopilot::OnTakeoff(const mav::CommandLong& c) {
  if (!armed_ || airborne_) {
    Say(mav::kMavSeverityWarning, airborne_ ? "Takeoff denied: already flying" : "Takeoff denied: disarmed");
    return autopilot_ == Autopilot::kPx4 ? mav::kMavResultDenied : mav::kMavResultFailed;
  }
  if (autopilot_ == Autopilot::kArduPilot) {
    if (mode_ != AutopilotMode::kOffboard) {
      Say(mav::kMavSeverityWarning, "Takeoff: only in GUIDED");
      return mav::kMavResultFailed;
    }
    takeoff_altitude_ = static_cast<double>(c.param7);  // above home
    return mav::kMavResultAccepted;
  }
  // PX4: param7 is AMSL (home at kHomeAmsl_m); NaN takes MIS_TAKEOFF_ALT above home.
  takeoff_altitude_ = std::isfinite(c.param7) ? static_cast<double>(c.param7) - kHomeAmsl_m : rules_.takeoff_altitude_m;
  SetMode(AutopilotMode::kTakeoff);
  return mav::kMavResultAccepted;
}

void EmulatedAutopilot::OnCommand(const mav::CommandLong& c, double now_s) {
  ++stats_.commands;
  std::uint8_t result = mav::kMavResultUnsupported;
  switch (c.command) {
    case mav::kMavCmdComponentArmDisarm: result = OnArm(c); break;
    case mav::kMavCmdDoSetMode: result = OnSetMode(c, now_s); break;
    case mav::kMavCmdNavTakeoff: result = OnTakeoff(c); break;
    case mav::kMavCmdNavLand:
      takeoff_altitude_.reset();
      SetMode(AutopilotMode::kLand);
      result = mav::kMavResultAccepted;
      break;
    default: break;
  }
  if (result != mav::kMavResultAccepted) ++stats_.refusals;
  mav::CommandAck ack;
  ack.command = c.command;
  ack.result = result;
  ack.target_system = sysid_;  // the companion shares the vehicle's system id
  ack.target_component = mav::kMavCompIdOnboardComputer;
  Queue(ack);
}

// --- One tick ------------------------------------------------------------------------------------------

void EmulatedAutopilot::ApplyFailsafes(double now_s) {
  if (autopilot_ == Autopilot::kPx4) {
    if (mode_ == AutopilotMode::kOffboard && now_s - setpoint_s_ > rules_.offboard_loss_timeout_s) {
      ++stats_.offboard_losses;
      Say(mav::kMavSeverityWarning, "Failsafe: no offboard set-points, holding");
      mode_ = AutopilotMode::kHold;
      failsafe_since_s_ = now_s;
    }
    if (mode_ == AutopilotMode::kHold && failsafe_since_s_ >= 0 && now_s - failsafe_since_s_ > rules_.failsafe_hold_s) {
      Say(mav::kMavSeverityWarning, "Failsafe: landing");
      SetMode(AutopilotMode::kLand);
    }
    return;
  }
  if (mode_ == AutopilotMode::kOffboard && velocity_target_ && now_s - setpoint_s_ > rules_.guided_timeout_s) {
    ++stats_.guided_timeouts;
    velocity_target_ = false;  // ArduPilot stops and waits in GUIDED
  }
}

VehicleCommand EmulatedAutopilot::Update(double now_s, const VehicleState& physical) {
  now_s_ = now_s;
  airborne_ = physical.airborne;
  // The flight controller stopped the motors after a landing: disarmed. Armed on the ground with
  // no take-off for the pre-flight time: disarmed too (PX4 COM_DISARM_PRFLT, ArduPilot DISARM_DELAY).
  if (physical_armed_ && !physical.armed) armed_ = false;
  physical_armed_ = physical.armed;
  if (armed_ && !physical.armed && !takeoff_altitude_) {
    if (armed_on_ground_since_s_ < 0) armed_on_ground_since_s_ = now_s;
    if (now_s - armed_on_ground_since_s_ > rules_.preflight_disarm_s) {
      Say(mav::kMavSeverityInfo, "Disarmed: no take-off");
      armed_ = false;
    }
  } else {
    armed_on_ground_since_s_ = -1;
  }
  if (physical.dead) armed_ = false;
  ApplyFailsafes(now_s);

  VehicleCommand cmd;
  cmd.stamp = now_s;
  cmd.mode = FlightMode::kHold;
  if (!armed_) return cmd;
  if (takeoff_altitude_) {
    cmd.mode = FlightMode::kTakeoff;
    cmd.takeoff_altitude = *takeoff_altitude_;
    if (physical.airborne && std::abs(AltitudeAboveHome(physical) - *takeoff_altitude_) < rules_.altitude_tolerance_m) {
      takeoff_altitude_.reset();
      if (autopilot_ == Autopilot::kPx4) SetMode(AutopilotMode::kHold);
      velocity_target_ = false;  // ArduPilot holds at the take-off altitude until a set-point comes
    }
    return cmd;
  }
  switch (mode_) {
    case AutopilotMode::kOffboard:
      // PX4 flies the stream's last set-point (its loss is ApplyFailsafes'); ArduPilot a velocity
      // target until it times out.
      if (physical.airborne && (autopilot_ == Autopilot::kPx4 || velocity_target_)) {
        cmd.mode = FlightMode::kVelocity;
        cmd.v_W = v_sp_W_;
        cmd.yaw_rate = yaw_rate_sp_;
      }
      break;
    case AutopilotMode::kLand: cmd.mode = FlightMode::kLand; break;
    default: break;  // hold, and a pilot's mode with no pilot
  }
  return cmd;
}

std::vector<std::uint8_t> EmulatedAutopilot::Publish(double now_s, const VehicleState& s) {
  now_s_ = now_s;
  const auto boot_ms = static_cast<std::uint32_t>(std::max(0.0, now_s) * 1000.0);
  if (heartbeat_.Due(now_s)) {
    mav::Heartbeat hb;
    hb.type = mav::kMavTypeQuadrotor;
    hb.autopilot = autopilot_ == Autopilot::kPx4 ? mav::kMavAutopilotPx4 : mav::kMavAutopilotArdupilotmega;
    hb.base_mode =
        static_cast<std::uint8_t>(mav::kMavModeFlagCustomModeEnabled | (armed_ ? mav::kMavModeFlagSafetyArmed : 0));
    hb.custom_mode = CustomMode(autopilot_, mode_);
    hb.system_status = s.dead ? mav::kMavStateFlightTermination : armed_ ? mav::kMavStateActive : mav::kMavStateStandby;
    Queue(hb);
  }
  if (sys_status_.Due(now_s)) {
    mav::SysStatus ss;
    ss.voltage_battery = 0xFFFF;  // the simulator has no battery
    Queue(ss);
  }
  if (extended_.Due(now_s)) {
    mav::ExtendedSysState es;
    es.landed_state = !s.airborne                     ? mav::kMavLandedStateOnGround
                      : takeoff_altitude_             ? mav::kMavLandedStateTakeoff
                      : mode_ == AutopilotMode::kLand ? mav::kMavLandedStateLanding
                                                      : mav::kMavLandedStateInAir;
    Queue(es);
  }
  if (attitude_.Due(now_s)) {
    const Quat q_NF(AttitudeEnuFluToNedFrd(s.R_WB));
    const Vec3 w_F = R_FrdFromFlu() * s.w_B;
    mav::AttitudeQuaternion aq;
    aq.time_boot_ms = boot_ms;
    aq.q1 = static_cast<float>(q_NF.w());
    aq.q2 = static_cast<float>(q_NF.x());
    aq.q3 = static_cast<float>(q_NF.y());
    aq.q4 = static_cast<float>(q_NF.z());
    aq.rollspeed = static_cast<float>(w_F.x());
    aq.pitchspeed = static_cast<float>(w_F.y());
    aq.yawspeed = static_cast<float>(w_F.z());
    Queue(aq);
  }
  if (position_.Due(now_s)) {
    const Vec3 p_N = EnuToNed(s.p_W - p_W_origin_), v_N = EnuToNed(s.v_W);
    mav::LocalPositionNed lp;
    lp.time_boot_ms = boot_ms;
    lp.x = static_cast<float>(p_N.x());
    lp.y = static_cast<float>(p_N.y());
    lp.z = static_cast<float>(p_N.z());
    lp.vx = static_cast<float>(v_N.x());
    lp.vy = static_cast<float>(v_N.y());
    lp.vz = static_cast<float>(v_N.z());
    Queue(lp);
  }
  stats_.bytes_out += outbox_.size();
  return std::exchange(outbox_, {});
}

}  // namespace interceptor::vehicle
