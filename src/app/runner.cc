#include "app/runner.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "app/lockstep.h"
#include "app/mission_record.h"
#include "app/report.h"
#include "comms/bus.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/file_io.h"
#include "guidance/geofence.h"
#include "mission/agent.h"
#include "oms/master.h"

namespace interceptor {

namespace {

// A line log's mark in a checkpoint (`name`_lines, and _bytes and _fnv1a where it has them).
LineLogMark ResumeMark(const std::optional<nlohmann::json>& checkpoint, const std::string& name) {
  if (!checkpoint) return {};
  LineLogMark m;
  m.lines = checkpoint->at(name + "_lines").get<long>();
  if (checkpoint->contains(name + "_bytes")) m.bytes = checkpoint->at(name + "_bytes").get<std::uint64_t>();
  if (checkpoint->contains(name + "_fnv1a")) m.digest = checkpoint->at(name + "_fnv1a").get<std::uint64_t>();
  return m;
}

constexpr int kPathSamples = 400;  // points drawn of a fitted path

nlohmann::json SnapshotJson(const AgentSnapshot& a) {
  nlohmann::json balloons = nlohmann::json::array();
  for (const BalloonRecord& b : a.balloons)
    balloons.push_back({{"p_W", {b.p_W.x(), b.p_W.y(), b.p_W.z()}}, {"popped", b.popped}, {"attempts", b.attempts}});
  return {{"task", ToString(a.task)},           {"popped", a.popped},   {"grabbed", a.grabbed},
          {"assignment_seq", a.assignment_seq}, {"balloons", balloons}, {"ball_track_points", a.ball_track_W.size()}};
}

// One mission in process: the lockstep's world, the agents and the master on the in-process bus,
// the run record. Fly() ticks it to the end and returns summary.json.
class MissionRun {
 public:
  MissionRun(const Scenario& s, const RunOptions& o);
  nlohmann::json Fly();

 private:
  struct Vehicle {
    std::string id;
    std::unique_ptr<Agent> agent;
    CameraRig rig;
    std::unique_ptr<InProcessVehicleLink> link;
  };
  static InProcessBusOptions BusOptions(const Scenario& s, const RunOptions& o);
  std::string PathOf(const char* name) const { return o_.out_dir + "/" + name; }

  // The stages of one tick, in order.
  void StepAgent(double t, Vehicle& v);
  void StepMaster(double t);
  void CheckReplay(double t) const;
  void Checkpoint(double t, bool now = false);  // now: whatever the time since the last
  bool Done(double t) const;

  nlohmann::json Summary() const;
  void Report();

