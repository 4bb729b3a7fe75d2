// interceptor sim: the simulator alone. Scripted or hovering vehicles, camera snapshots,
// labelled datasets, and the world as MJCF.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/distributed.h"
#include "app/runner.h"
#include "app/randomize.h"
#include "comms/dds_domain.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/scenario.h"
#include "devices/camera_calibration.h"
#include "sim/oracle.h"
#include "sim/renderer.h"
#include "sim/world.h"

namespace interceptor {

namespace {

constexpr double kControlDt = 0.02;       // [s] the scripted pilots' rate
constexpr double kWatchAltitude = 6.0;    // [m] take-off altitude of the scripted flights
constexpr double kWatchGain = 0.8;        // [1/s] position gain of the scripted pilot
constexpr double kYawGain = 1.5;          // [1/s]
constexpr double kRangeSweepPeriod = 60;  // [s] the watch script sweeps its range over this period
constexpr int kRecordJpegQuality = 95;    // --record's Motion JPEG quality [0, 100]

struct SimCliOptions {
  std::string scenario, out, dataset, record, record_codec = "ffv1", export_mjcf, gl = "auto", script = "watch";
  std::string camera_uav;  // --camera-uav: the dataset's and the recording's frames of this vehicle only
  double duration = 60, snapshot_every = 0;
  double dataset_every = 0;  // [s] 0: the hand camera's frame interval (the trackers need consecutive frames)
  bool json = false, randomize = false;
  long long seed = -1;
  // --serve: the distributed simulator
  bool serve = false, realtime = false, duration_set = false;
  std::string perception = "oracle";
  DdsOptions dds;
  double wait_s = 60;
  double speed = 0;  // [simulated s per wall s] 0: unpaced
  std::string vehicles = "native", vehicle_keys;
  int mavlink_port = 14540;
  std::string cameras = "dds", manipulators = "sim";
  int camera_port = 5600;
};

// A scripted pilot: take off, then keep the hand camera on the ball from a range that sweeps
// between near and far (each vehicle with its own phase), so that datasets see the ball, the
// target and each other at every range. "hover" takes off and stays.
VehicleCommand ScriptedCommand(const std::string& script, const sim::World& w, const std::string& id, int index) {
  VehicleCommand c;
  c.stamp = w.time();
  const VehicleState s = w.State(id);
  if (w.time() < 4.0 || script == "hover" || !s.airborne) {
    c.mode = FlightMode::kTakeoff;
    c.takeoff_altitude = kWatchAltitude;
    c.extend_arm = true;
    return c;
  }
  const sim::GroundTruth& gt = w.Truth();
  const double phase = 2 * std::numbers::pi * (w.time() / kRangeSweepPeriod + index / 3.0);
  const double range = 9.0 + 7.0 * std::sin(phase);  // 2 .. 16 m
  const Vec3 to_ball = gt.ball.p_W - s.p_W;
  const Vec3 horiz(to_ball.x(), to_ball.y(), 0);
  const Vec3 dir = horiz.norm() > 1e-3 ? Vec3(horiz.normalized()) : Vec3::UnitX();
  Vec3 goal = gt.ball.p_W - range * dir;
  goal.z() = std::max(2.0, gt.ball.p_W.z() + 0.5 * std::sin(phase * 3));
  c.mode = FlightMode::kVelocity;
  c.v_W = kWatchGain * (goal - s.p_W);
  c.yaw_rate = kYawGain * WrapAngle(std::atan2(dir.y(), dir.x()) - s.yaw);
  c.extend_arm = true;
  return c;
}

cv::Mat ToBgr(const sim::Image& img) {
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

// A PNG encoded in memory and written checked (core/file_io.h): a full disk is an error.
void WritePng(const std::string& path, const cv::Mat& bgr) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", bgr, png)) throw std::runtime_error(path + ": OpenCV could not encode the PNG");
  WriteFile(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

nlohmann::json LabelJson(const Detections& truth, const sim::World& w) {
  nlohmann::json j;
  j["t"] = truth.t_capture;
  j["uav"] = truth.uav;
  if (const UavConfig* u = w.scenario().FindUav(truth.uav)) j["role"] = ToString(u->role);
  j["camera"] = truth.camera;
  j["intrinsics"] = {{"width", truth.K.width}, {"height", truth.K.height}, {"fx", truth.K.fx},
                     {"fy", truth.K.fy},       {"cx", truth.K.cx},         {"cy", truth.K.cy}};
  const Quat q(truth.X_WC.R);
  j["X_WC"] = {{"p", {truth.X_WC.p.x(), truth.X_WC.p.y(), truth.X_WC.p.z()}}, {"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
  j["uavs"] = nlohmann::json::array();
  j["balloons"] = nlohmann::json::array();
  j["ball"] = nullptr;
  for (const Detection& d : truth.items) {
    const nlohmann::json box = {d.center_px.x() - d.box_px.x() / 2, d.center_px.y() - d.box_px.y() / 2, d.box_px.x(),
                                d.box_px.y()};
    if (d.cls == DetectionClass::kBall)
      j["ball"] = {{"center_px", {d.center_px.x(), d.center_px.y()}}, {"radius_px", d.radius_px}, {"range_m", d.range}};
    else if (d.cls == DetectionClass::kUav)
      j["uavs"].push_back({{"id", d.track_id}, {"box_xywh_px", box}, {"range_m", d.range}});
    else if (d.cls == DetectionClass::kBalloon)
      j["balloons"].push_back({{"id", d.track_id},
                               {"box_xywh_px", box},
                               {"center_px", {d.center_px.x(), d.center_px.y()}},
                               {"radius_px", d.radius_px},
                               {"range_m", d.range},
                               {"p_C_m", {d.p_C().x(), d.p_C().y(), d.p_C().z()}}});
  }
  j["ball_attached"] = w.Truth().ball_attached;
  return j;
}

// --serve: the distributed simulator, serving the agents and the master over DDS.
void Serve(Scenario scenario, const SimCliOptions& o) {
  if (o.duration_set) scenario.duration = o.duration;
  ServeOptions so;
  so.dds = o.dds;
  so.out_dir = o.out.empty() ? "runs/distributed" : o.out;
  so.perception = ParsePerceptionMode(o.perception, "sim --serve");
  so.speed = o.realtime ? 1.0 : o.speed;
  so.wait_s = o.wait_s;
  so.progress = !o.json;
  so.vehicles = ParseVehicleLinkKind(o.vehicles, "sim --serve");
  so.mavlink_port = o.mavlink_port;
  so.vehicle_keys = o.vehicle_keys;
  so.cameras = ParseCameraTransport(o.cameras, "sim --serve");
  so.camera_port = o.camera_port;
  if (o.manipulators != "sim" && o.manipulators != "pty")
    throw InputError("sim --serve: --manipulators must be sim or pty, not " + o.manipulators);
  so.manipulator_ptys = o.manipulators == "pty";
  const nlohmann::json summary = ServeSim(scenario, so);
  if (o.json)
    std::cout << summary.dump(2) << "\n";
  else
    PrintRunSummary(scenario, summary, so.out_dir);
}

// The scripted flight with its snapshots and labelled dataset.
class ScriptedFlight {
 public:
  ScriptedFlight(const Scenario& scenario, const SimCliOptions& o);
  void Run();

 private:
  void Pilot();       // this tick's commands: the script's, or the served autopilots'
  void Serve();       // the served autopilots' frames, after the tick
  bool ExportMjcf();  // false: nothing more to do
  void MakeRenderer();
  void Snapshots();
  void HandFrames();  // the dataset's and the recording's, from one render
  void Record(const std::string& id, const cv::Mat& bgr, const Detections& truth, nlohmann::json label);
  void Summary(double wall_s) const;

  const SimCliOptions& o_;
  sim::World world_;
  std::unique_ptr<sim::Renderer> renderer_;
  std::string snap_dir_;
  OutFile index_;
  // --record: per vehicle, its hand camera's video and the truth of each frame.
  struct Recording {
    cv::VideoWriter video;
    OutFile truth;
    int frames = 0;
  };
  std::map<std::string, Recording> recordings_;
  std::int64_t last_snap_ = -1, last_data_ = -1;
  double dataset_every_;  // [s] --dataset-every, or the hand camera's frame interval
  SimClock clock_;
  int frames_ = 0;
  std::vector<sim::SimEvent> events_;
  sim::RenderedFrame frame_;
  VehicleLinkKind vehicles_;                                   // --vehicles
  std::shared_ptr<DdsDomain> domain_;                          // --vehicles px4-dds: PX4's topics are on it
  std::vector<std::unique_ptr<ServedMavlinkVehicle>> served_;  // --vehicles other than native: by scenario order
};

ScriptedFlight::ScriptedFlight(const Scenario& scenario, const SimCliOptions& o)
    : o_(o),
      world_(scenario),
      dataset_every_(o.dataset_every > 0 ? o.dataset_every : 1.0 / scenario.cameras.hand.rate),
      vehicles_(ParseVehicleLinkKind(o.vehicles, "sim")),
      domain_(vehicles_ == VehicleLinkKind::kPx4Dds ? JoinDomain(o.dds, "sim") : nullptr),
      served_(ServeFleet(vehicles_, world_, o.mavlink_port, o.vehicle_keys, domain_ ? domain_->participant() : 0)) {}

void ScriptedFlight::Pilot() {
  for (std::size_t i = 0; i < world_.uav_ids().size(); ++i) {
    const std::string& id = world_.uav_ids()[i];
    if (served_.empty()) {
      world_.SetCommand(id, ScriptedCommand(o_.script, world_, id, static_cast<int>(i)));
      continue;
    }
    served_[i]->Receive(std::nullopt, 0, world_.time(), false);
    served_[i]->Apply(world_, false, world_.time());
  }
}

void ScriptedFlight::Serve() {
  for (const auto& v : served_) v->Publish(world_, world_.time(), false);
}

void ScriptedFlight::Run() {
  if (!ExportMjcf()) return;
  MakeRenderer();
  snap_dir_ = o_.out.empty() ? "sim-snapshots" : o_.out;
  if (o_.snapshot_every > 0) std::filesystem::create_directories(snap_dir_);
  if (!o_.dataset.empty()) std::filesystem::create_directories(o_.dataset + "/frames");
  if (!o_.dataset.empty()) index_.Open(o_.dataset + "/index.jsonl", OutFile::Mode::kTruncate);
  if (!o_.record.empty()) std::filesystem::create_directories(o_.record);
  const bool hand_frames = !o_.dataset.empty() || !o_.record.empty();
  const auto wall0 = std::chrono::steady_clock::now();
  while (world_.time() < o_.duration - 1e-9) {
    Pilot();
    world_.Advance(kControlDt);
    Serve();
    // Served autopilots keep the wall clock: their companions' time-outs are real.
    if (!served_.empty()) std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(world_.time()));
    clock_.Reset(SecondsToMicros(world_.time()));
    for (auto& e : world_.TakeEvents()) events_.push_back(e);
    if (o_.snapshot_every > 0 && clock_.Due(o_.snapshot_every, last_snap_)) Snapshots();
    if (hand_frames && world_.time() > 4.0 && clock_.Due(dataset_every_, last_data_)) HandFrames();
  }
  index_.Close();
  for (auto& [id, r] : recordings_) r.video.release(), r.truth.Close();
  Summary(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
}

bool ScriptedFlight::ExportMjcf() {
  if (o_.export_mjcf.empty()) return true;
  WriteFile(o_.export_mjcf, world_.mjcf());
  std::cout << "wrote " << o_.export_mjcf << "\n";
  return o_.duration > 0;
}

void ScriptedFlight::MakeRenderer() {
  if (o_.snapshot_every <= 0 && o_.dataset.empty() && o_.record.empty()) return;
  sim::GlBackend backend = sim::GlBackend::kAuto;
  if (!sim::ParseGlBackend(o_.gl, backend)) throw InputError("sim: --gl must be auto, egl or osmesa");
  std::string error;
  renderer_ = sim::Renderer::Create(world_, backend, &error);
  if (!renderer_) throw std::runtime_error("no headless OpenGL: " + error);
}

// Every camera of every vehicle, as PNG.
void ScriptedFlight::Snapshots() {
  for (const std::string& id : world_.uav_ids())
    for (sim::CameraKind k : sim::kCameraKinds) {
      renderer_->Render(id, k, frame_);
      char name[128];
      std::snprintf(name, sizeof name, "%s/%08.3f_%s_%s.png", snap_dir_.c_str(), world_.time(), id.c_str(),
                    sim::ToString(k));
      WritePng(name, ToBgr(frame_.image));
      ++frames_;
    }
}

// Each vehicle's hand camera frame with its labels (the oracle's truth): a dataset's PNG and
// label, and a recording's video frame and truth line.
void ScriptedFlight::HandFrames() {
  for (const std::string& id : world_.uav_ids()) {
    if (!o_.camera_uav.empty() && id != o_.camera_uav) continue;
    renderer_->Render(id, sim::CameraKind::kHand, frame_);
    const Detections truth = sim::OraclePerception::Truth(world_, id, sim::CameraKind::kHand);
    const cv::Mat bgr = ToBgr(frame_.image);
    nlohmann::json label = LabelJson(truth, world_);
    if (!o_.record.empty()) Record(id, bgr, truth, label);
    if (o_.dataset.empty()) continue;
    char stem[128];
    std::snprintf(stem, sizeof stem, "%06d_%s_hand", frames_, id.c_str());
    WritePng(o_.dataset + "/frames/" + stem + ".png", bgr);
    label["image"] = std::string("frames/") + stem + ".png";
    WriteFile(o_.dataset + "/frames/" + stem + ".json", label.dump(1) + "\n");
    index_.Write(label.dump() + "\n");
    ++frames_;
  }
}

// A vehicle's hand camera as a video in AVI (OpenCV's VideoWriter through FFmpeg: FFV1, lossless,
// or Motion JPEG, a tenth of the size) at the dataset's rate, its calibration (the pinhole, no
// distortion) and one truth line a frame, its number in `frame`: what `perception run` plays back.
void ScriptedFlight::Record(const std::string& id, const cv::Mat& bgr, const Detections& truth, nlohmann::json label) {
  Recording& r = recordings_[id];
  const std::string stem = o_.record + "/" + id + "_hand";
  if (!r.video.isOpened()) {
    const bool mjpg = o_.record_codec == "mjpg";
    const int fourcc = mjpg ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G') : cv::VideoWriter::fourcc('F', 'F', 'V', '1');
    r.video.open(stem + ".avi", fourcc, 1.0 / dataset_every_, bgr.size());
    if (!r.video.isOpened()) throw IoError(stem + ".avi: OpenCV cannot write the video (" + o_.record_codec + ")");
    if (mjpg) r.video.set(cv::VIDEOWRITER_PROP_QUALITY, kRecordJpegQuality);
    devices::CameraCalibration cal;
    cal.K = truth.K;
    devices::WriteCalibration(stem + ".yaml", cal);
    r.truth.Open(stem + ".truth.jsonl", OutFile::Mode::kTruncate);
  }
  r.video.write(bgr);
  label["frame"] = r.frames++;
  r.truth.Write(label.dump() + "\n");
}

void ScriptedFlight::Summary(double wall) const {
  nlohmann::json summary = {{"sim_time_s", OnTheClock(world_.time())},
                            {"wall_time_s", wall},
                            {"real_time_factor", world_.time() / std::max(wall, 1e-9)},
                            {"frames_written", frames_},
                            {"events", events_.size()}};
  if (!served_.empty()) {
    summary["vehicle_link"] = {{"kind", o_.vehicles}};
    for (std::size_t i = 0; i < served_.size(); ++i)
      summary["vehicle_link"][world_.uav_ids()[i]] = served_[i]->Stats(world_.time());
  }
  if (o_.json) {
    std::cout << summary.dump(2) << "\n";
    return;
  }
  for (const auto& e : events_) std::cout << e.t << " s  " << e.kind << " " << e.uav << " " << e.other << "\n";
  std::cout << "simulated " << world_.time() << " s in " << wall << " s (" << world_.time() / std::max(wall, 1e-9)
            << "x real time), " << frames_ << " frames written\n";
}

void RunSim(const SimCliOptions& o) {
  Scenario scenario = o.scenario.empty() ? LoadDefaultScenario() : LoadScenarioFromFile(o.scenario);
  if (o.seed >= 0) scenario.seed = static_cast<std::uint64_t>(o.seed);
  if (o.randomize) scenario = RandomizeScenario(scenario, scenario.seed);
  if (o.serve) return Serve(scenario, o);
  if (o.script != "watch" && o.script != "hover") throw InputError("sim: --script must be watch or hover");
  if (!o.camera_uav.empty() && !scenario.FindUav(o.camera_uav))
    throw InputError("sim: --camera-uav " + o.camera_uav + ": no such vehicle in the scenario");
  ScriptedFlight(scenario, o).Run();
}

// --serve's options: the distributed simulator, its vehicles' links and devices.
void AddServeOptions(CLI::App* s, SimCliOptions& o) {
  s->add_flag("--serve", o.serve,
              "distributed mode: serve the agents and the master over DDS in lockstep, write the run folder to --out");
  s->add_option("--perception", o.perception, "--serve: oracle (send detections) or camera (send frames)")
      ->capture_default_str();
  s->add_flag("--realtime", o.realtime, "--serve: pace simulated time to the wall clock");
  s->add_option("--speed", o.speed, "--serve: pace simulated time to this many times the wall clock (0: unpaced)")
      ->check(CLI::Range(0.0, 1000.0))
      ->excludes("--realtime");
  s->add_option("--domain", o.dds.domain,
                "--serve or --vehicles px4-dds: DDS domain id (default: the configuration's, else 0)")
      ->check(DomainCheck());
  s->add_option("--dds-config", o.dds.config, "--serve or --vehicles px4-dds: Cyclone DDS XML configuration");
  s->add_option("--link-domain", o.dds.link_domain,
                "--serve: the lockstep link to the agents (clock, feeds, images, set-points) on this DDS domain, "
                "apart from the fleet's --domain (its own network in the configuration)")
      ->check(DomainCheck());
  s->add_option("--secure", o.dds.secure,
                "--serve: DDS Security, the folder scripts/fleet-pki.sh made (node sim's identity and permissions)");
  s->add_option("--wait", o.wait_s, "--serve: seconds to wait for the agents")
      ->capture_default_str()
      ->check(SecondsCheck(3600, "a wait"));
  s->add_option(
       "--vehicles", o.vehicles,
       "native (--serve: over the feed; else the --script flies), or each vehicle behind an emulated autopilot over "
       "MAVLink 2 on UDP: mavlink-px4, mavlink-ardupilot, or over PX4's DDS topics: px4-dds (vehicle i as PX4 "
       "instance i); without --serve at the wall clock's pace, for any companion: interceptor vehicle, MAVSDK, "
       "QGroundControl, a ROS 2 node")
      ->capture_default_str();
  s->add_option("--mavlink-port", o.mavlink_port,
                "--vehicles mavlink-*: vehicle i (from 0) talks to its companion on 127.0.0.1 at this port + i, "
                "from this port + 40 + i")
      ->check(CLI::Range(1024, 65000))
      ->capture_default_str();
  s->add_option("--vehicle-keys", o.vehicle_keys,
                "--vehicles mavlink-*: a folder of <uav>.key files (64 hex digits): sign every link");
  s->add_option("--cameras", o.cameras,
                "--serve --perception camera: dds (each frame's pixels on the image topic) or gstreamer (each "
                "vehicle's cameras streamed through GStreamer on 127.0.0.1, read by the agent's --camera through "
                "OpenCV's VideoCapture; needs gstreamer1.0-plugins-good)")
      ->capture_default_str();
  s->add_option("--camera-port", o.camera_port,
                "--cameras gstreamer: vehicle i (from 0) streams camera k (hand 0, gimbal 1, down 2) on this port "
                "+ 3i + k")
      ->check(CLI::Range(1024, 65000))
      ->capture_default_str();
  s->add_option("--manipulators", o.manipulators,
                "--serve: sim (the arm follows the set-point) or pty (each vehicle's arm and basket behind an "
                "emulated controller on a pseudo-terminal, for the agent's --manipulator serial:DEVICE:BAUD)")
      ->capture_default_str();
}

}  // namespace

void RegisterSimCommands(CLI::App& app) {
  auto o = std::make_shared<SimCliOptions>();
  CLI::App* s =
      app.add_subcommand("sim", "The simulator alone: scripted flights, camera snapshots, labelled datasets, MJCF");
  s->add_option("--scenario", o->scenario, "scenario YAML (default: the embedded challenge1)");
  s->add_option("--duration", o->duration, "simulated seconds")->capture_default_str()->check(CLI::Range(0.0, 86400.0));
  s->add_option("--script", o->script, "watch (fly around the ball at sweeping ranges) or hover")
      ->capture_default_str();
  s->add_option("--snapshot-every", o->snapshot_every, "write every camera's frame each S simulated seconds")
      ->check(CLI::Range(0.0, 3600.0));
  s->add_option("--out", o->out, "folder for snapshots (default sim-snapshots)");
  s->add_option("--dataset", o->dataset, "write a labelled dataset of hand-camera frames to this folder");
  s->add_option("--record", o->record,
                "write each vehicle's hand camera to this folder as a video (UAV_hand.avi) with its calibration "
                "(UAV_hand.yaml) and each frame's truth (UAV_hand.truth.jsonl), at the dataset's rate");
  s->add_option("--camera-uav", o->camera_uav, "--dataset and --record: this vehicle's hand camera only");
  s->add_option("--record-codec", o->record_codec, "ffv1 (lossless) or mjpg (Motion JPEG at quality 95)")
      ->capture_default_str()
      ->check(CLI::IsMember({"ffv1", "mjpg"}));
  s->add_option("--dataset-every", o->dataset_every,
                "seconds between dataset frames (default: the hand camera's frame interval; perception eval "
                "refuses frames farther apart than its trackers span)")
      ->check(SecondsCheck(3600, "a frame interval"));
  s->add_option("--export-mjcf", o->export_mjcf, "write the world as MJCF (with --duration 0: and stop)");
  s->add_option("--gl", o->gl, "headless OpenGL: auto, egl or osmesa")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "egl", "osmesa"}));
  s->add_flag("--json", o->json, "print a JSON summary on stdout");
  s->add_option("--seed", o->seed, "override the scenario's seed")->check(SeedCheck());
  s->add_flag("--randomize", o->randomize, "draw the scenario around the file from the seed, as campaigns do");
  AddServeOptions(s, *o);
  s->callback([o, s] {
    o->duration_set = s->count("--duration") > 0;
    RunSim(*o);
  });
}

}  // namespace interceptor
