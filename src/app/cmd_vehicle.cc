// interceptor vehicle check|hover --vehicle URL: one vehicle on the wall clock, before a mission
// flies it. check waits for the autopilot and says what it reports and whether this end would
// arm it; hover takes off to --altitude, holds --seconds and lands, through the same companion
// the agents fly with (RemoteMavlinkVehicle, vehicle/mavlink_vehicle.h). W is the autopilot's
// local frame turned ENU (its origin where it was powered on).
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/cli_checks.h"
#include "app/distributed.h"
#include "app/commands.h"
#include "app/vehicle_link.h"
#include "comms/dds_domain.h"
#include "core/error.h"
#include "core/frames.h"
#include "vehicle/endpoint.h"

namespace interceptor {

namespace {

using WallClock = std::chrono::steady_clock;
constexpr double kTick = 0.02;  // [s] the agents' control step
constexpr double kAltitudeTolerance =
    0.2;  // [m] taken off: this close to the asked altitude (the companion climbs to 0.15)

struct VehicleCliOptions {
  std::string vehicle, key;
  double timeout_s = 30, altitude = 3, seconds = 5;
  DdsOptions dds;  // px4:dds: the domain PX4's topics are on
};

// The companion on the wall clock: one tick reads what came, sends the command, and waits for
// the next 20 ms.
class WallClockVehicle {
 public:
  explicit WallClockVehicle(const VehicleCliOptions& o)
      : endpoint_(vehicle::ParseVehicleEndpoint(o.vehicle)),
        domain_(endpoint_.kind == vehicle::EndpointKind::kPx4Dds ? JoinDomain(o.dds, "vehicle") : nullptr),
        vehicle_(Open(endpoint_, domain_), Vec3::Zero(), nullptr,
                 o.key.empty() ? std::nullopt : std::optional(mavlink::ReadSigningKeyFile(o.key, 0)), UnixUsNow()),
        t0_(WallClock::now()) {}

  double Now() const { return std::chrono::duration<double>(WallClock::now() - t0_).count(); }
  VehicleState Tick(const VehicleCommand& cmd) {
    std::this_thread::sleep_until(t0_ + std::chrono::duration<double>(kTick * static_cast<double>(++ticks_)));
    const double t = Now();
    const VehicleState s = vehicle_.Read(t, VehicleState{}, std::nullopt, 0);
    VehicleCommand c = cmd;
    c.stamp = t;
    vehicle_.Write(c, t);
    return s;
  }
  // Ticks with `cmd` until `done` or the time-out; true when done.
  template <class Done>
  bool Until(const VehicleCommand& cmd, double timeout_s, Done done) {
    for (const double end = Now() + timeout_s; Now() < end;)
      if (done(Tick(cmd))) return true;
    return false;
  }
  const vehicle::MavlinkVehicle* companion() const { return vehicle_.companion(); }
  std::string url() const { return vehicle::ToString(endpoint_); }

 private:
  static std::unique_ptr<vehicle::ByteLink> Open(const vehicle::VehicleEndpoint& e,
                                                 const std::shared_ptr<DdsDomain>& domain) {
    if (e.kind == vehicle::EndpointKind::kSim)
      throw InputError(
          "vehicle: --vehicle must be an autopilot's endpoint (mavlink:udpin://, "
          "mavlink:udp://, mavlink:serial:, px4:dds[:NS]), not " +
          vehicle::ToString(e));
    return OpenCompanionLink(e, domain ? domain->participant() : 0);
  }
  static std::uint64_t UnixUsNow() {
    return static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count());
  }