  const Scenario& s_;
  const RunOptions& o_;
  // A resume replays the deterministic run up to the checkpoint without writing, checks that
  // the replayed mission state is the one saved, and carries on appending.
  std::optional<double> resume_t_;
  MissionRecord record_;
  SimLockstep lockstep_;
  InProcessBus bus_;
  Master master_;
  std::vector<Vehicle> vehicles_;
  std::optional<double> last_master_;  // [s] the master's last step
  double last_checkpoint_ = 0;
  std::optional<double> interrupted_at_;  // [s] RunOptions::interrupt stopped the run here
  double perceive_s_ = 0;
};

InProcessBusOptions MissionRun::BusOptions(const Scenario& s, const RunOptions& o) {
  InProcessBusOptions b;
  b.latency = o.bus_latency;
  b.loss = o.bus_loss;
  for (const FaultConfig& f : s.faults)
    if (f.kind == FaultKind::kCommLoss)
      b.partitions.push_back({f.at, f.until.value_or(1e18), f.uav.empty() ? "master" : f.uav});
  return b;
}

MissionRun::MissionRun(const Scenario& s, const RunOptions& o)
    : s_(s),
      o_(o),
      resume_t_(o.resume ? std::optional<double>(o.resume->at("t").get<double>()) : std::nullopt),
      record_(s, o.out_dir, ResumeMark(o.resume, "events"), ResumeMark(o.resume, "telemetry"), o.mcap),
      lockstep_(s, o.perception, "run"),
      bus_(BusOptions(s, o), s.seed),
      master_(s) {
  bus_.Register("master");
  const auto fence = std::make_shared<Geofence>(Geofence::ForArena(s.arena.size, s.arena.X_WA()));
  for (const UavConfig& u : s.uavs) {
    Vehicle v;
    v.id = u.id;
    v.agent = MakeAgent(s, u.id, o.strategy, o.adaptive_control);
    v.link = std::make_unique<InProcessVehicleLink>(o.vehicles, u.id, static_cast<std::uint8_t>(vehicles_.size() + 1),
                                                    lockstep_.world(),
                                                    [fence](const Vec3& p_W) { return fence->Contains(p_W); });
    if (o.perception == PerceptionMode::kCamera) v.rig = MakeRig(u, s, o.uav_model);
    bus_.Register(u.id);
    vehicles_.push_back(std::move(v));
  }
}

nlohmann::json MissionRun::Fly() {
  const double end = o_.stop_at > 0 ? std::min(o_.stop_at, s_.duration) : s_.duration;
  while (lockstep_.world().time() < end - 1e-9) {
    const double t = lockstep_.Advance();
    record_.OnSimEvents(lockstep_.world(), lockstep_.world().TakeEvents());
    for (Vehicle& v : vehicles_) StepAgent(t, v);
    record_.OnStep(lockstep_.world(), o_.progress);
    StepMaster(t);
    CheckReplay(t);
    const bool interrupted = o_.interrupt && o_.interrupt->load();
    Checkpoint(t, interrupted);
    if (o_.abort_at > 0 && t >= o_.abort_at - 1e-9)
      return nlohmann::json();  // a simulated crash: nothing more is written
    if (interrupted) {
      interrupted_at_ = t;
      break;
    }
    if (Done(t)) break;
  }
  record_.EndProgress(o_.progress);
  record_.Close();
  const nlohmann::json summary = Summary();
  if (!o_.out_dir.empty()) ReplaceFile(PathOf("summary.json"), summary.dump(2) + "\n");
  if (!o_.out_dir.empty() && o_.report) Report();
  return summary;
}

// The vehicle's percepts at each camera's rate, one agent step, its command and messages out.
void MissionRun::StepAgent(double t, Vehicle& v) {
  sim::World& world = lockstep_.world();
  const VehicleState st = v.link->Read(world, t);
  PerceptSet percepts;
  lockstep_.Sense(v.id, v.agent->task(), [&](const CameraSample& c) {
    if (!c.bgr) return percepts.Put(c.camera, c.oracle);
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<Detections> d = v.rig.Perceive(c.camera, *c.bgr, c.info);
    perceive_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (d && record_.WantsFrame(v.id, d->camera, d->t_capture)) record_.OnCameraFrame(*d, *c.bgr);
    if (d) percepts.Put(c.camera, std::move(*d));
  });
  const std::vector<Envelope> inbox = bus_.Receive(v.id, t);
  Agent::Outputs out = v.agent->Step(t, kControlDt, st, percepts.View(), inbox);
  if (!world.State(v.id).dead) v.link->Write(world, out.cmd, t);
  if (!st.dead)
    for (auto& [to, msg] : out.outbox) bus_.Publish(v.id, to, msg, t);
  for (const TaskSwitch& sw : out.switches) record_.OnTaskSwitch(sw.t, sw.uav, sw.from, sw.to, sw.reason);
  for (const AgentEvent& e : out.events) record_.OnAgentEvent(t, v.id, e.kind, e.detail);
}

// The master, off the bus, every kMasterDt.
void MissionRun::StepMaster(double t) {
  if (last_master_ && t - *last_master_ < kMasterDt - 1e-9) return;
  last_master_ = t;
  const size_t before = master_.log().size();
  for (auto& [to, msg] : master_.Step(t, bus_.Receive("master", t))) bus_.Publish("master", to, msg, t);
  for (size_t i = before; i < master_.log().size(); ++i) {
    const Allocation& a = master_.log()[i];
    record_.OnAllocation(a.t, a.uav, a.task, a.reason);
  }
}

// At the checkpoint's time of a resumed run: every agent's state must be the one saved.
void MissionRun::CheckReplay(double t) const {
  if (!resume_t_ || !(t > *resume_t_ - 1e-9 && t < *resume_t_ + kControlDt / 2)) return;
  for (const auto& saved : o_.resume->at("agents"))
    for (const Vehicle& v : vehicles_)
      if (saved.at("uav") == v.id && SnapshotJson(v.agent->Snapshot()) != saved.at("state"))
        throw std::runtime_error("resume: the replayed state of " + v.id + " differs from the checkpoint's (" +
                                 SnapshotJson(v.agent->Snapshot()).dump() + " vs " + saved.at("state").dump() + ")");
}

// The checkpoint: enough to restart after the process is killed (see RunOptions::resume).
void MissionRun::Checkpoint(double t, bool now) {
  if (o_.out_dir.empty() || t <= resume_t_.value_or(-1) + 1e-9) return;
  if (!now && t - last_checkpoint_ < o_.checkpoint_every - 1e-9) return;
  last_checkpoint_ = t;
  record_.Flush();
  nlohmann::json c = {
      {"t", t},
      {"events_lines", record_.event_lines()},
      {"telemetry_lines", record_.telemetry_lines()},
      {"events_bytes", *record_.events_mark().bytes},
      {"events_fnv1a", *record_.events_mark().digest},
      {"telemetry_bytes", *record_.telemetry_mark().bytes},
      {"telemetry_fnv1a", *record_.telemetry_mark().digest},
      {"scenario_yaml", ScenarioToYaml(s_)},
      {"options",
       {{"perception", ToString(o_.perception)},
        {"guidance", ToString(o_.strategy)},
        {"adaptive_control", o_.adaptive_control},
        {"uav_model", o_.uav_model},
        {"vehicles", ToString(o_.vehicles)},
        {"stop_at", o_.stop_at}}},
      {"counts",
       {{"popped", record_.popped()}, {"captured", record_.captured()}, {"task_switches", record_.task_switches()}}}};
  c["agents"] = nlohmann::json::array();
  for (const Vehicle& v : vehicles_)
    c["agents"].push_back({{"uav", v.id}, {"state", SnapshotJson(v.agent->Snapshot())}});
  ReplaceFile(PathOf("checkpoint.json"), c.dump(1) + "\n");
}

// Done: every vehicle that flew is down again after its work.
bool MissionRun::Done(double t) const {
  if (!o_.stop_when_done || t <= 10) return false;
  std::map<std::string, TaskKind> tasks;
  for (const Vehicle& v : vehicles_) tasks[v.id] = v.agent->task();
  return record_.AllDown(lockstep_.world(), tasks);
}

nlohmann::json MissionRun::Summary() const {
  std::vector<BalloonBelief> beliefs;
  for (const Vehicle& v : vehicles_)
    for (const BalloonRecord& b : v.agent->knowledge().balloons)
      beliefs.push_back({b.p_W, b.sightings, b.popped, b.abandoned});
  nlohmann::json summary =
      record_.Summary(lockstep_.world(), ToString(o_.perception), ToString(o_.strategy), std::move(beliefs));
  if (resume_t_) summary["resumed_from_s"] = *resume_t_;
  if (interrupted_at_) summary["interrupted_at_s"] = OnTheClock(*interrupted_at_);
  if (o_.perception == PerceptionMode::kCamera) {
    const long n = lockstep_.frames();
    const double per_frame_ms = n ? 1000.0 / static_cast<double>(n) : 0.0;
    summary["camera"] = {{"frames", n},
                         {"render_ms_per_frame", lockstep_.render_s() * per_frame_ms},
                         {"perception_ms_per_frame", perceive_s_ * per_frame_ms},
                         {"render_s", lockstep_.render_s()},
                         {"perception_s", perceive_s_}};
  }
  summary["bus"] = {{"dropped", bus_.dropped()}, {"sent", bus_.messages_sent()}};
  if (o_.vehicles != VehicleLinkKind::kNative) {
    summary["vehicle_link"] = {{"kind", ToString(o_.vehicles)}};
    for (const Vehicle& v : vehicles_) summary["vehicle_link"][v.id] = v.link->Stats(lockstep_.world().time());
  }
  return summary;
}

// plots/*.png and report.html, with each grabber's fitted figure-eight.
void MissionRun::Report() {
  record_.Flush();
  std::vector<FittedPath> fits;
  for (const Vehicle& v : vehicles_) {
    const Knowledge& k = v.agent->knowledge();
    if (!k.path) continue;
    FittedPath f;
    f.uav = v.id;
    f.rms = k.fit.rms;
    f.measured_W = k.ball_track_W;
    for (int i = 0; i <= kPathSamples; ++i) f.points_W.push_back(k.path->Position(k.path->length() * i / kPathSamples));
    fits.push_back(std::move(f));
  }
  WriteRunReport(o_.out_dir, s_, {std::move(fits), record_.stills()});
}

}  // namespace

void CheckDurationLeavesWork(const Scenario& s, const std::string& who) {
  const double reserve = MissionConfig().land_reserve;
  if (s.duration > reserve) return;
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "%s: a duration of %g s leaves no time to work: everyone lands %g s before the end; give more than "
                "%g s (--stop-at ends a mission early)",
                who.c_str(), s.duration, reserve, reserve);
  throw InputError(buf);
}

