#include "app/runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <unistd.h>

#include "app/camera_rig.h"
#include "app/mission_record.h"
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

constexpr int kPathSamples = 400;     // points drawn of a fitted path

struct UavRun {
  std::string id;
  std::unique_ptr<Agent> agent;
  CameraRig rig;
  std::map<sim::CameraKind, std::int64_t> last_frame;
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
  MissionRecord record(s, o.out_dir, resuming ? (*o.resume)["events_lines"].get<long>() : -1,
                       resuming ? (*o.resume)["telemetry_lines"].get<long>() : -1);
  double last_checkpoint = 0;

  sim::World world(s);
  sim::OraclePerception oracle({}, s.seed);
  const bool camera = o.perception == "camera";
  const std::unique_ptr<sim::Renderer> renderer = MakeRendererIf(camera, world, "run");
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
    if (camera) r.rig = MakeRig(u, s, o.uav_model);
    bus.Register(u.id);
    uavs.push_back(std::move(r));
  }

  double last_master = -1e9;
  SimClock clock;

  while (world.time() < s.duration - 1e-9) {
    world.Advance(kControlDt);
    const double t = world.time();
    clock.Reset(SecondsToMicros(t));

    record.OnSimEvents(world, world.TakeEvents());

    // Agents: percepts at each camera's rate, then one step.
    for (UavRun& u : uavs) {
      const VehicleState st = world.State(u.id);
      Detections hand, gimbal, down;
      Percepts p;
      for (sim::CameraKind k : {sim::CameraKind::kHand, sim::CameraKind::kGimbal, sim::CameraKind::kDown}) {
        auto& last = u.last_frame.try_emplace(k, -1).first->second;
        const CameraSchedule cs = camera ? CameraFor(u.agent->task(), k, s) : CameraSchedule{sim::CameraConfigOf(s, k).rate, 1};
        const double rate = cs.rate;
        if (rate <= 0 || !clock.Due(1.0 / rate, last)) continue;
        Detections d;
        if (camera) {
          const auto t0 = std::chrono::steady_clock::now();
          renderer->Render(u.id, k, frame, cs.binning);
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
        switch (k) {
          case sim::CameraKind::kHand: hand = std::move(d), p.hand = &hand; break;
          case sim::CameraKind::kGimbal: gimbal = std::move(d), p.gimbal = &gimbal; break;
          case sim::CameraKind::kDown: down = std::move(d), p.down = &down; break;
        }
      }
      const std::vector<Envelope> inbox = bus.Receive(u.id, t);
      Agent::Outputs out = u.agent->Step(t, kControlDt, st, p, inbox);
      if (!st.dead) world.SetCommand(u.id, out.cmd);
      if (!st.dead)
        for (auto& [to, msg] : out.outbox) bus.Publish(u.id, to, msg, t);
      for (const TaskSwitch& sw : out.switches) record.OnTaskSwitch(sw.t, sw.uav, sw.from, sw.to, sw.reason);
      for (const AgentEvent& e : out.events) record.OnAgentEvent(t, u.id, e.kind, e.detail);
    }
    record.OnStep(world, o.progress);

    // The master, off the bus, at 5 Hz.
    if (t - last_master >= kMasterDt - 1e-9) {
      last_master = t;
      const size_t before = master.log().size();
      for (auto& [to, msg] : master.Step(t, bus.Receive("master", t))) bus.Publish("master", to, msg, t);
      for (size_t i = before; i < master.log().size(); ++i) {
        const Allocation& a = master.log()[i];
        record.OnAllocation(a.t, a.uav, a.task, a.reason);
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
      record.Flush();
      nlohmann::json c = {{"t", t},
                          {"events_lines", record.event_lines()},
                          {"telemetry_lines", record.telemetry_lines()},
                          {"scenario_yaml", ScenarioToYaml(s)},
                          {"options", {{"perception", o.perception}, {"guidance", ToString(o.strategy)},
                                       {"adaptive_control", o.adaptive_control}, {"uav_model", o.uav_model}}},
                          {"counts", {{"popped", record.popped()}, {"captured", record.captured()}, {"task_switches", record.task_switches()}}}};
      c["agents"] = nlohmann::json::array();
      for (const UavRun& u : uavs) c["agents"].push_back({{"uav", u.id}, {"state", SnapshotJson(u.agent->Snapshot())}});
      const std::string tmp = path("checkpoint.json.tmp");
      std::ofstream(tmp) << c.dump(1) << "\n";
      std::filesystem::rename(tmp, path("checkpoint.json"));
    }
    if (o.abort_at > 0 && t >= o.abort_at - 1e-9) return nlohmann::json();  // a simulated crash: nothing more is written

    // Done: every vehicle that flew is down again after its work.
    std::map<std::string, TaskKind> tasks;
    for (const UavRun& u : uavs) tasks[u.id] = u.agent->task();
    if (o.stop_when_done && t > 10 && record.AllDown(world, tasks)) break;
  }
  record.EndProgress(o.progress);
  nlohmann::json summary = record.Summary(world, o.perception, ToString(o.strategy));
  if (resuming) summary["resumed_from_s"] = resume_t;
  if (camera)
    summary["camera"] = {{"frames", frames_rendered},
                         {"render_ms_per_frame", frames_rendered ? render_ms / static_cast<double>(frames_rendered) : 0.0},
                         {"perception_ms_per_frame", frames_rendered ? perceive_ms / static_cast<double>(frames_rendered) : 0.0},
                         {"render_s", render_ms / 1000},
                         {"perception_s", perceive_ms / 1000}};
  summary["bus"] = {{"dropped", bus.dropped()}, {"sent", bus.messages_sent()}};
  if (!o.out_dir.empty()) std::ofstream(path("summary.json")) << summary.dump(2) << "\n";
  if (!o.out_dir.empty() && o.report) {
    record.Flush();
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
