// The companion computer's end of a MAVLink 2 link to one autopilot (PX4 or ArduPilot): the
// agent's VehicleCommand in, the frames for the autopilot out; the autopilot's frames in, the
// vehicle's state in W out. Pure: bytes and times in, bytes out; the transport (UDP, serial,
// the simulator's in-process pipe) is the caller's.
//
//   the agent asks      this end sends
//   kTakeoff            PX4: ARM, NAV_TAKEOFF (NaN: PX4 climbs to MIS_TAKEOFF_ALT), then OFFBOARD and
//                       a climb by velocity set-points to the asked altitude;
//                       ArduPilot: GUIDED, ARM, NAV_TAKEOFF to the asked altitude
//                       (altitudes above home: the autopilot's local origin, where it was powered on)
//   kVelocity           SET_POSITION_TARGET_LOCAL_NED (velocity and yaw rate, kVelocityYawRateMask)
//                       every tick, and OFFBOARD / GUIDED when the autopilot is in another mode
//   kHold               DO_SET_MODE AUTO.LOITER (PX4) / BRAKE (ArduPilot)
//   kLand               NAV_LAND
// One COMMAND_LONG is in flight at a time (MAVLink's command protocol): sent again every
// command_retry_s with confirmation counted up until its COMMAND_ACK, given up after
// command_attempts; a refusal (DENIED, TEMPORARILY_REJECTED, ...) is noted and retried after
// refused_backoff_s. PX4 takes OFFBOARD only after set-points have streamed for a while, so on PX4
// this end streams a zero velocity whenever it is armed and not flying velocity.
//
// Safety (tests/vehicle/mavlink_vehicle_test.cc):
//   - no set-point leaves from a state older than state_timeout_s: the autopilot's own
//     offboard-loss failsafe (PX4) or GUIDED time-out (ArduPilot) takes over;
//   - arming waits until the state is fresh, the position estimate is inside the fence
//     (position_allowed) and the autopilot is in the mode this end asked for; ArmRefusal() says
//     why it waits.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/vehicle.h"
#include "vehicle/autopilot_modes.h"
#include "vehicle/mavlink_frame.h"

namespace interceptor::vehicle {

struct MavlinkVehicleOptions {
  Autopilot autopilot = Autopilot::kPx4;
  std::uint8_t target_system = 1;  // the autopilot's system id; this end uses it too, with component 191
  std::optional<mavlink::SigningKey> key;
  Vec3 p_W_origin = Vec3::Zero();  // [m] where in W the autopilot's local NED origin lies
  double state_timeout_s = 0.2;    // set-points are never sent from an older state
  double link_timeout_s = 1.0;     // nothing heard for this long: the link is lost
  double command_retry_s = 0.5;
  int command_attempts = 5;
  double refused_backoff_s = 0.5;
  double climb_speed = 1.0;           // [m/s] PX4's climb from MIS_TAKEOFF_ALT to the asked altitude
  double altitude_tolerance = 0.15;   // [m]
  std::uint64_t unix_us_at_zero = 0;  // the wall clock at time 0, for signing timestamps
  // The fence the position must lie in before arming (empty: any position).
  std::function<bool(const Vec3& p_W)> position_allowed;
};

enum class LinkHealth { kNeverHeard, kOk, kStale, kLost };
const char* ToString(LinkHealth h);

// What the autopilot says of itself, in W.
struct AutopilotReport {
  VehicleState state;  // p_W, v_W (dead-reckoned to now between positions), R_WB, w_B, yaw, armed, airborne, dead
  AutopilotMode mode = AutopilotMode::kUnknown;
  bool landed = true;
  double battery_fraction = -1;  // [0, 1], -1: not reported
  double heard_s = -1;           // the last frame [s, this end's clock]
  double position_s = -1;        // the last LOCAL_POSITION_NED
  bool heartbeat_seen = false;
};

// A velocity and yaw-rate set-point (W, rad/s about W z) as SET_POSITION_TARGET_LOCAL_NED.
mavlink::SetPositionTargetLocalNed VelocitySetpoint(std::uint8_t target_system, const Vec3& v_W, double yaw_rate,
                                                    double now_s);

class MavlinkVehicle {
 public:
  explicit MavlinkVehicle(MavlinkVehicleOptions o);

  // Frames from the autopilot.
  void Receive(std::span<const std::uint8_t> bytes, double now_s);
  // The agent's command for this tick; returns the bytes for the autopilot.
  std::vector<std::uint8_t> Command(const VehicleCommand& cmd, double now_s);

  // The state as of now (position dead-reckoned from the last LOCAL_POSITION_NED).
  VehicleState State(double now_s) const;
  const AutopilotReport& report() const { return report_; }
  const MavlinkVehicleOptions& options() const { return o_; }
  LinkHealth Health(double now_s) const;
  // Why this end does not arm now (empty: it may).
  std::string ArmRefusal(double now_s) const;
  // What happened worth a line in the log (refusals, the autopilot's STATUSTEXT), since the last call.
  std::vector<std::string> TakeNotes();

  const mavlink::ParserStats& parser_stats() const { return parser_.stats(); }
  std::uint64_t bytes_sent() const { return bytes_sent_; }
  std::uint64_t bytes_received() const { return bytes_received_; }

 private:
  struct Pending {
    mavlink::CommandLong cmd;
    double sent_s = 0;
    int attempts = 0;
  };
  void OnFrame(const mavlink::Frame& f, double now_s);
  void OnAck(const mavlink::CommandAck& ack, double now_s);
  // The take-off's next command, if any (stages: mode, arm, take-off, climb), and its set-point.
  std::optional<mavlink::CommandLong> TakeoffStep(const VehicleCommand& cmd, double now_s, Vec3& v_sp_W, bool& stream);
  mavlink::CommandLong Command(std::uint16_t id, float p1 = 0, float p7 = 0) const;
  mavlink::CommandLong ModeCommand(AutopilotMode m) const;
  void SendCommand(const mavlink::CommandLong& c, double now_s, std::vector<std::uint8_t>& out);
  void ServicePending(double now_s, std::vector<std::uint8_t>& out);
  void SendSetpoint(const Vec3& v_W, double yaw_rate, double now_s, std::vector<std::uint8_t>& out);
  template <class M>
  void Send(const M& msg, double now_s, std::vector<std::uint8_t>& out);
  std::uint64_t UnixUs(double now_s) const;

  MavlinkVehicleOptions o_;
  mavlink::Encoder encoder_;
  mavlink::Parser parser_;
  AutopilotReport report_;
  std::optional<Pending> pending_;
  double refused_until_s_ = -1;              // after a refusal, nothing is asked again before this
  std::optional<AutopilotMode> acked_mode_;  // a mode the autopilot accepted, until its heartbeat shows it
  bool takeoff_acked_ = false;               // this take-off's NAV_TAKEOFF was accepted
  double last_heartbeat_s_ = -1e9;
  std::vector<std::string> notes_;
  std::uint64_t bytes_sent_ = 0, bytes_received_ = 0;
};

}  // namespace interceptor::vehicle
