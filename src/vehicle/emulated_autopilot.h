// The autopilot's end of a MAVLink link, as the simulator serves it: PX4's or ArduPilot's rules
// for modes, arming, set-points and failsafes on top of the simulator's flight controller. The
// frames in are the companion's; the output is the simulator's VehicleCommand for the tick and
// the autopilot's frames (acknowledgements, STATUSTEXT, state at its rates). Pure like
// MavlinkVehicle: bytes and times in, bytes out.
//
// The rules and their values (EmulatedAutopilotRules; the README's table gives the sources):
//   PX4       OFFBOARD is refused (TEMPORARILY_REJECTED) unless set-points have come at more than
//             2 Hz over the last second; set-points stopping for COM_OF_LOSS_T (1 s) in OFFBOARD
//             put the vehicle in Hold, and COM_FAIL_ACT_T (5 s) later it lands (COM_OBL_RC_ACT Land);
//             NAV_TAKEOFF climbs to param7 (AMSL; home is at 0 m) or MIS_TAKEOFF_ALT (2.5 m) when
//             NaN, then holds (AUTO.LOITER)
//   ArduPilot GUIDED velocity set-points older than GUIDED_POSVEL_TIMEOUT_MS (3 s) stop the vehicle; take-off
//             only in GUIDED and armed (else FAILED), to param7 above home
//   both      arming refused (DENIED) unless landed and disarmed; disarming refused in the air
//             (DENIED) but with PX4's force code 21196 in param2; armed on the ground without a
//             take-off for 10 s: disarmed (COM_DISARM_PRFLT, DISARM_DELAY)
// State out: HEARTBEAT 1 Hz, SYS_STATUS 1 Hz, EXTENDED_SYS_STATE 5 Hz, LOCAL_POSITION_NED 30 Hz,
// ATTITUDE_QUATERNION 50 Hz (PX4's onboard-link rates for the last two).
// The manipulator and its switches are not the autopilot's: they do not travel on this link.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/vehicle.h"
#include "vehicle/autopilot_modes.h"
#include "vehicle/mavlink_frame.h"

namespace interceptor::vehicle {

struct EmulatedAutopilotRules {
  double offboard_min_rate_hz = 2.0;     // PX4: set-points faster than this keep OFFBOARD
  double offboard_window_s = 1.0;        // PX4: ... over this window, before OFFBOARD is taken
  double offboard_loss_timeout_s = 1.0;  // PX4 COM_OF_LOSS_T
  double failsafe_hold_s = 5.0;          // PX4 COM_FAIL_ACT_T: the hold before the failsafe lands
  double takeoff_altitude_m = 2.5;       // PX4 MIS_TAKEOFF_ALT
  double guided_timeout_s = 3.0;         // ArduPilot GUIDED_POSVEL_TIMEOUT_MS
  double altitude_tolerance_m = 0.15;    // a take-off is done this close to its altitude
  double preflight_disarm_s = 10.0;      // PX4 COM_DISARM_PRFLT, ArduPilot DISARM_DELAY: armed, no take-off
};

struct EmulatedAutopilotStats {
  std::uint64_t bytes_in = 0, bytes_out = 0;
  std::uint64_t setpoints = 0, commands = 0, refusals = 0;
  std::uint64_t offboard_losses = 0;  // PX4: OFFBOARD left for Hold, its set-points stopped
  std::uint64_t guided_timeouts = 0;  // ArduPilot: stopped in GUIDED, no set-point for GUIDED_POSVEL_TIMEOUT_MS
};

class EmulatedAutopilot {
 public:
  // p_W_origin: where in W the autopilot's local NED origin (its power-on position) lies.
  EmulatedAutopilot(Autopilot a, std::uint8_t sysid, const Vec3& p_W_origin, std::optional<mavlink::SigningKey> key,
                    EmulatedAutopilotRules rules = {});

  // Frames from the companion.
  void Receive(std::span<const std::uint8_t> bytes, double now_s);
  // The simulator's command for this tick, given the vehicle as it is.
  VehicleCommand Update(double now_s, const VehicleState& physical);
  // The frames due now: answers first, then the state messages at their rates.
  std::vector<std::uint8_t> Publish(double now_s, const VehicleState& physical);

  AutopilotMode mode() const { return mode_; }
  bool armed() const { return armed_; }
  const EmulatedAutopilotStats& stats() const { return stats_; }
  const mavlink::ParserStats& parser_stats() const { return parser_.stats(); }
  const EmulatedAutopilotRules& rules() const { return rules_; }

 private:
  void OnFrame(const mavlink::Frame& f, double now_s);
  void OnCommand(const mavlink::CommandLong& c, double now_s);
  std::uint8_t OnArm(const mavlink::CommandLong& c);
  std::uint8_t OnSetMode(const mavlink::CommandLong& c, double now_s);
  std::uint8_t OnTakeoff(const mavlink::CommandLong& c);
  bool OffboardStreamHealthy(double now_s) const;
  double AltitudeAboveHome(const VehicleState& s) const;
  void SetMode(AutopilotMode m);
  void Say(std::uint8_t severity, const std::string& text);
  void ApplyFailsafes(double now_s);
  template <class M>
  void Queue(const M& msg);
  struct Schedule {
    double period_s;
    double next_s = 0;
    bool Due(double now_s);
  };

  Autopilot autopilot_;
  std::uint8_t sysid_;
  Vec3 p_W_origin_;
  EmulatedAutopilotRules rules_;
  mavlink::Encoder encoder_;
  mavlink::Parser parser_;
  std::vector<std::uint8_t> outbox_;
  double now_s_ = 0;  // the clock of the frames being encoded

  AutopilotMode mode_;
  bool armed_ = false;
  bool airborne_ = false;
  bool physical_armed_ = false;  // the flight controller's motors, last tick
  double armed_on_ground_since_s_ = -1;
  // [m] above home (the local origin) of a take-off under way: the simulator's take-off altitude
  // is the same height, its vehicle's rest on flat ground being the origin.
  std::optional<double> takeoff_altitude_;
  Vec3 v_sp_W_ = Vec3::Zero();
  double yaw_rate_sp_ = 0;
  double setpoint_s_ = -1e9;           // the last set-point's arrival
  std::deque<double> setpoint_times_;  // arrivals within the offboard window
  double failsafe_since_s_ = -1;       // PX4: offboard lost, holding before the land
  bool velocity_target_ = false;       // ArduPilot: a GUIDED velocity target is being flown

  Schedule heartbeat_{1.0}, sys_status_{1.0}, extended_{0.2}, position_{1.0 / 30}, attitude_{1.0 / 50};
  EmulatedAutopilotStats stats_;
};

}  // namespace interceptor::vehicle