  vehicle::VehicleEndpoint endpoint_;
  std::shared_ptr<DdsDomain> domain_;  // px4:dds only
  RemoteMavlinkVehicle vehicle_;
  WallClock::time_point t0_;
  long ticks_ = 0;
};

VehicleCommand Order(FlightMode m, double altitude = 0) {
  VehicleCommand c;
  c.mode = m;
  c.takeoff_altitude = altitude;
  return c;
}

// What the autopilot says of itself, and whether this end would arm it.
nlohmann::json Report(const WallClockVehicle& v) {
  const vehicle::MavlinkVehicle* c = v.companion();
  if (!c) return {{"vehicle", v.url()}, {"heard", false}};
  const vehicle::AutopilotReport& r = c->report();
  const double t = v.Now();
  const std::string refusal = c->ArmRefusal(t);
  return {{"vehicle", v.url()},
          {"heard", true},
          {"autopilot", vehicle::ToString(c->options().autopilot)},
          {"system_id", c->options().target_system},
          {"link", vehicle::ToString(c->Health(t))},
          {"mode", vehicle::ToString(r.mode)},
          {"armed", r.state.armed},
          {"landed", r.landed},
          {"p_W_m", {r.state.p_W.x(), r.state.p_W.y(), r.state.p_W.z()}},
          {"yaw_rad", r.state.yaw},
          {"battery_fraction", r.battery_fraction},
          {"would_arm", refusal.empty()},
          {"arm_refusal", refusal}};
}

int Check(const VehicleCliOptions& o) {
  WallClockVehicle v(o);
  const bool heard = v.Until(Order(FlightMode::kHold), o.timeout_s, [&](const VehicleState&) {
    return v.companion() && v.companion()->report().position_s >= 0 && v.companion()->report().heartbeat_seen;
  });
  std::cout << Report(v).dump(2) << "\n";
  if (heard) return 0;
  std::cerr << "vehicle check: no autopilot's HEARTBEAT and LOCAL_POSITION_NED on " << v.url() << " in " << o.timeout_s
            << " s\n";
  return 1;
}

// Take off, hold, land: each stage's time, and the first that did not finish in --timeout.
int Hover(const VehicleCliOptions& o) {
  WallClockVehicle v(o);
  nlohmann::json out = {{"vehicle", v.url()}, {"altitude_m", o.altitude}};
  double z_max = 0;
  const auto stage = [&](const char* name, const VehicleCommand& cmd, double timeout_s, auto done) {
    const double t0 = v.Now();
    const bool ok = v.Until(cmd, timeout_s, [&](const VehicleState& s) {
      z_max = std::max(z_max, s.p_W.z());
      return done(s);
    });
    out[name] = {{"done", ok}, {"s", v.Now() - t0}};
    return ok;
  };
  bool ok = stage("takeoff", Order(FlightMode::kTakeoff, o.altitude), o.timeout_s, [&](const VehicleState& s) {
    return s.link_ok && s.airborne && std::abs(s.p_W.z() - o.altitude) < kAltitudeTolerance;
  });
  if (ok) {  // the hold lasts its seconds unless the link goes
    ok = !stage("hold", Order(FlightMode::kHold), o.seconds, [](const VehicleState& s) { return !s.link_ok; });
    out["hold"]["done"] = ok;
  }
  if (ok)
    ok = stage("land", Order(FlightMode::kLand), o.timeout_s,
               [](const VehicleState& s) { return s.link_ok && !s.armed && !s.airborne; });
  out["highest_m"] = z_max;
  out["report"] = Report(v);
  out["ok"] = ok;
  std::cout << out.dump(2) << "\n";
  return ok ? 0 : 1;
}

}  // namespace

void RegisterVehicleCommands(CLI::App& app) {
  auto o = std::make_shared<VehicleCliOptions>();
  CLI::App* v = app.add_subcommand(
      "vehicle", "One vehicle over MAVLink 2 or PX4's DDS topics on the wall clock: check it, or hover it");
  v->require_subcommand(1);
  const auto common = [&](CLI::App* c) {
    c->add_option("--vehicle", o->vehicle,
                  "mavlink:udpin://HOST:PORT, mavlink:udp://HOST:PORT, mavlink:serial:DEV:BAUD or px4:dds[:NS]")
        ->required();
    c->add_option("--domain", o->dds.domain, "px4:dds: the DDS domain id (default: the configuration's, else 0)")
        ->check(DomainCheck());
    c->add_option("--dds-config", o->dds.config, "px4:dds: a Cyclone DDS XML configuration");
    c->add_option("--vehicle-key", o->key, "a MAVLink 2 signing key file (64 hex digits)");
    c->add_option("--timeout", o->timeout_s, "seconds to wait for each stage")
        ->capture_default_str()
        ->check(SecondsCheck(3600, "a time-out"));
  };
  CLI::App* check =
      v->add_subcommand("check", "wait for the autopilot; print its mode, state and whether it would arm");
  common(check);
  check->callback([o] { std::exit(Check(*o)); });
  CLI::App* hover = v->add_subcommand("hover", "take off to --altitude, hold --seconds, land and disarm");
  common(hover);
  hover->add_option("--altitude", o->altitude, "metres above home")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 50.0));
  hover->add_option("--seconds", o->seconds, "seconds of hold")->capture_default_str()->check(CLI::Range(0.0, 600.0));
  hover->callback([o] { std::exit(Hover(*o)); });
}

}  // namespace interceptor
