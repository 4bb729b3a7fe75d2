#include "app/runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <unistd.h>

#include "comms/bus.h"
#include "core/clock.h"
#include "core/error.h"
#include "mission/agent.h"
#include "oms/master.h"
#include "sim/oracle.h"
#include "sim/world.h"

namespace interceptor {

namespace {

constexpr double kControlDt = 0.02;   // [s] 50 Hz agents
constexpr double kMasterDt = 0.2;     // [s]
constexpr double kTelemetryDt = 0.1;  // [s] 10 Hz
constexpr double kVehicleHalf = 0.6;  // [m] breach: the vehicle's footprint leaves the arena
constexpr double kProgressEvery = 0.25;  // [s] wall time between progress-bar redraws

struct UavRun {
  std::string id;
  std::unique_ptr<Agent> agent;
  std::map<sim::CameraKind, std::int64_t> last_frame;
  bool took_off = false, landed = false, landed_in_zone = false;
  bool breaching = false;
  std::string last_task = "idle";
};


class EventLog {
 public:
  explicit EventLog(const std::string& path) {
    if (!path.empty()) file_.open(path);
  }
  void Write(const nlohmann::json& j) {
    if (file_) file_ << j.dump() << "\n";
  }

 private:
  std::ofstream file_;
};

}  // namespace

nlohmann::json RunMission(const Scenario& s, const RunOptions& o) {
  if (o.perception != "oracle" && o.perception != "camera")
    throw InputError("run: --perception must be camera or oracle");
  if (o.perception == "camera")
    throw InputError("run: the camera perception pipeline is not built yet; use --perception oracle");
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  const auto path = [&](const char* name) { return o.out_dir.empty() ? std::string() : o.out_dir + "/" + name; };
  EventLog events(path("events.jsonl"));
  std::ofstream telemetry;
  if (!o.out_dir.empty()) {
    telemetry.open(path("telemetry.csv"));
    telemetry << "t,id,x,y,z,vx,vy,vz,yaw,task\n";
  }

  sim::World world(s);
  sim::OraclePerception oracle({}, s.seed);
  InProcessBusOptions bus_opts;
  bus_opts.latency = o.bus_latency;
  bus_opts.loss = o.bus_loss;
  for (const FaultConfig& f : s.faults)
    if (f.kind == FaultKind::kCommLoss)
      bus_opts.partitions.push_back({f.at, f.until.value_or(1e18), f.uav.empty() ? "master" : f.uav});
  InProcessBus bus(bus_opts, s.seed);
  bus.Register("master");
  Master master(s);

  const Geofence fence = Geofence::ForArena(s.arena.size, s.arena.X_WA());
  INTERCEPTOR_CHECK(fence.ok(), "the arena hull failed");
  std::vector<UavRun> uavs;
  std::map<UavRole, int> per_role;
  for (const UavConfig& u : s.uavs) {
    MissionConfig cfg = MakeMissionConfig(s, u, per_role[u.role]++, o.strategy);
    cfg.adaptive_control = o.adaptive_control;
    UavRun r;
    r.id = u.id;
    r.agent = std::make_unique<Agent>(cfg, fence);
    bus.Register(u.id);
    uavs.push_back(std::move(r));
  }

  nlohmann::json summary;
  summary["scenario"] = s.name;
  summary["seed"] = s.seed;
  summary["perception"] = o.perception;
  summary["guidance"] = ToString(o.strategy);
  int collisions = 0, net_contacts = 0, crashes = 0, breaches = 0, switches = 0, popped = 0;
  bool captured = false;
  double capture_t = -1;
  std::string captured_by;
  std::vector<double> pop_times;
  double min_sep = 1e9;
  double last_master = -1e9, last_tel = -1e9, last_progress_wall = -1;
  SimClock clock;
  const Pose X_AW = s.arena.X_WA().inverse();
  const auto wall0 = std::chrono::steady_clock::now();

  while (world.time() < s.duration - 1e-9) {
    world.Advance(kControlDt);
    const double t = world.time();
    clock.Reset(SecondsToMicros(t));

    // Simulator events.
    for (const sim::SimEvent& e : world.TakeEvents()) {
      nlohmann::json j = {{"t", e.t}, {"uav", e.uav}, {"kind", e.kind}};
      if (!e.other.empty()) j["other"] = e.other;
      if (e.kind == "pop") {
        j["balloon"] = e.index;
        ++popped;
        pop_times.push_back(e.t);
      }
      if (e.kind == "landing") {
        j["in_zone"] = e.in_zone;
        for (auto& u : uavs)
          if (u.id == e.uav) u.landed = true, u.landed_in_zone = e.in_zone;
      }
      if (e.kind == "takeoff")
        for (auto& u : uavs)
          if (u.id == e.uav) u.took_off = true, u.landed = false;
      if (e.kind == "grab" && !captured) captured = true, capture_t = e.t, captured_by = e.uav;
      if (e.kind == "uav_collision") ++collisions;
      if (e.kind == "net_contact") ++net_contacts;
      if (e.kind == "crash") ++crashes;
      if (e.kind == "ball_released" || e.kind == "ball_dropped") j["value"] = e.value;
      if (e.kind == "ball_released" && !e.uav.empty()) {
        // Where the ball was relative to the releasing vehicle's basket (body axes): for tuning.
        const sim::BodyTruth& b = world.Truth().uavs.at(e.uav);
        const Vec3 rel = b.R_WB.transpose() * (world.Truth().ball.p_W - b.p_W);
        j["ball_in_body_m"] = {rel.x(), rel.y(), rel.z()};
      }
      events.Write(j);
    }

    // Agents: percepts at each camera's rate, then one step.
    for (UavRun& u : uavs) {
      const VehicleState st = world.State(u.id);
      Detections hand, gimbal, down;
      Percepts p;
      for (sim::CameraKind k : {sim::CameraKind::kHand, sim::CameraKind::kGimbal, sim::CameraKind::kDown}) {
        auto& last = u.last_frame.try_emplace(k, -1).first->second;
        if (!clock.Due(1.0 / sim::CameraConfigOf(s, k).rate, last)) continue;
        Detections d = oracle.Observe(world, u.id, k);
        if (k == sim::CameraKind::kHand) hand = std::move(d), p.hand = &hand;
        if (k == sim::CameraKind::kGimbal) gimbal = std::move(d), p.gimbal = &gimbal;
        if (k == sim::CameraKind::kDown) down = std::move(d), p.down = &down;
      }
      const std::vector<Envelope> inbox = bus.Receive(u.id, t);
      Agent::Outputs out = u.agent->Step(t, kControlDt, st, p, inbox);
      if (!st.dead) world.SetCommand(u.id, out.cmd);
      if (!st.dead)
        for (auto& [to, msg] : out.outbox) bus.Publish(u.id, to, msg, t);
      for (const TaskSwitch& sw : out.switches) {
        ++switches;
        events.Write({{"t", sw.t}, {"uav", sw.uav}, {"kind", "task_switch"}, {"from", ToString(sw.from)},
                      {"to", ToString(sw.to)}, {"reason", sw.reason}});
        u.last_task = ToString(sw.to);
      }
      for (const std::string& e : out.events)
        if (e.rfind("path_fit ", 0) == 0)
          events.Write({{"t", t}, {"uav", u.id}, {"kind", "path_fit"}, {"detail", e.substr(9)}});
        else if (e != "takeoff_done" && e != "landed")
          events.Write({{"t", t}, {"uav", u.id}, {"kind", e}});
      // Geo-fence breach: the footprint leaves the arena.
      const Vec3 p_A = X_AW.apply(st.p_W);
      const bool outside = std::abs(p_A.x()) > s.arena.size.x() / 2 - kVehicleHalf ||
                           std::abs(p_A.y()) > s.arena.size.y() / 2 - kVehicleHalf || p_A.z() > s.arena.size.z();
      if (outside && !u.breaching) {
        ++breaches;
        events.Write({{"t", t}, {"uav", u.id}, {"kind", "geofence_breach"}});
      }
      u.breaching = outside;
    }
    // Separation between airborne interceptors.
    for (size_t i = 0; i < uavs.size(); ++i)
      for (size_t j = i + 1; j < uavs.size(); ++j) {
        const VehicleState a = world.State(uavs[i].id), b = world.State(uavs[j].id);
        if (a.airborne && b.airborne) min_sep = std::min(min_sep, (a.p_W - b.p_W).norm());
      }

    // The master, off the bus, at 5 Hz.
    if (t - last_master >= kMasterDt - 1e-9) {
      last_master = t;
      const size_t before = master.log().size();
      for (auto& [to, msg] : master.Step(t, bus.Receive("master", t))) bus.Publish("master", to, msg, t);
      for (size_t i = before; i < master.log().size(); ++i) {
        const Allocation& a = master.log()[i];
        events.Write({{"t", a.t}, {"uav", a.uav}, {"kind", "allocation"}, {"task", ToString(a.task)}, {"reason", a.reason}});
      }
    }
    if (telemetry && t - last_tel >= kTelemetryDt - 1e-9) {
      last_tel = t;
      char line[256];
      const sim::GroundTruth& gt = world.Truth();
      for (const UavRun& u : uavs) {
        const VehicleState st = world.State(u.id);
        std::snprintf(line, sizeof line, "%.2f,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%s\n", t, u.id.c_str(), st.p_W.x(),
                      st.p_W.y(), st.p_W.z(), st.v_W.x(), st.v_W.y(), st.v_W.z(), st.yaw, u.last_task.c_str());
        telemetry << line;
      }
      std::snprintf(line, sizeof line, "%.2f,target,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,0,-\n", t, gt.target.p_W.x(),
                    gt.target.p_W.y(), gt.target.p_W.z(), gt.target.v_W.x(), gt.target.v_W.y(), gt.target.v_W.z());
      telemetry << line;
      std::snprintf(line, sizeof line, "%.2f,ball,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,0,-\n", t, gt.ball.p_W.x(),
                    gt.ball.p_W.y(), gt.ball.p_W.z(), gt.ball.v_W.x(), gt.ball.v_W.y(), gt.ball.v_W.z());
      telemetry << line;
    }
    if (o.progress) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      const bool tty = isatty(fileno(stderr));
      if (wall - last_progress_wall > (tty ? kProgressEvery : 30.0)) {
        last_progress_wall = wall;
        const int width = 30, filled = static_cast<int>(width * t / s.duration);
        std::string bar(static_cast<size_t>(filled), '#');
        bar.resize(width, '-');
        std::string tasks;
        for (const UavRun& u : uavs) tasks += " " + u.id + ":" + u.last_task;
        std::fprintf(stderr, tty ? "\r[%s]" : "[%s] %5.0f/%0.0f s %5.1fx ball:%s pops:%d%s   ", bar.c_str(), t, s.duration,
                     t / std::max(wall, 1e-6), captured ? "yes" : "no", popped, tasks.c_str());
        if (!tty) std::fprintf(stderr, "\n");
      }
    }
    // Done: every vehicle that flew is down again after its work.
    bool all_down = true;
    for (const UavRun& u : uavs) {
      const VehicleState st = world.State(u.id);
      all_down &= (u.took_off && u.landed && !st.airborne && u.agent->task() == TaskKind::kIdle) || st.dead;
    }
    if (o.stop_when_done && all_down && t > 10) break;
  }
  if (o.progress) std::fprintf(stderr, "\n");
  if (std::getenv("INTERCEPTOR_DEBUG_BALLOONS"))
    for (const UavRun& u : uavs)
      for (const BalloonRecord& b : u.agent->knowledge().balloons)
        std::fprintf(stderr, "%s balloon at %.2f %.2f %.2f sightings %d popped %d abandoned %d attempts %d\n", u.id.c_str(),
                     b.p_W.x(), b.p_W.y(), b.p_W.z(), b.sightings, b.popped, b.abandoned, b.attempts);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  int landed_in_zone = 0;
  bool everyone_home = true;
  for (const UavRun& u : uavs) {
    landed_in_zone += u.landed_in_zone;
    everyone_home &= u.landed_in_zone;
  }
  const int total_balloons = static_cast<int>(s.balloons.positions.size());
  summary["sim_time_s"] = world.time();
  summary["wall_time_s"] = wall;
  summary["real_time_factor"] = world.time() / std::max(wall, 1e-9);
  summary["ball"] = {{"captured", captured},
                     {"capture_time_s", captured ? nlohmann::json(capture_t) : nlohmann::json(nullptr)},
                     {"captured_by", captured ? nlohmann::json(captured_by) : nlohmann::json(nullptr)},
                     {"target_speed_at_capture_mps", captured ? s.target.SpeedAt(capture_t) : 0.0}};
  summary["balloons"] = {{"total", total_balloons}, {"popped", popped}, {"pop_times_s", pop_times}};
  summary["landed_in_zone"] = landed_in_zone;
  summary["safety"] = {{"uav_collisions", collisions}, {"geofence_breaches", breaches}, {"net_contacts", net_contacts},
                       {"crashes", crashes}, {"min_separation_m", min_sep < 1e8 ? min_sep : 0.0}};
  summary["task_switches"] = switches;
  summary["mission_complete"] = captured && popped >= total_balloons && everyone_home && collisions == 0 &&
                                crashes == 0 && net_contacts == 0 && world.time() <= s.duration + 1e-6;
  nlohmann::json allocations = nlohmann::json::array();
  for (const Allocation& a : master.log())
    allocations.push_back({{"t", a.t}, {"uav", a.uav}, {"task", ToString(a.task)}, {"reason", a.reason}});
  summary["bus"] = {{"dropped", bus.dropped()}, {"sent", bus.messages_sent()}};
  if (!o.out_dir.empty()) std::ofstream(path("summary.json")) << summary.dump(2) << "\n";
  return summary;
}

}  // namespace interceptor
