#include "app/distributed.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include "app/lockstep.h"
#include "app/mission_record.h"
#include "app/report.h"
#include "comms/dds_bus.h"
#include "comms/sim_link.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/file_io.h"
#include "guidance/geofence.h"
#include "mission/agent.h"
#include "oms/master.h"
#include "core/stats.h"
#include "app/camera_sources.h"
#include "devices/manipulator_controller.h"
#include "devices/manipulator_link.h"
#include "devices/video_source.h"
#include "sim/camera_stream.h"

namespace interceptor {

std::shared_ptr<DdsDomain> JoinDomain(const DdsOptions& o, const std::string& node) {
  if (!o.config.empty()) {
    if (!std::filesystem::exists(o.config)) throw InputError(o.config + ": no such DDS configuration");
    const std::string uri = "file://" + std::filesystem::absolute(o.config).string();
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  }
  if (o.secure.empty()) return std::make_shared<DdsDomain>(o.domain, node);
  // Cyclone merges the configurations a comma-separated CYCLONEDDS_URI names, in order.
  const std::filesystem::path fragment = std::filesystem::path(o.secure) / node / "security.xml";
  if (!std::filesystem::exists(fragment))
    throw InputError(fragment.string() + ": no DDS Security identity for node " + node +
                     " (make one with scripts/fleet-pki.sh " + o.secure + " --nodes ...," + node + ")");
  const char* current = std::getenv("CYCLONEDDS_URI");
  std::string uri = current && *current ? std::string(current) + "," : "";
  uri += "file://" + std::filesystem::absolute(fragment).string();
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  try {
    return std::make_shared<DdsDomain>(o.domain, node, /*partitioned=*/true);
  } catch (const std::exception& e) {
    throw InputError("DDS Security refused node " + node + " (" + fragment.string() +
                     "): its certificate, key or permissions are missing, expired, not signed by the "
                     "fleet's CAs or not its own (Cyclone's log says which; " +
                     e.what() + ")");
  }
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kHelloEvery = 0.2;        // [s] wall: an agent says hello until the simulator starts
constexpr double kPoll = 0.05;             // [s] wall
constexpr double kKeepAliveEvery_s = 0.1;  // [s] wall: a streamed camera's keep-alive frames before the start
// [s] wall: how long a starting agent listens for another agent of its vehicle (discovery on one
// host takes tens of milliseconds).
constexpr double kOwnerDiscovery = 1.0;
// [s] simulated: a master process listens this long before it commands (Master's listen_s): two
// heartbeat periods, to hear an older master first.
constexpr double kMasterListen = 1.0;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double EpochSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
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
      per_topic[topic] = {{"messages", c.messages},
                          {"bytes", c.bytes},
                          {"rate_hz", static_cast<double>(c.messages) / std::max(sim_s, 1e-9)}};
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

std::shared_ptr<DdsDomain> JoinLinkDomain(const DdsOptions& o, const std::string& node,
                                          const std::shared_ptr<DdsDomain>& fleet) {
  if (o.link_domain < 0 || o.link_domain == o.domain) return fleet;
  // The configuration, and this node's security fragment when secured, are in CYCLONEDDS_URI
  // already (JoinDomain put them there for the fleet's domain).
  return std::make_shared<DdsDomain>(o.link_domain, node, /*partitioned=*/!o.secure.empty());
}

namespace {

// The simulator of the distributed lockstep: each step it publishes the clock and every live
// agent's feed (its state and this step's percepts or frames), then waits for each live agent's
// set-point for that step; an agent that does not answer in time, or whose liveliness is lost,
// is lost for the rest of the mission (its vehicle lands, as its autopilot would).
class SimServer {
 public:
  SimServer(const Scenario& s, const ServeOptions& o);
  nlohmann::json Serve();

 private:
  void WaitForAgents();
  void PublishClock(const SimClockMsg& c);
  void PublishFeed(double t, const std::string& id);
  void CollectSetpoints();
  void RecordBus(double t);
  void Lose(const std::string& id, const std::string& why);
  void ApplySetpoint(const SetpointMsg& sp);
  nlohmann::json Summary(double wall_s);

  void ServeOverMavlink();
  void OpenDevices();
  void WriteDevicesArgs() const;
  void StepControllers();
  bool ArmSetpoint(const SetpointMsg& sp) const;
  int StreamPort(std::size_t vehicle, sim::CameraKind k) const;

  const Scenario& s_;
  const ServeOptions& o_;
  std::vector<std::string> ids_;
  SimLockstep lockstep_;
  std::shared_ptr<DdsDomain> domain_, link_domain_;
  SimServerLink link_;
  std::unique_ptr<SimServerLink>
      fleet_clock_;  // the clock on the fleet's domain for the master, when the link has its own
  DdsBus bus_;
  MissionRecord record_;
  bool master_seen_ = false;
  std::set<std::string> alive_;
  std::map<std::string, TaskKind> tasks_, reported_;
  nlohmann::json losses_ = nlohmann::json::array();
  std::uint64_t step_ = 0;
  long feeds_ = 0, images_ = 0;
  std::map<std::string, std::unique_ptr<ServedMavlinkVehicle>> served_;
  std::map<std::string, LinkCuts> cuts_;          // the scenario's vehicle_link_loss faults
  std::map<std::string, VehicleState> last_fed_;  // a native vehicle's state before its link was cut
  // ServeOptions::cameras kGstreamer: each vehicle's cameras; manipulator_ptys: its controller.
  std::map<std::pair<std::string, sim::CameraKind>, std::unique_ptr<sim::CameraStream>> streams_;
  std::map<std::string, std::unique_ptr<devices::ManipulatorController>> controllers_;
  Clock::time_point started_ = Clock::now();
};

std::vector<std::string> UavIds(const Scenario& s) {
  std::vector<std::string> ids;
  for (const UavConfig& u : s.uavs) ids.push_back(u.id);
  return ids;
}

// The names that speak on the bus: the master and the vehicles (a secured bus's partitions).
std::vector<std::string> FleetNames(const Scenario& s) {
  std::vector<std::string> names = UavIds(s);
  names.insert(names.begin(), "master");
  return names;
}

SimServer::SimServer(const Scenario& s, const ServeOptions& o)
    : s_(s),
      o_(o),
      ids_(UavIds(s)),
      lockstep_(s, o.perception, "sim --serve"),
      domain_(JoinDomain(o.dds, "sim")),
      link_domain_(JoinLinkDomain(o.dds, "sim", domain_)),
      link_(link_domain_, ids_),
      fleet_clock_(link_domain_ == domain_ ? nullptr
                                           : std::make_unique<SimServerLink>(domain_, std::vector<std::string>{})),
      bus_({domain_, /*monitor=*/true, FleetNames(s)}),
      record_(s, o.out_dir),
      alive_(ids_.begin(), ids_.end()) {
  for (const std::string& id : ids_) cuts_.emplace(id, LinkCuts(s, id));
  ServeOverMavlink();
  OpenDevices();
}

// The vehicles' devices as a real airframe's are reached: each camera a stream, each arm and
// basket a controller on a serial line (ServeOptions::cameras, manipulator_ptys).
void SimServer::OpenDevices() {
  if (o_.cameras == CameraTransport::kGstreamer) {
    if (o_.perception != PerceptionMode::kCamera)
      throw InputError("sim --serve: --cameras gstreamer streams camera mode's frames: add --perception camera");
    for (std::size_t i = 0; i < ids_.size(); ++i)
      for (const sim::CameraKind k : sim::kCameraKinds) {
        const CameraConfig& c = sim::CameraConfigOf(s_, k);
        streams_[{ids_[i], k}] = std::make_unique<sim::CameraStream>(sim::CameraStreamSink(StreamPort(i, k)), c.width,
                                                                     c.height, std::max(c.rate, 1.0));
      }
  }
  if (o_.manipulator_ptys)
    for (const std::string& id : ids_)
      controllers_[id] = devices::ManipulatorController::OnPseudoTerminal("interceptor-sim-" + id);
  if (!streams_.empty() || !controllers_.empty()) WriteDevicesArgs();
}

// out_dir/devices/<uav>.args: the agent's arguments for its devices, one a line; each streamed
// camera's calibration (the scenario's ideal camera) beside it.
void SimServer::WriteDevicesArgs() const {
  const std::filesystem::path dir = std::filesystem::absolute(std::filesystem::path(o_.out_dir) / "devices");
  std::filesystem::create_directories(dir);
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    const std::string& id = ids_[i];
    std::string cameras, calibrations;
    if (!streams_.empty())
      for (const sim::CameraKind k : sim::kCameraKinds) {
        const std::string name = sim::ToString(k);
        const std::string file = (dir / (id + "_" + name + ".yaml")).string();
        devices::WriteCalibration(file, IdealCalibration(s_, k));
        cameras += (cameras.empty() ? "" : ",") + name + "=" + sim::CameraStreamSource(StreamPort(i, k));
        calibrations += (calibrations.empty() ? "" : ",") + name + "=" + file;
      }
    std::string args;
    if (!cameras.empty()) args += "--camera\n" + cameras + "\n--calibration\n" + calibrations + "\n";
    if (const auto c = controllers_.find(id); c != controllers_.end())
      args += "--manipulator\nserial:" + c->second->device() + ":115200\n";
    WriteFile((dir / (id + ".args")).string(), args);
  }
}

// Each controller's tick on the wall clock, with its vehicle's arm and basket as they are now.
void SimServer::StepControllers() {
  const double now = Since(started_);
  for (auto& [id, c] : controllers_) {
    const VehicleState st = lockstep_.world().State(id);
    c->Step(now, {st.arm_extended ? 100 : 0, st.limit_switch, false});
  }
}

// The arm's set-point: the vehicle's controller's, when it has one, else the agent's command.
bool SimServer::ArmSetpoint(const SetpointMsg& sp) const {
  const auto c = controllers_.find(sp.uav);
  return c == controllers_.end() ? sp.cmd.extend_arm : c->second->extend_arm();
}

// Vehicle i's camera k streams on 127.0.0.1 at this port (ServeOptions::camera_port).
int SimServer::StreamPort(std::size_t vehicle, sim::CameraKind k) const {
  return o_.camera_port + 3 * static_cast<int>(vehicle) + static_cast<int>(k);
}

// Each vehicle's autopilot and port (ServeOptions::vehicles), bound before any agent says hello.
void SimServer::ServeOverMavlink() {
  std::vector<std::unique_ptr<ServedMavlinkVehicle>> fleet =
      ServeFleet(o_.vehicles, lockstep_.world(), o_.mavlink_port, o_.vehicle_keys, domain_->participant());
  for (std::size_t i = 0; i < fleet.size(); ++i) served_.emplace(lockstep_.world().uav_ids()[i], std::move(fleet[i]));
}

nlohmann::json SimServer::Serve() {
  WaitForAgents();
  const auto wall0 = Clock::now();
  sim::World& world = lockstep_.world();
  while (world.time() < s_.duration - 1e-9) {
    const double t = lockstep_.Advance();
    ++step_;
    record_.OnSimEvents(world, world.TakeEvents());
    PublishClock({step_, t, false});
    for (const std::string& id : ids_)
      if (alive_.count(id)) PublishFeed(t, id);
    CollectSetpoints();
    StepControllers();
    RecordBus(t);
    record_.OnStep(world, o_.progress);
    if (o_.speed > 0) std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(t / o_.speed));
    if (step_ % 50 == 0) record_.Flush();  // a test (or a person) can follow the run
    if (t > 10 && record_.AllDown(world, tasks_)) break;
  }
  record_.EndProgress(o_.progress);
  for (int i = 0; i < 3; ++i) {  // the end, said until it is heard
    PublishClock({step_ + 1, world.time(), true});
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  bus_.Receive("sim", world.time());
  return Summary(Since(wall0));
}

// Everyone in: a hello from every agent (the master is not waited for: the agents fly their roles
// without it).
void SimServer::WaitForAgents() {
  std::set<std::string> waiting(ids_.begin(), ids_.end());
  const auto t_wait = Clock::now();
  auto kept_alive = t_wait - std::chrono::seconds(1);
  while (!waiting.empty() && Since(t_wait) < o_.wait_s) {
    for (const SetpointMsg& sp : link_.TakeSetpoints(kPoll))
      if (sp.step == 0) waiting.erase(sp.uav);
    // The cameras show they are up (an agent says hello once its cameras give frames).
    if (Since(kept_alive) >= kKeepAliveEvery_s) {
      kept_alive = Clock::now();
      for (auto& [key, stream] : streams_) stream->WriteKeepAlive();
    }
    StepControllers();
  }
  if (!waiting.empty()) {
    std::string missing;
    for (const std::string& id : waiting) missing += " " + id;
    throw std::runtime_error("sim --serve: no agent came for" + missing + " in " + std::to_string(o_.wait_s) +
                             " s (start `interceptor agent --uav ID` for each, on the same domain)");
  }
  master_seen_ = bus_.AlivePeers().count("master") > 0;
}

// The clock, to the agents on the link and to the master on the fleet's domain.
void SimServer::PublishClock(const SimClockMsg& c) {
  link_.PublishClock(c);
  if (fleet_clock_) fleet_clock_->PublishClock(c);
}

// A live agent's feed: its state and this step's percepts, or its frames as images before it.
void SimServer::PublishFeed(double t, const std::string& id) {
  VehicleFeedMsg f;
  f.uav = id;
  f.step = step_;
  f.t = t;
  f.state = lockstep_.world().State(id);  // over MAVLink the agent takes only its origin and the arm's sensors
  const bool cut = cuts_.at(id).Cut(t);   // a cut link: the frames are lost; natively the state is stale
  if (auto it = served_.find(id); it != served_.end()) {
    f.vehicle_bytes = it->second->Publish(lockstep_.world(), t, cut);
  } else if (cut) {
    const VehicleState now = f.state;
    f.state = last_fed_.count(id) ? last_fed_[id] : now;
    f.state.link_ok = false;
    f.state.arm_extended = now.arm_extended;  // the device's way, not the link's
    f.state.limit_switch = now.limit_switch;
  } else {
    last_fed_[id] = f.state;
  }
  lockstep_.Sense(id, tasks_[id], [&](const CameraSample& c) {
    if (!c.bgr) return f.percepts.push_back(c.oracle);
    ImageMsg im;
    im.uav = id;
    im.camera = sim::ToString(c.camera);
    im.step = step_;
    im.t_capture = c.info.t_capture;
    im.K = c.info.K;
    im.X_WC = c.info.X_WC;
    if (streams_.empty())
      im.bgr.assign(c.bgr->data, c.bgr->data + c.bgr->total() * c.bgr->elemSize());
    else  // onto its camera's stream, announced on the image topic without its pixels
      streams_.at({id, c.camera})->Write(*c.bgr, c.info.t_capture);
    // run.mcap's frame: the image as the agent gets it; its detections are made in the agent's
    // process, which this record does not see.
    if (record_.WantsFrame(id, im.camera, im.t_capture)) {
      Detections frame;
      frame.uav = id, frame.camera = im.camera, frame.t_capture = im.t_capture, frame.K = im.K, frame.X_WC = im.X_WC;
      record_.OnCameraFrame(frame, *c.bgr);
    }
    link_.PublishImage(im);
    ++f.images, ++images_;
  });
  link_.PublishFeed(f);
  ++feeds_;
}

// Lockstep: every live agent's set-point for this step, or its loss.
void SimServer::CollectSetpoints() {
  std::set<std::string> pending = alive_;
  const auto t_step = Clock::now();
  while (!pending.empty()) {
    for (const SetpointMsg& sp : link_.TakeSetpoints(kPoll)) {
      if (sp.step != step_ || !pending.count(sp.uav)) continue;
      pending.erase(sp.uav);
      tasks_[sp.uav] = sp.task;
      ApplySetpoint(sp);
    }
    for (const std::string& id : link_.TakeLostAgents()) {
      pending.erase(id);
      Lose(id, "liveliness lost");
    }
    if (!pending.empty() && Since(t_step) > o_.step_timeout_s)
      for (const std::string& id : std::set<std::string>(pending)) pending.erase(id), Lose(id, "no setpoint in time");
  }
}

// An agent's answer onto its vehicle: the command itself, or over MAVLink the frames it sent,
// all of them (the count it states), through the vehicle's autopilot. While the vehicle's link
// is cut (a vehicle_link_loss fault) both are lost, as in the in-process runner
// (app/vehicle_link.h); the autopilot flies on by its own rules.
void SimServer::ApplySetpoint(const SetpointMsg& sp) {
  sim::World& world = lockstep_.world();
  const bool cut = cuts_.at(sp.uav).Cut(world.time());
  const auto it = served_.find(sp.uav);
  if (it == served_.end()) {
    VehicleCommand cmd = sp.cmd;
    cmd.extend_arm = ArmSetpoint(sp);
    if (!cut && !world.State(sp.uav).dead) world.SetCommand(sp.uav, cmd);
    return;
  }
  ServedMavlinkVehicle& v = *it->second;
  if (!v.Receive(sp.vehicle_bytes, o_.step_timeout_s, world.time(), cut))
    return Lose(sp.uav, "its MAVLink frames did not arrive (" + std::to_string(v.link().bytes_received()) + " of " +
                            std::to_string(sp.vehicle_bytes) + " bytes)");
  if (!world.State(sp.uav).dead) v.Apply(world, ArmSetpoint(sp), world.time());
}

// What the agents and the master said, for the record.
void SimServer::RecordBus(double t) {
  for (const Envelope& e : bus_.Receive("sim", t)) {
    if (const auto* st = std::get_if<TaskStatusMsg>(&e.msg)) {
      if (st->event == MissionEvent::kTaskStarted) {
        record_.OnTaskSwitch(st->stamp, st->uav, reported_[st->uav], st->task, st->detail);
        reported_[st->uav] = st->task;
      } else {
        record_.OnAgentEvent(st->stamp, st->uav, st->event);
      }
    } else if (const auto* a = std::get_if<TaskAssignmentMsg>(&e.msg)) {
      record_.OnAllocation(a->stamp, a->uav, a->task, a->reason);
    }
  }
  for (const std::string& node : bus_.TakeLostPeers())
    if (node == "master")
      record_.Write(
          {{"t", OnTheClock(t)}, {"uav", "master"}, {"kind", "master_lost"}, {"wall_epoch_s", EpochSeconds()}});
}

void SimServer::Lose(const std::string& id, const std::string& why) {
  if (!alive_.erase(id)) return;
  // The vehicle's own fail-safe without its companion computer: it lands and takes nothing more.
  lockstep_.world().KillVehicle(id);
  const nlohmann::json e = {{"t", OnTheClock(lockstep_.world().time())},
                            {"uav", id},
                            {"kind", "agent_lost"},
                            {"why", why},
                            {"wall_epoch_s", EpochSeconds()}};
  record_.Write(e);
  losses_.push_back(e);
}

namespace {
// A node's refused samples (comms/sample_check.h): each gate's as {sender: {fault: count}} under
// its name, and the total over them and `more` (refusals counted beside the gates).
nlohmann::json RefusedJson(std::initializer_list<std::pair<const char*, const SampleGate*>> gates, long more = 0) {
  nlohmann::json out = nlohmann::json::object();
  long total = more;
  for (const auto& [name, gate] : gates) {
    nlohmann::json& by_sender = out[name] = nlohmann::json::object();
    for (const auto& [sender, faults] : gate->refused())
      for (const auto& [fault, n] : faults) by_sender[sender][ToString(fault)] = n;
    total += gate->refused_total();
  }
  out["total"] = total;
  return out;
}

// A node's refused samples as one JSON line on its way out (none refused: no line).
void PrintRefused(const std::string& node, nlohmann::json refused) {
  if (refused["total"].get<long>() == 0) return;
  refused["uav"] = node;
  refused["kind"] = "refused_samples";
  PrintJsonLine(refused);
}
}  // namespace

nlohmann::json SimServer::Summary(double wall_s) {
  const sim::World& world = lockstep_.world();
  nlohmann::json summary = record_.Summary(world, ToString(o_.perception), "distributed");
  summary["distributed"] = {{"agents", ids_},
                            {"master_present_at_start", master_seen_},
                            {"realtime", o_.speed == 1.0},
                            {"speed", o_.speed},
                            {"steps", step_},
                            {"feeds", feeds_},
                            {"images", images_},
                            {"agents_lost", losses_},
                            {"traffic", TrafficJson(bus_.received(), world.time(), wall_s)}};
  // Samples off the network refused before use (comms/sample_check.h), per the sender they named.
  summary["refused_samples"] = RefusedJson({{"setpoints", &link_.samples()}, {"bus", &bus_.samples()}});
  summary["vehicle_link"] = {{"kind", ToString(o_.vehicles)}};
  for (const auto& [id, v] : served_) summary["vehicle_link"][id] = v->Stats(world.time());
  if (o_.perception == PerceptionMode::kCamera)
    summary["camera"] = {
        {"frames", images_},
        {"render_ms_per_frame", images_ ? lockstep_.render_s() * 1000 / static_cast<double>(images_) : 0.0},
        {"transport", streams_.empty() ? "dds" : "gstreamer"}};
  if (!streams_.empty()) {
    long streamed = 0;
    double write_s = 0;
    for (const auto& [key, stream] : streams_) streamed += stream->frames(), write_s += stream->write_s();
    summary["camera"]["streamed_frames"] = streamed;
    summary["camera"]["stream_write_ms_per_frame"] = streamed ? write_s * 1000 / static_cast<double>(streamed) : 0.0;
  }
  if (!controllers_.empty()) {
    nlohmann::json m;
    for (const auto& [id, c] : controllers_)
      m[id] = {{"device", c->device()},
               {"connected", c->connected()},
               {"lines_in", c->counts().lines_in},
               {"lines_out", c->counts().lines_out},
               {"rejected", c->counts().rejected},
               {"unexpected", c->counts().unexpected},
               {"silences", c->counts().silences}};
    summary["manipulators"] = m;
  }
  if (!o_.out_dir.empty()) {
    record_.Close();
    ReplaceFile(o_.out_dir + "/summary.json", summary.dump(2) + "\n");
    WriteRunReport(o_.out_dir, s_, {{}, record_.stills()});
  }
  return summary;
}

// One vehicle's agent as a process: hello until the simulator starts, then one step per feed of
// its vehicle, answered with the set-point, until the simulator says the mission is over.
class AgentProcess {
 public:
  AgentProcess(const Scenario& s, const AgentProcessOptions& o);
  void Run();

 private:
  bool Hello();  // false: the mission ended before it started
  void RefuseAnOwnedVehicle() const;
  void OnFeed(VehicleFeedMsg& feed);  // Tick, timed
  void Tick(VehicleFeedMsg& feed);
  void PrintTicks() const;
  PerceptSet Perceive(VehicleFeedMsg& feed);
  void StartCameras();
  std::optional<cv::Mat> StreamedFrame(sim::CameraKind k, const ImageMsg& im, perception::FrameInfo& info);
  void PrintCameras() const;

  VehicleState ReadVehicle(const VehicleFeedMsg& feed);
  void ReadManipulator(VehicleState& state);
  void PrintManipulator() const;
  void WriteVehicle(const VehicleCommand& cmd, double t, SetpointMsg& sp);

  const AgentProcessOptions& o_;
  std::unique_ptr<Agent> agent_;
  std::shared_ptr<Geofence> fence_;
  vehicle::VehicleEndpoint endpoint_;
  std::optional<mavlink::SigningKey> vehicle_key_;  // read before the domain is joined: a bad file exits 2 at once
  std::unique_ptr<devices::ManipulatorLink> manipulator_;  // opened before it too; none: the simulator's arm
  bool extend_arm_ = false;                                // the last tick's command, for the manipulator
  Clock::time_point started_ = Clock::now();
  std::unique_ptr<vehicle::ByteLink> vehicle_link_;  // until the first feed gives the vehicle's origin
  std::unique_ptr<RemoteMavlinkVehicle> vehicle_;
  CameraRig rig_;
  // --camera: the cameras read through VideoCapture, with their calibrations.
  std::map<sim::CameraKind, std::unique_ptr<devices::VideoSource>> sources_;
  std::map<sim::CameraKind, devices::CameraCalibration> calibrations_;
  long unstreamed_frames_ = 0;  // announced frames of a camera this agent has no source for
  std::shared_ptr<DdsDomain> domain_;
  DdsBus bus_;
  AgentLink link_;
  std::optional<VehicleFeedMsg> feed_;
  const Scenario& s_;
  long oversized_frames_ = 0;   // frames larger than the camera they name
  std::vector<double> tick_s_;  // [s] wall, each tick's
  // The samples refused over the mission, as a JSON line on the way out (none: no line).
  void PrintRefusedSamples() const {
    const MasterFollower& m = agent_->master();
    nlohmann::json refused = RefusedJson({{"feeds_and_images", &link_.samples()}, {"bus", &bus_.samples()}},
                                         oversized_frames_ + m.refused());
    refused["oversized_frames"] = oversized_frames_;
    // Well-formed orders it did not take (mission/master_follower.h).
    for (const OrderVerdict v : {OrderVerdict::kSeqJump, OrderVerdict::kOtherMaster})
      refused["orders"][ToString(v)] = m.count(v);
    PrintRefused(o_.uav, std::move(refused));
  }
};

namespace {
// The agent's --manipulator: none for the simulator's arm, else the serial line (InputError on a
// bad endpoint or a device that will not open, before the domain is joined).
std::unique_ptr<devices::ManipulatorLink> OpenManipulator(const AgentProcessOptions& o) {
  if (o.manipulator == "sim") return nullptr;
  const auto [device, baud] = devices::ManipulatorLink::ParseEndpoint(o.manipulator);
  return devices::ManipulatorLink::OpenSerial(device, baud);
}

// The agent's --vehicle-key, read before the domain is joined: a bad file exits 2 at once.
std::optional<mavlink::SigningKey> SigningKeyFor(const AgentProcessOptions& o, const vehicle::VehicleEndpoint& e) {
  if (o.vehicle_key.empty()) return std::nullopt;
  if (!e.IsMavlink())
    throw InputError("agent: --vehicle-key signs MAVLink 2; " + o.vehicle +
                     " carries none (PX4's DDS topics are secured by DDS Security, the domain's configuration)");
  return mavlink::ReadSigningKeyFile(o.vehicle_key, 0);
}
}  // namespace

AgentProcess::AgentProcess(const Scenario& s, const AgentProcessOptions& o)
    : o_(o),
      agent_(MakeAgent(s, o.uav, o.strategy, o.adaptive_control)),
      fence_(std::make_shared<Geofence>(Geofence::ForArena(s.arena.size, s.arena.X_WA()))),
      endpoint_(vehicle::ParseVehicleEndpoint(o.vehicle)),
      vehicle_key_(SigningKeyFor(o, endpoint_)),
      manipulator_(OpenManipulator(o)),
      domain_(JoinDomain(o.dds, o.uav)),
      bus_({domain_, false, FleetNames(s)}),
      link_(JoinLinkDomain(o.dds, o.uav, domain_), o.uav),
      s_(s) {
  // Listening before the hello: a socket, or PX4's topics on the fleet's domain.
  vehicle_link_ = OpenCompanionLink(endpoint_, domain_->participant());
  if (o.perception == PerceptionMode::kCamera) rig_ = MakeRig(*s.FindUav(o.uav), s, o.uav_model);
  StartCameras();
}

// --camera's sources, started (each opens when its camera is up), with their calibrations.
void AgentProcess::StartCameras() {
  const std::map<sim::CameraKind, std::string> sources = ParseCameraList(o_.cameras, "--camera");
  if (!sources.empty() && o_.perception != PerceptionMode::kCamera)
    throw InputError("agent: --camera gives frames to perceive: add --perception camera");
  calibrations_ = CalibrationsFor(s_, sources, ParseCameraList(o_.calibrations, "--calibration"));
  for (const auto& [k, source] : sources) {
    sources_[k] = std::make_unique<devices::VideoSource>(source);
    sources_[k]->Start();
  }
}

// The frame an announcement names, from its camera's source: checked against the calibration,
// undistorted, and binned to the announced size; its capture time the frame's own and its
// intrinsics the calibration's (binned alike). None when it never came (counted by the source).
std::optional<cv::Mat> AgentProcess::StreamedFrame(sim::CameraKind k, const ImageMsg& im, perception::FrameInfo& info) {
  const auto src = sources_.find(k);
  if (src == sources_.end()) {
    ++unstreamed_frames_;
    return std::nullopt;
  }
  std::optional<devices::CapturedFrame> f = src->second->Take(im.t_capture, o_.sim_timeout_s);
  if (!f) return std::nullopt;
  const devices::CameraCalibration& cal = calibrations_.at(k);
  if (const std::string e = devices::FrameSizeError(cal, f->bgr.cols, f->bgr.rows); !e.empty())
    throw InputError("agent: camera " + std::string(sim::ToString(k)) + " (" + src->second->source() + "): " + e);
  cv::Mat bgr = devices::UndistortImage(cal, f->bgr);
  const int binning = im.K.width > 0 ? bgr.cols / im.K.width : 1;
  if (binning > 1) cv::resize(bgr, bgr, cv::Size(), 1.0 / binning, 1.0 / binning, cv::INTER_AREA);  // the task's
  info.K = binning > 1 ? cal.K.Binned(binning) : cal.K;
  // The stamp's capture time (whole microseconds) matched the announcement's; the announcement
  // has it to the simulator's double.
  info.t_capture = f->sequence ? im.t_capture : f->t_capture_s;
  return bgr;
}

// Each streamed camera's frames and their latency (arrival less emission, wall clock), as a
// JSON line at the end.
void AgentProcess::PrintCameras() const {
  for (const auto& [k, src] : sources_) {
    const devices::VideoSourceCounts c = src->counts();
    const std::vector<double> lat = src->latencies_s();
    const auto ms = [&](double q) { return lat.empty() ? 0.0 : Percentile(lat, q) * 1000; };
    PrintJsonLine({{"kind", "camera_stream"},
                   {"uav", o_.uav},
                   {"camera", sim::ToString(k)},
                   {"source", ToString(src->kind())},
                   {"frames", c.frames},
                   {"dropped", c.dropped},
                   {"overrun", c.overrun},
                   {"skipped", c.skipped},
                   {"missed", c.missed},
                   {"waited", c.waited},
                   {"unstamped", c.unstamped},
                   {"unstreamed", unstreamed_frames_},
                   {"latency_ms", {{"median", ms(0.5)}, {"p99", ms(0.99)}, {"max", ms(1.0)}}}});
  }
}

// One agent per vehicle: an agent that finds its vehicle's name owned by a live agent on the
// domain (its heartbeat writer, PeerLiveliness) before it has said anything refuses to fly it.
// The simulator refuses its set-points meanwhile (SimServerLink: not the owner).
void AgentProcess::RefuseAnOwnedVehicle() const {
  const auto t0 = Clock::now();
  for (; Since(t0) < kOwnerDiscovery; std::this_thread::sleep_for(std::chrono::duration<double>(kPoll)))
    if (bus_.AlivePeers().count(o_.uav))
      throw InputError("agent: " + o_.uav + " already has a live agent on this domain; this one stops");
}

bool AgentProcess::Hello() {
  RefuseAnOwnedVehicle();
  for (const auto& [k, src] : sources_)  // a companion is ready when its cameras are
    if (!src->WaitReady(10 * o_.sim_timeout_s))
      throw InputError("agent: camera " + std::string(sim::ToString(k)) + " gave no frame (" + src->source() + ")");
  SetpointMsg hello;
  hello.uav = o_.uav;
  const auto t_hello = Clock::now();
  while (!(feed_ = link_.WaitFeed(kHelloEvery))) {
    link_.PublishSetpoint(hello);
    if (auto c = link_.LatestClock(); c && c->done) return false;
    if (Since(t_hello) > 10 * o_.sim_timeout_s) throw std::runtime_error("agent: no simulator came");
  }
  return true;
}

void AgentProcess::Run() {
  if (!Hello()) return;
  std::uint64_t last_step = 0;
  auto last_feed = Clock::now();
  for (;;) {
    if (feed_ && feed_->step > last_step) {
      last_step = feed_->step;
      last_feed = Clock::now();
      OnFeed(*feed_);
    }
    if (auto c = link_.LatestClock(); c && c->done) {
      PrintRefusedSamples();
      PrintTicks();
      PrintManipulator();
      PrintCameras();
      return;
    }
    if (Since(last_feed) > o_.sim_timeout_s) throw std::runtime_error("agent: the simulator is gone (no feed)");
    feed_ = link_.WaitFeed(kPoll * 20);
  }
}

// The feed's percepts, and its frames perceived here.
PerceptSet AgentProcess::Perceive(VehicleFeedMsg& feed) {
  PerceptSet set;
  for (Detections& d : feed.percepts)
    if (const std::optional<sim::CameraKind> k = sim::ParseCameraKind(d.camera)) set.Put(*k, std::move(d));
  if (feed.images == 0) return set;
  for (const ImageMsg& im : link_.TakeImages(feed.step, feed.images, o_.sim_timeout_s)) {
    const std::optional<sim::CameraKind> k = sim::ParseCameraKind(im.camera);
    if (!k) continue;
    // The link checked the size against the data; a frame larger than the camera is none of its.
    const CameraConfig& cam = sim::CameraConfigOf(s_, *k);
    if (im.K.width > cam.width || im.K.height > cam.height) {
      ++oversized_frames_;
      continue;
    }
    perception::FrameInfo info{o_.uav, im.camera, im.t_capture, im.K, im.X_WC};
    cv::Mat img;
    if (!im.bgr.empty()) {
      img = cv::Mat(im.K.height, im.K.width, CV_8UC3, const_cast<std::uint8_t*>(im.bgr.data()));
    } else if (std::optional<cv::Mat> streamed = StreamedFrame(*k, im, info)) {
      img = *streamed;
    } else {
      continue;
    }
    if (std::optional<Detections> d = rig_.Perceive(*k, img, info)) set.Put(*k, std::move(*d));
  }
  return set;
}

// The vehicle's state: the feed's, or its autopilot's over the --vehicle link (the simulator
// says how many bytes it sent; the first feed places the autopilot's origin, where the vehicle
// rests at power-on).
VehicleState AgentProcess::ReadVehicle(const VehicleFeedMsg& feed) {
  const bool sim_autopilot = feed.vehicle_bytes > 0;
  if (!vehicle_link_ && !vehicle_) {
    if (sim_autopilot)
      throw InputError("agent: the simulator serves " + o_.uav +
                       " through an autopilot: start the agent with --vehicle mavlink:udpin://127.0.0.1:PORT "
                       "(sim --serve --mavlink-port, plus the vehicle's index) or px4:dds[:px4_N]");
    return feed.state;
  }
  if (!sim_autopilot)
    throw InputError("agent: --vehicle " + o_.vehicle +
                     " but the simulator serves its vehicles natively (sim --serve --vehicles mavlink-px4, "
                     "mavlink-ardupilot or px4-dds)");
  if (!vehicle_) {
    const auto fence = fence_;
    vehicle_ = std::make_unique<RemoteMavlinkVehicle>(
        std::move(vehicle_link_), feed.state.p_W, [fence](const Vec3& p_W) { return fence->Contains(p_W); },
        vehicle_key_);
  }
  return vehicle_->Read(feed.t, feed.state, feed.vehicle_bytes, o_.sim_timeout_s);
}

// With a manipulator controller, the arm's state and the basket's switches are its (a dead
// controller's switches count for nothing: the grab is not confirmed), and it gets the last
// tick's arm command and the needles armed while popping.
void AgentProcess::ReadManipulator(VehicleState& state) {
  if (!manipulator_) return;
  const double now = Since(started_);
  manipulator_->Step(now, extend_arm_, agent_->task() == TaskKind::kPop);
  state.limit_switch = manipulator_->limit_switch(now);
  state.arm_extended = manipulator_->arm_extended(now);
}

void AgentProcess::PrintManipulator() const {
  if (!manipulator_) return;
  const devices::ManipulatorCounts& c = manipulator_->counts();
  PrintJsonLine({{"kind", "manipulator"},
                 {"uav", o_.uav},
                 {"status", devices::ToString(manipulator_->status(Since(started_)))},
                 {"firmware", manipulator_->firmware()},
                 {"lines_in", c.lines_in},
                 {"lines_out", c.lines_out},
                 {"rejected", c.rejected},
                 {"unexpected", c.unexpected},
                 {"write_drops", c.write_drops}});
}

void AgentProcess::WriteVehicle(const VehicleCommand& cmd, double t, SetpointMsg& sp) {
  extend_arm_ = cmd.extend_arm;
  sp.cmd = cmd;  // natively the command itself; over MAVLink only the arm's switch is read from it
  if (!vehicle_) return;
  vehicle_->Write(cmd, t);
  sp.vehicle_bytes = vehicle_->link().bytes_sent();
}

void AgentProcess::OnFeed(VehicleFeedMsg& feed) {
  const auto tick_start = Clock::now();
  Tick(feed);
  tick_s_.push_back(Since(tick_start));
}

// The wall time of each tick (the feed in, the set-point out), as a JSON line at the end: what
// a flood on the network costs the control loop.
void AgentProcess::PrintTicks() const {
  if (tick_s_.empty()) return;
  const auto ms = [&](double q) { return Percentile(tick_s_, q) * 1000; };
  PrintJsonLine({{"kind", "agent_ticks"},
                 {"uav", o_.uav},
                 {"ticks", tick_s_.size()},
                 {"tick_ms", {{"median", ms(0.5)}, {"p99", ms(0.99)}, {"max", ms(1.0)}}}});
}

void AgentProcess::Tick(VehicleFeedMsg& feed) {
  const double t = feed.t;
  const PerceptSet percepts = Perceive(feed);
  VehicleState state = ReadVehicle(feed);
  ReadManipulator(state);
  Agent::Outputs out = agent_->Step(t, kControlDt, state, percepts.View(), bus_.Receive(o_.uav, t));
  if (!feed.state.dead)
    for (auto& [to, msg] : out.outbox) bus_.Publish(o_.uav, to, msg, t);
  SetpointMsg sp;
  sp.uav = o_.uav;
  sp.step = feed.step;
  sp.task = agent_->task();
  WriteVehicle(out.cmd, t, sp);
  link_.PublishSetpoint(sp);
  for (const TaskSwitch& sw : out.switches)
    PrintJsonLine({{"t", OnTheClock(sw.t)},
                   {"uav", sw.uav},
                   {"kind", "task_switch"},
                   {"from", ToString(sw.from)},
                   {"to", ToString(sw.to)},
                   {"reason", sw.reason}});
}

}  // namespace

CameraTransport ParseCameraTransport(const std::string& text, const std::string& who) {
  if (text == "dds") return CameraTransport::kDds;
  if (text == "gstreamer") return CameraTransport::kGstreamer;
  throw InputError(who + ": --cameras must be dds or gstreamer, not " + text);
}

nlohmann::json ServeSim(const Scenario& s, const ServeOptions& o) {
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  return SimServer(s, o).Serve();
}

void RunAgentProcess(const Scenario& s, const AgentProcessOptions& o) { AgentProcess(s, o).Run(); }

// ---------------------------------------------------------------- the master

namespace {
std::atomic<bool> g_land_all{false};  // SIGUSR1 to the master process: land every vehicle now
}  // namespace
extern "C" {
static void OnLandAllSignal(int /*signal*/) { g_land_all = true; }
}

void RunMasterProcess(const Scenario& s, const MasterProcessOptions& o) {
  std::signal(SIGUSR1, OnLandAllSignal);
  auto domain = JoinDomain(o.dds, "master");
  DdsBus bus({domain, false, FleetNames(s)});
  ClockLink clock(domain);
  OperatorLink orders(domain, OperatorLink::End::kMaster);
  // The epoch, the process's start on the wall clock: two masters on one domain tell each other
  // apart by it, and the older commands (oms/master.h).
  const double epoch = EpochSeconds();
  Master master(s, epoch, kMasterListen);
  bus.Publish("master", "", HeartbeatMsg{"master", 0, epoch}, 0);  // present (liveliness) before the first step
  std::optional<double> last_step;                                 // [s] simulated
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
    if (c->done) {
      PrintRefused("master", RefusedJson({{"bus", &bus.samples()}}));
      return;
    }
    if (last_step && c->t - *last_step < kMasterDt - 1e-9) continue;
    last_step = c->t;
    for (auto& [to, msg] : master.Step(c->t, bus.Receive("master", c->t))) bus.Publish("master", to, msg, c->t);
    std::vector<std::string> land_all;
    if (g_land_all.exchange(false)) land_all.push_back("operator: land all (SIGUSR1)");
    for (const auto& [order, sender] : orders.Take())
      if (order == OperatorOrder::kLandAll) land_all.push_back("operator: land all (" + sender + ")");
    for (const std::string& why : land_all)
      for (auto& [to, msg] : master.LandAll(c->t, why)) bus.Publish("master", to, msg, c->t);
    for (; logged < master.log().size(); ++logged) {
      const Allocation& a = master.log()[logged];
      PrintJsonLine({{"t", OnTheClock(a.t)},
                     {"uav", a.uav},
                     {"kind", "allocation"},
                     {"task", ToString(a.task)},
                     {"reason", a.reason}});
    }
  }
}

bool SendLandAll(const MasterProcessOptions& o, double wait_s) {
  auto domain = JoinDomain(o.dds, "operator");
  OperatorLink link(domain, OperatorLink::End::kOperator, "master --land-all, pid " + std::to_string(getpid()));
  return link.Send(OperatorOrder::kLandAll, wait_s);
}

}  // namespace interceptor
