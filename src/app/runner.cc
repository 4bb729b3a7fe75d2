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

#include "app/report.h"
#include "comms/bus.h"
#include "core/clock.h"
#include "core/error.h"
#include "mission/agent.h"
#include "oms/master.h"
#include <opencv2/imgproc.hpp>

#include "perception/pipeline.h"
#include "sim/oracle.h"
#include "sim/renderer.h"
#include "sim/world.h"

namespace interceptor {

namespace {

constexpr double kControlDt = 0.02;   // [s] 50 Hz agents
constexpr double kMasterDt = 0.2;     // [s]
constexpr double kTelemetryDt = 0.1;  // [s] 10 Hz
constexpr double kVehicleHalf = 0.6;  // [m] breach: the vehicle's footprint leaves the arena
constexpr double kProgressEvery = 0.25;  // [s] wall time between progress-bar redraws
constexpr int kPathSamples = 400;     // points drawn of a fitted path
constexpr double kSurveyRate = 10;    // [Hz] the hand camera's rate outside an engagement (camera mode)

// The cameras a task looks through, and how often (camera mode renders nothing else): the hand
// camera at its full rate while tracking or grabbing, at the survey rate while exploring, in
// standby and popping; the downward camera to land. The oracle reports every camera.
double CameraRate(TaskKind task, sim::CameraKind k, const Scenario& s) {
  switch (k) {
    case sim::CameraKind::kHand:
      if (task == TaskKind::kTrack || task == TaskKind::kGrab) return s.cameras.hand.rate;
      if (task == TaskKind::kExploreGrab || task == TaskKind::kExplorePop || task == TaskKind::kPop ||
          task == TaskKind::kGrabStandby)
        return std::min(kSurveyRate, s.cameras.hand.rate);
      return 0;
    case sim::CameraKind::kDown:
      return task == TaskKind::kLand ? s.cameras.down.rate : 0;
    case sim::CameraKind::kGimbal:
      return 0;
  }
  return 0;
}

// One UAV's camera pipelines (camera mode).
struct CameraRig {
  std::map<sim::CameraKind, std::unique_ptr<perception::CameraPipeline>> pipelines;
};

std::unique_ptr<perception::UavDetector> MakeUavDetector(const RunOptions& o) {
  if (o.uav_model.empty()) return std::make_unique<perception::ClassicalUavDetector>();
  perception::DnnUavOptions d;
  d.model = o.uav_model;
  return std::make_unique<perception::DnnUavDetector>(d);
}

CameraRig MakeRig(const UavConfig& u, const Scenario& s, const RunOptions& o) {
  CameraRig rig;
  const perception::ColorModel& ball = perception::DefaultBallColorModel();
  const perception::ColorModel& balloon = perception::DefaultBalloonColorModel();
  perception::PipelineOptions hand;
  hand.ball = u.role == UavRole::kGrabber;  // the popper never needs the ball
  hand.ball_options.ball_diameter = s.target.ball.diameter;
  hand.ball_options.tether = s.target.ball.tether;
  hand.balloon_options.diameter = s.balloons.diameter;
  rig.pipelines[sim::CameraKind::kHand] =
      std::make_unique<perception::CameraPipeline>(hand, ball, balloon, MakeUavDetector(o));
  perception::PipelineOptions down;
  down.uavs = down.ball = down.balloons = false;
  down.landing_pad = true;
  rig.pipelines[sim::CameraKind::kDown] = std::make_unique<perception::CameraPipeline>(down, ball, balloon, nullptr);
  return rig;
}

struct UavRun {
  std::string id;
  std::unique_ptr<Agent> agent;
  CameraRig rig;
  std::map<sim::CameraKind, std::int64_t> last_frame;
  bool took_off = false, landed = false, landed_in_zone = false;
  bool breaching = false;
  std::string last_task = "idle";
};


// A line-per-record file of the run folder. On a resume it keeps the lines the checkpoint
// counted (a killed process may have written more, or half a line) and appends after them;
// while the runner replays up to the checkpoint, lines are counted, not written.
class LineLog {
 public:
  void Open(const std::string& path, long keep_lines) {
    if (path.empty()) return;
    if (keep_lines >= 0) {
      std::ifstream in(path);
      std::string kept, line;
      for (long n = 0; n < keep_lines && std::getline(in, line); ++n) kept += line + "\n";
      in.close();
      std::ofstream(path, std::ios::trunc) << kept;
      file_.open(path, std::ios::app);
      suppress_ = keep_lines;
    } else {
      file_.open(path, std::ios::trunc);
    }
  }
  void Write(const std::string& line) {
    ++lines_;
    if (!file_) return;
    if (lines_ <= suppress_) return;  // already on disk from before the restart
    file_ << line;
  }
  void Write(const nlohmann::json& j) { Write(j.dump() + "\n"); }
  void Flush() {
    if (file_) file_.flush();
  }
  long lines() const { return lines_; }
  bool open() const { return static_cast<bool>(file_); }