RecordedRun LoadRecordedRun(const std::string& dir) {
  const std::string file = dir + "/checkpoint.json";
  std::ifstream in(file);
  if (!in) throw InputError(file + ": no checkpoint in this run folder");
  RecordedRun r;
  try {
    r.checkpoint = nlohmann::json::parse(in);
    const nlohmann::json& c = r.checkpoint;
    r.scenario = LoadScenarioFromString(c.at("scenario_yaml").get<std::string>(), file);
    const nlohmann::json& o = c.at("options");
    r.options.perception = ParsePerceptionMode(o.at("perception").get<std::string>(), file);
    if (!ParseGrabStrategy(o.at("guidance").get<std::string>(), r.options.strategy))
      throw InputError(file + ": guidance must be pursuit or standoff");
    r.options.adaptive_control = o.at("adaptive_control").get<bool>();
    r.options.uav_model = o.at("uav_model").get<std::string>();
    r.options.vehicles = ParseInProcessVehicleLinkKind(o.value("vehicles", "native"), file);
    r.options.stop_at = o.value("stop_at", -1.0);
    for (const char* key : {"t", "events_lines", "telemetry_lines", "agents"}) c.at(key);  // all there, or refused
    for (const auto& agent : c.at("agents"))
      for (const char* key : {"uav", "state"}) agent.at(key);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not a checkpoint: " + e.what());
  }
  return r;
}

nlohmann::json RunMission(const Scenario& s, const RunOptions& o) {
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  return MissionRun(s, o).Fly();
}

}  // namespace interceptor
