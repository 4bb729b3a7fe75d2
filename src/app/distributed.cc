#include "app/distributed.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "app/camera_rig.h"
#include "app/mission_record.h"
#include "app/report.h"
#include "comms/dds_bus.h"
#include "comms/sim_link.h"
#include "core/clock.h"
#include "core/error.h"
#include "mission/agent.h"
#include "oms/master.h"
#include "sim/oracle.h"
#include "sim/renderer.h"
#include "sim/world.h"

namespace interceptor {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kHelloEvery = 0.2;  // [s] wall: an agent says hello until the simulator starts
constexpr double kPoll = 0.05;       // [s] wall

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double EpochSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::shared_ptr<DdsDomain> Join(const DdsOptions& o, const std::string& node) {
  if (!o.config.empty()) {
    if (!std::filesystem::exists(o.config)) throw InputError(o.config + ": no such DDS configuration");
    const std::string uri = "file://" + std::filesystem::absolute(o.config).string();
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  }
  return std::make_shared<DdsDomain>(o.domain, node);
}

void PrintJsonLine(const nlohmann::json& j) { std::cout << j.dump() << std::endl; }

nlohmann::json TrafficJson(const std::map<std::string, std::map<std::string, TrafficCount>>& received, double sim_s,
                           double wall_s) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [node, topics] : received) {
    long messages = 0, bytes = 0;
    nlohmann::json per_topic = nlohmann::json::object();
    for (const auto& [topic, c] : topics) {
      messages += c.messages;
      bytes += c.bytes;
      per_topic[topic] = {{"messages", c.messages}, {"bytes", c.bytes}, {"rate_hz", static_cast<double>(c.messages) / std::max(sim_s, 1e-9)}};
    }
    out[node] = {{"messages", messages},
                 {"bytes", bytes},
                 {"rate_hz", static_cast<double>(messages) / std::max(sim_s, 1e-9)},
                 {"bytes_per_s", static_cast<double>(bytes) / std::max(sim_s, 1e-9)},
                 {"bytes_per_wall_s", static_cast<double>(bytes) / std::max(wall_s, 1e-9)},
                 {"topics", per_topic}};
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------- the simulator

nlohmann::json ServeSim(const Scenario& s, const ServeOptions& o) {
  if (o.perception != "oracle" && o.perception != "camera") throw InputError("sim --serve: --perception must be camera or oracle");
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  sim::World world(s);
  sim::OraclePerception oracle({}, s.seed);
  const bool camera = o.perception == "camera";
  const std::unique_ptr<sim::Renderer> renderer = MakeRendererIf(camera, world, "sim --serve");
  std::vector<std::string> ids;
  for (const UavConfig& u : s.uavs) ids.push_back(u.id);
  auto domain = Join(o.dds, "sim");
  SimServerLink link(domain, ids);
  DdsBus bus({domain, /*monitor=*/true});
  MissionRecord record(s, o.out_dir);

  // Everyone in: a hello from every agent (the master is not waited for: the agents fly their
  // roles without it).
  std::set<std::string> waiting(ids.begin(), ids.end());
  const auto t_wait = Clock::now();
  while (!waiting.empty() && Since(t_wait) < o.wait_s)
    for (const SetpointMsg& sp : link.TakeSetpoints(kPoll))
      if (sp.step == 0) waiting.erase(sp.uav);
  if (!waiting.empty()) {
    std::string missing;
    for (const std::string& id : waiting) missing += " " + id;
    throw std::runtime_error("sim --serve: no agent came for" + missing + " in " + std::to_string(o.wait_s) +
                             " s (start `interceptor agent --uav ID` for each, on the same domain)");
  }
  const bool master_seen = bus.AlivePeers().count("master") > 0;

  std::set<std::string> alive(ids.begin(), ids.end());
  std::map<std::string, TaskKind> tasks, reported;
  std::map<std::string, std::map<sim::CameraKind, std::int64_t>> last_frame;
  nlohmann::json losses = nlohmann::json::array();
  SimClock clock;
  sim::RenderedFrame frame;
  cv::Mat bgr;
  std::uint64_t step = 0;
  long feeds = 0, images = 0;
  double render_ms = 0;
  const auto wall0 = Clock::now();
  const auto lose = [&](const std::string& id, const std::string& why) {
    if (!alive.erase(id)) return;
    // The vehicle's own fail-safe without its companion computer: it lands and takes nothing more.
    world.KillVehicle(id);
    const nlohmann::json e = {{"t", OnTheClock(world.time())}, {"uav", id}, {"kind", "agent_lost"}, {"why", why},
                              {"wall_epoch_s", EpochSeconds()}};
    record.Write(e);
    losses.push_back(e);
  };

  while (world.time() < s.duration - 1e-9) {
    world.Advance(kControlDt);
    const double t = world.time();
    ++step;
    clock.Reset(SecondsToMicros(t));
    record.OnSimEvents(world, world.TakeEvents());
    link.PublishClock({step, t, false});

    // Each live agent's feed: its state and this step's percepts or frames.
    for (const std::string& id : ids) {
      if (!alive.count(id)) continue;
      VehicleFeedMsg f;
      f.uav = id;
      f.step = step;
      f.t = t;
      f.state = world.State(id);
      for (sim::CameraKind k : {sim::CameraKind::kHand, sim::CameraKind::kGimbal, sim::CameraKind::kDown}) {
        auto& last = last_frame[id].try_emplace(k, -1).first->second;
        const CameraSchedule cs = camera ? CameraFor(tasks[id], k, s) : CameraSchedule{sim::CameraConfigOf(s, k).rate, 1};
        const double rate = cs.rate;
        if (rate <= 0 || !clock.Due(1.0 / rate, last)) continue;
        if (!camera) {
          f.percepts.push_back(oracle.Observe(world, id, k));
          continue;
        }
        const auto r0 = Clock::now();
        renderer->Render(id, k, frame, cs.binning);
        const cv::Mat rgb(frame.image.height, frame.image.width, CV_8UC3, frame.image.rgb.data());
        cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
        render_ms += Since(r0) * 1000;
        ImageMsg im;
        im.uav = id;
        im.camera = sim::ToString(k);
        im.step = step;
        im.t_capture = frame.t_capture;
        im.K = frame.K;
        im.X_WC = frame.X_WC;
        im.bgr.assign(bgr.data, bgr.data + bgr.total() * bgr.elemSize());
        link.PublishImage(im);
        ++f.images, ++images;
      }
      link.PublishFeed(f);
      ++feeds;
    }
    // Lockstep: wait for every live agent's setpoint for this step.
    std::set<std::string> pending = alive;
    const auto t_step = Clock::now();
    while (!pending.empty()) {
      for (const SetpointMsg& sp : link.TakeSetpoints(kPoll)) {
        if (sp.step != step || !pending.count(sp.uav)) continue;
        pending.erase(sp.uav);
        tasks[sp.uav] = sp.task;
        if (!world.State(sp.uav).dead) world.SetCommand(sp.uav, sp.cmd);
      }
      for (const std::string& id : link.TakeLostAgents()) {
        pending.erase(id);
        lose(id, "liveliness lost");
      }
      if (!pending.empty() && Since(t_step) > o.step_timeout_s)
        for (const std::string& id : std::set<std::string>(pending)) pending.erase(id), lose(id, "no setpoint in time");
    }
    // What the agents and the master said, for the record.
    for (const Envelope& e : bus.Receive("sim", t)) {
      if (const auto* st = std::get_if<TaskStatusMsg>(&e.msg)) {
        if (st->event == MissionEvent::kTaskStarted) {
          record.OnTaskSwitch(st->stamp, st->uav, reported[st->uav], st->task, st->detail);
          reported[st->uav] = st->task;
        } else {
          record.OnAgentEvent(st->stamp, st->uav, st->event);
        }
      } else if (const auto* a = std::get_if<TaskAssignmentMsg>(&e.msg)) {
        record.OnAllocation(a->stamp, a->uav, a->task, a->reason);
      }
    }
    for (const std::string& node : bus.TakeLostPeers())
      if (node == "master") record.Write({{"t", OnTheClock(t)}, {"uav", "master"}, {"kind", "master_lost"}, {"wall_epoch_s", EpochSeconds()}});
    record.OnStep(world, o.progress);
    if (o.speed > 0) std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(t / o.speed));
    if (static_cast<int>(step) % 50 == 0) record.Flush();  // a test (or a person) can follow the run
    if (t > 10 && record.AllDown(world, tasks)) break;
  }
  record.EndProgress(o.progress);
  for (int i = 0; i < 3; ++i) {  // the end, said until it is heard
    link.PublishClock({step + 1, world.time(), true});
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  bus.Receive("sim", world.time());
  const double wall = Since(wall0);
  nlohmann::json summary = record.Summary(world, o.perception, "distributed");
  summary["distributed"] = {{"agents", ids},
                            {"master_present_at_start", master_seen},
                            {"realtime", o.speed == 1.0},
                            {"speed", o.speed},
                            {"steps", step},
                            {"feeds", feeds},
                            {"images", images},
                            {"agents_lost", losses},
                            {"traffic", TrafficJson(bus.received(), world.time(), wall)}};
  if (camera) summary["camera"] = {{"frames", images}, {"render_ms_per_frame", images ? render_ms / static_cast<double>(images) : 0.0}};
  if (!o.out_dir.empty()) {
    record.Flush();
    std::ofstream(o.out_dir + "/summary.json") << summary.dump(2) << "\n";
    WriteRunReport(o.out_dir, s, {});
  }
  return summary;
}

// ---------------------------------------------------------------- an agent

void RunAgentProcess(const Scenario& s, const AgentProcessOptions& o) {
  if (o.perception != "oracle" && o.perception != "camera") throw InputError("agent: --perception must be camera or oracle");
  const UavConfig* me = nullptr;
  std::map<UavRole, int> per_role;
  MissionConfig cfg;
  for (const UavConfig& u : s.uavs) {
    const int index = per_role[u.role]++;
    if (u.id == o.uav) me = &u, cfg = MakeMissionConfig(s, u, index, o.strategy);
  }
  if (!me) throw InputError("agent: --uav " + o.uav + " is not in the scenario");
  cfg.adaptive_control = o.adaptive_control;
  const Geofence fence = Geofence::ForArena(s.arena.size, s.arena.X_WA());
  INTERCEPTOR_CHECK(fence.ok(), "the arena hull failed");
  Agent agent(cfg, fence);
  CameraRig rig;
  if (o.perception == "camera") rig = MakeRig(*me, s, o.uav_model);

  auto domain = Join(o.dds, o.uav);
  DdsBus bus({domain, false});
  AgentLink link(domain, o.uav);
  SetpointMsg hello;
  hello.uav = o.uav;
  std::optional<VehicleFeedMsg> feed;
  const auto t_hello = Clock::now();
  while (!(feed = link.WaitFeed(kHelloEvery))) {
    link.PublishSetpoint(hello);
    if (auto c = link.LatestClock(); c && c->done) return;
    if (Since(t_hello) > 10 * o.sim_timeout_s) throw std::runtime_error("agent: no simulator came");
  }
  std::uint64_t last_step = 0;
  auto last_feed = Clock::now();
  for (;;) {
    if (feed && feed->step > last_step) {
      last_step = feed->step;
      last_feed = Clock::now();
      const double t = feed->t;
      Detections hand, gimbal, down;
      Percepts p;
      std::vector<Detections> percepts = std::move(feed->percepts);
      if (feed->images > 0)
        for (const ImageMsg& im : link.TakeImages(feed->step, feed->images, o.sim_timeout_s)) {
          sim::CameraKind k = sim::CameraKind::kHand;
          if (im.camera == "down") k = sim::CameraKind::kDown;
          if (im.camera == "gimbal") k = sim::CameraKind::kGimbal;
          auto it = rig.pipelines.find(k);
          if (it == rig.pipelines.end()) continue;
          const cv::Mat img(im.K.height, im.K.width, CV_8UC3, const_cast<std::uint8_t*>(im.bgr.data()));
          percepts.push_back(it->second->Process(img, {o.uav, im.camera, im.t_capture, im.K, im.X_WC}));
        }
      for (Detections& d : percepts) {
        if (d.camera == "hand") hand = std::move(d), p.hand = &hand;
        else if (d.camera == "gimbal") gimbal = std::move(d), p.gimbal = &gimbal;
        else if (d.camera == "down") down = std::move(d), p.down = &down;
      }
      Agent::Outputs out = agent.Step(t, kControlDt, feed->state, p, bus.Receive(o.uav, t));
      if (!feed->state.dead)
        for (auto& [to, msg] : out.outbox) bus.Publish(o.uav, to, msg, t);
      SetpointMsg sp;
      sp.uav = o.uav;
      sp.step = feed->step;
      sp.cmd = out.cmd;
      sp.task = agent.task();
      link.PublishSetpoint(sp);
      for (const TaskSwitch& sw : out.switches)
        PrintJsonLine({{"t", OnTheClock(sw.t)}, {"uav", sw.uav}, {"kind", "task_switch"}, {"from", ToString(sw.from)},
                       {"to", ToString(sw.to)}, {"reason", sw.reason}});
    }
    if (auto c = link.LatestClock(); c && c->done) return;
    if (Since(last_feed) > o.sim_timeout_s) throw std::runtime_error("agent: the simulator is gone (no feed)");
    feed = link.WaitFeed(kPoll * 20);
  }
}

// ---------------------------------------------------------------- the master

void RunMasterProcess(const Scenario& s, const MasterProcessOptions& o) {
  auto domain = Join(o.dds, "master");
  DdsBus bus({domain, false});
  ClockLink clock(domain);
  Master master(s);
  bus.Publish("master", "", HeartbeatMsg{"master", 0}, 0);  // present (liveliness) before the first step
  double last_step = -1e9;
  auto last_clock = Clock::now();
  bool started = false;
  size_t logged = 0;
  for (;;) {
    const std::optional<SimClockMsg> c = clock.WaitClock(0.5);
    if (!c) {
      if (Since(last_clock) > o.sim_timeout_s)
        throw std::runtime_error(started ? "master: the simulator is gone (no clock)" : "master: no simulator came");
      continue;
    }
    last_clock = Clock::now();
    started = true;
    if (c->done) return;
    if (c->t - last_step < kMasterDt - 1e-9) continue;
    last_step = c->t;
    for (auto& [to, msg] : master.Step(c->t, bus.Receive("master", c->t))) bus.Publish("master", to, msg, c->t);
    for (; logged < master.log().size(); ++logged) {
      const Allocation& a = master.log()[logged];
      PrintJsonLine({{"t", OnTheClock(a.t)}, {"uav", a.uav}, {"kind", "allocation"}, {"task", ToString(a.task)}, {"reason", a.reason}});
    }
  }
}

}  // namespace interceptor