 private:
  std::ofstream file_;
  long lines_ = 0;
  long suppress_ = 0;
};

nlohmann::json SnapshotJson(const AgentSnapshot& a) {
  nlohmann::json balloons = nlohmann::json::array();
  for (const BalloonRecord& b : a.balloons)
    balloons.push_back({{"p_W", {b.p_W.x(), b.p_W.y(), b.p_W.z()}}, {"popped", b.popped}, {"attempts", b.attempts}});
  return {{"task", ToString(a.task)}, {"popped", a.popped}, {"grabbed", a.grabbed}, {"assignment_seq", a.assignment_seq},
          {"balloons", balloons}, {"ball_track_points", a.ball_track_W.size()}};
}

}  // namespace

nlohmann::json RunMission(const Scenario& s, const RunOptions& o) {
  if (o.perception != "oracle" && o.perception != "camera")
    throw InputError("run: --perception must be camera or oracle");
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  const auto path = [&](const char* name) { return o.out_dir.empty() ? std::string() : o.out_dir + "/" + name; };
  // A resume replays the deterministic run up to the checkpoint without writing, checks that
  // the replayed mission state is the one saved, and carries on appending.
  const bool resuming = o.resume.has_value();
  const double resume_t = resuming ? (*o.resume)["t"].get<double>() : -1;
  LineLog events, telemetry;
  events.Open(path("events.jsonl"), resuming ? (*o.resume)["events_lines"].get<long>() : -1);
  telemetry.Open(path("telemetry.csv"), resuming ? (*o.resume)["telemetry_lines"].get<long>() : -1);
  telemetry.Write(std::string("t,id,x,y,z,vx,vy,vz,yaw,task\n"));
  double last_checkpoint = 0;

  sim::World world(s);
  sim::OraclePerception oracle({}, s.seed);
  const bool camera = o.perception == "camera";
  std::unique_ptr<sim::Renderer> renderer;
  if (camera) {
    std::string error;
    renderer = sim::Renderer::Create(world, sim::GlBackend::kAuto, &error);
    if (!renderer) throw std::runtime_error("run --perception camera: no headless OpenGL: " + error);
  }
  sim::RenderedFrame frame;
  cv::Mat bgr;
  double render_ms = 0, perceive_ms = 0;
  long frames_rendered = 0;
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
    if (camera) r.rig = MakeRig(u, s, o);
    bus.Register(u.id);
    uavs.push_back(std::move(r));
  }

  nlohmann::json summary;
  summary["scenario"] = s.name;
  summary["seed"] = s.seed;
  summary["perception"] = o.perception;
  summary["guidance"] = ToString(o.strategy);
  if (resuming) summary["resumed_from_s"] = resume_t;
  int collisions = 0, net_contacts = 0, crashes = 0, breaches = 0, switches = 0, popped = 0;
  bool captured = false, dropped_after_grab = false;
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
      // A ball that bounces out of the basket onto the ground was not caught after all.
      // (The ground under a landed basket touches the ball through it: that is no drop.)
      if (e.kind == "ball_dropped" && captured && !world.Truth().ball_in_basket) captured = false, dropped_after_grab = true;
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
        const double rate = camera ? CameraRate(u.agent->task(), k, s) : sim::CameraConfigOf(s, k).rate;
        if (rate <= 0 || !clock.Due(1.0 / rate, last)) continue;
        Detections d;
        if (camera) {
          const auto t0 = std::chrono::steady_clock::now();
          renderer->Render(u.id, k, frame);
          const cv::Mat rgb(frame.image.height, frame.image.width, CV_8UC3, frame.image.rgb.data());
          cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
          const auto t1 = std::chrono::steady_clock::now();
          perception::FrameInfo info{u.id, sim::ToString(k), frame.t_capture, frame.K, frame.X_WC};
          d = u.rig.pipelines.at(k)->Process(bgr, info);
          render_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
          perceive_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
          ++frames_rendered;
        } else {
          d = oracle.Observe(world, u.id, k);
        }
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
    if (telemetry.open() && t - last_tel >= kTelemetryDt - 1e-9) {
      last_tel = t;
      char line[256];
      const sim::GroundTruth& gt = world.Truth();
      for (const UavRun& u : uavs) {
        const VehicleState st = world.State(u.id);
        std::snprintf(line, sizeof line, "%.2f,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%s\n", t, u.id.c_str(), st.p_W.x(),
                      st.p_W.y(), st.p_W.z(), st.v_W.x(), st.v_W.y(), st.v_W.z(), st.yaw, u.last_task.c_str());
        telemetry.Write(std::string(line));
      }
      std::snprintf(line, sizeof line, "%.2f,target,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,0,-\n", t, gt.target.p_W.x(),
                    gt.target.p_W.y(), gt.target.p_W.z(), gt.target.v_W.x(), gt.target.v_W.y(), gt.target.v_W.z());
      telemetry.Write(std::string(line));
      std::snprintf(line, sizeof line, "%.2f,ball,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,0,-\n", t, gt.ball.p_W.x(),
                    gt.ball.p_W.y(), gt.ball.p_W.z(), gt.ball.v_W.x(), gt.ball.v_W.y(), gt.ball.v_W.z());
      telemetry.Write(std::string(line));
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
        std::fprintf(stderr, tty ? "\r[%s] %5.0f/%0.0f s %5.1fx ball:%s pops:%d%s   " : "[%s] %5.0f/%0.0f s %5.1fx ball:%s pops:%d%s", bar.c_str(), t, s.duration,
                     t / std::max(wall, 1e-6), captured ? "yes" : "no", popped, tasks.c_str());
        if (!tty) std::fprintf(stderr, "\n");
      }
    }
    // The checkpoint: enough to restart after the process is killed (see RunOptions::resume).
    if (resuming && t > resume_t - 1e-9 && t < resume_t + kControlDt / 2) {
      for (const auto& saved : (*o.resume)["agents"])
        for (const UavRun& u : uavs)
          if (saved["uav"] == u.id && SnapshotJson(u.agent->Snapshot()) != saved["state"])
            throw std::runtime_error("resume: the replayed state of " + u.id + " differs from the checkpoint's (" +
                                     SnapshotJson(u.agent->Snapshot()).dump() + " vs " + saved["state"].dump() + ")");
    }
    if (!o.out_dir.empty() && t - last_checkpoint >= o.checkpoint_every - 1e-9 && t > resume_t + 1e-9) {
      last_checkpoint = t;
      events.Flush();
      telemetry.Flush();
      nlohmann::json c = {{"t", t},
                          {"events_lines", events.lines()},
                          {"telemetry_lines", telemetry.lines()},
                          {"scenario_yaml", ScenarioToYaml(s)},
                          {"options", {{"perception", o.perception}, {"guidance", ToString(o.strategy)},
                                       {"adaptive_control", o.adaptive_control}, {"uav_model", o.uav_model}}},
                          {"counts", {{"popped", popped}, {"captured", captured}, {"task_switches", switches}}}};
      c["agents"] = nlohmann::json::array();
      for (const UavRun& u : uavs) c["agents"].push_back({{"uav", u.id}, {"state", SnapshotJson(u.agent->Snapshot())}});
      const std::string tmp = path("checkpoint.json.tmp");
      std::ofstream(tmp) << c.dump(1) << "\n";
      std::filesystem::rename(tmp, path("checkpoint.json"));
    }
    if (o.abort_at > 0 && t >= o.abort_at - 1e-9) return nlohmann::json();  // a simulated crash: nothing more is written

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
  if (camera)
    summary["camera"] = {{"frames", frames_rendered},
                         {"render_ms_per_frame", frames_rendered ? render_ms / static_cast<double>(frames_rendered) : 0.0},
                         {"perception_ms_per_frame", frames_rendered ? perceive_ms / static_cast<double>(frames_rendered) : 0.0},
                         {"render_s", render_ms / 1000},
                         {"perception_s", perceive_ms / 1000}};
  summary["ball"] = {{"captured", captured},
                     {"capture_time_s", captured ? nlohmann::json(capture_t) : nlohmann::json(nullptr)},
                     {"captured_by", captured ? nlohmann::json(captured_by) : nlohmann::json(nullptr)},
                     {"target_speed_at_capture_mps", captured ? s.target.SpeedAt(capture_t) : 0.0},
                     {"dropped_after_grab", dropped_after_grab}};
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
  if (!o.out_dir.empty() && o.report) {
    events.Flush();
    telemetry.Flush();
    std::vector<FittedPath> fits;
    for (const UavRun& u : uavs) {
      const Knowledge& k = u.agent->knowledge();
      if (!k.path) continue;
      FittedPath f;
      f.uav = u.id;
      f.rms = k.fit.rms;
      f.measured_W = k.ball_track_W;
      for (int i = 0; i <= kPathSamples; ++i) f.points_W.push_back(k.path->Position(k.path->length() * i / kPathSamples));
      fits.push_back(std::move(f));
    }
    WriteRunReport(o.out_dir, s, fits);
  }
  return summary;
}

}  // namespace interceptor
