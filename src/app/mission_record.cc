#include "app/mission_record.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "core/clock.h"
#include "core/error.h"
#include "mission/mission_config.h"

namespace interceptor {

namespace {
constexpr double kTelemetryDt = 0.1;     // [s] 10 Hz
constexpr double kVehicleHalf = 0.6;     // [m] breach: the vehicle's footprint leaves the arena
constexpr double kProgressEvery = 0.25;  // [s] wall time between progress-bar redraws
}  // namespace

namespace {
std::uint64_t Fnv1a(std::uint64_t h, const std::string& bytes) {
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}
}  // namespace

void LineLog::Open(const std::string& path, const LineLogMark& keep) {
  if (path.empty()) return;
  if (keep.lines < 0) {
    file_.Open(path, OutFile::Mode::kTruncate);
    return;
  }
  std::ifstream in(path);
  std::string kept, line;
  long n = 0;
  for (; n < keep.lines && std::getline(in, line); ++n) kept += line + "\n";
  in.close();
  const std::uint64_t digest = Fnv1a(0xcbf29ce484222325ULL, kept);
  if (n < keep.lines || (keep.bytes && *keep.bytes != kept.size()) || (keep.digest && *keep.digest != digest))
    throw InputError(path + ": not the file its checkpoint saw (" + std::to_string(n) + " of its " +
                     std::to_string(keep.lines) + " lines" + (n == keep.lines ? ", other contents" : "") +
                     "): the run folder was changed, it cannot resume");
  ReplaceFile(path, kept);  // whole or not at all: the checkpoint must still match it
  file_.Open(path, OutFile::Mode::kAppend);
  suppress_ = keep.lines;
}

void LineLog::Write(const std::string& line) {
  ++lines_;
  bytes_ += line.size();
  digest_ = Fnv1a(digest_, line);
  if (!file_.is_open()) return;
  if (lines_ <= suppress_) return;  // already on disk from before the restart
  file_.Write(line);
}

MissionRecord::MissionRecord(const Scenario& s, const std::string& out_dir, const LineLogMark& keep_events,
                             const LineLogMark& keep_telemetry, bool mcap)
    : s_(s), wall0_(std::chrono::steady_clock::now()), cpu0_s_(ProcessCpuSeconds()) {
  const auto path = [&](const char* name) { return out_dir.empty() ? std::string() : out_dir + "/" + name; };
  events_.Open(path("events.jsonl"), keep_events);
  telemetry_.Open(path("telemetry.csv"), keep_telemetry);
  if (mcap && !out_dir.empty()) mcap_ = std::make_unique<McapRecord>(s, path("run.mcap"));
  telemetry_.Write(std::string("t,id,x,y,z,vx,vy,vz,yaw,task\n"));
  for (const UavConfig& u : s.uavs) uavs_[u.id];
}

void MissionRecord::Emit(const nlohmann::json& event) {
  events_.Write(event);
  if (mcap_) mcap_->OnEvent(event);
}

double MissionRecord::wall_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
}

double MissionRecord::cpu_s() const { return ProcessCpuSeconds() - cpu0_s_; }

namespace {
// A simulator event's line: its time, vehicle and kind, and the fields its kind carries. A
// fault's kind is named for what it is ("fault": "dead", "camera_blackout"); the other party of
// a contact or collision is "other".
nlohmann::json SimEventJson(const sim::SimEvent& e) {
  nlohmann::json j = {{"t", OnTheClock(e.t)}, {"uav", e.uav}, {"kind", e.kind}};
  const bool fault = e.kind == "fault" || e.kind == "fault_cleared";
  if (!e.other.empty()) j[fault ? "fault" : "other"] = e.other;
  if (e.kind == "balloon_burst") j["balloon"] = e.index;
  if (e.kind == "landing") j["in_zone"] = e.in_zone;
  if (e.kind == "ball_released" || e.kind == "ball_dropped" || e.kind == "ball_contact") j["value"] = e.value;
  return j;
}
}  // namespace

void MissionRecord::OnSimEvents(const sim::World& world, const std::vector<sim::SimEvent>& events) {
  for (const sim::SimEvent& e : events) {
    nlohmann::json j = SimEventJson(e);
    if (e.kind == "balloon_burst") ++popped_, pop_times_.push_back(OnTheClock(e.t));
    if (e.kind == "landing")
      if (auto it = uavs_.find(e.uav); it != uavs_.end())
        it->second.landed = true, it->second.landed_in_zone = e.in_zone;
    if (e.kind == "takeoff")
      if (auto it = uavs_.find(e.uav); it != uavs_.end()) it->second.took_off = true, it->second.landed = false;
    if (e.kind == "ball_in_basket" && !captured_)
      captured_ = true, ever_grabbed_ = true, capture_t_ = e.t, captured_by_ = e.uav;
    // A ball that bounces out of the basket onto the ground was not caught after all.
    // (The ground under a landed basket touches the ball through it: that is no drop.)
    if (e.kind == "ball_dropped" && captured_ && !world.Truth().ball_in_basket)
      captured_ = false, dropped_after_grab_ = true;
    if (e.kind == "uav_collision") ++collisions_;
    if (e.kind == "net_contact") ++net_contacts_;
    if (e.kind == "crash") ++crashes_;
    if ((e.kind == "ball_released" || e.kind == "ball_contact") && !e.uav.empty()) OnBallTouch(world, e, j);
    if (e.kind == "ball_released" && e.uav.empty()) OnBallReleased(e, 0.0);  // no vehicle had touched it
    Emit(j);
  }
}

// The hanging ball against a vehicle, or released by its touch: where the ball was relative to
// the vehicle (body axes), and how far off the manipulator's axis, the basket's: the alignment
// the grab achieved, which sizes the gripper.
void MissionRecord::OnBallTouch(const sim::World& world, const sim::SimEvent& e, nlohmann::json& j) {
  const sim::BodyTruth& b = world.Truth().uavs.at(e.uav);
  const Vec3 rel = b.R_WB.transpose() * (world.Truth().ball.p_W - b.p_W);
  j["ball_in_body_m"] = {rel.x(), rel.y(), rel.z()};
  const double off_axis = std::hypot(rel.y(), rel.z() - s_.vehicle.arm_height);
  j["off_axis_m"] = off_axis;
  if (e.kind == "ball_released") {
    OnBallReleased(e, off_axis);
    return;
  }
  const std::string part = e.other.substr(e.other.rfind('/') + 1);
  contacts_.push_back({{"t", OnTheClock(e.t)}, {"uav", e.uav}, {"part", part}, {"off_axis_m", off_axis}});
  if (auto it = uavs_.find(e.uav); it != uavs_.end()) it->second.last_ball_contact = BallTouch{part, off_axis};
}

void MissionRecord::OnTaskSwitch(double t, const std::string& uav, TaskKind from, TaskKind to,
                                 const std::string& reason) {
  ++switches_;
  Emit({{"t", OnTheClock(t)},
        {"uav", uav},
        {"kind", "task_switch"},
        {"from", ToString(from)},
        {"to", ToString(to)},
        {"reason", reason}});
  if (auto it = uavs_.find(uav); it != uavs_.end()) it->second.task = to;
}

void MissionRecord::OnAgentEvent(double t, const std::string& uav, MissionEvent e, const std::string& detail) {
  // Take-off and landing are the simulator's events (with where it landed); the agent's say no more.
  ball_found_ |= e == MissionEvent::kBallDetected;
  path_fitted_ |= e == MissionEvent::kPathEstimated || e == MissionEvent::kPathFitGood;
  if (e == MissionEvent::kTakeoffDone || e == MissionEvent::kLanded) return;
  nlohmann::json j = {{"t", OnTheClock(t)}, {"uav", uav}, {"kind", ToString(e)}};
  if (!detail.empty()) j["detail"] = detail;
  Emit(j);
}

void MissionRecord::OnAllocation(double t, const std::string& uav, TaskKind task, const std::string& reason) {
  Emit({{"t", OnTheClock(t)}, {"uav", uav}, {"kind", "allocation"}, {"task", ToString(task)}, {"reason", reason}});
}

void MissionRecord::OnBallReleased(const sim::SimEvent& e, double off_axis_m) {
  release_ = {{"t", OnTheClock(e.t)}, {"uav", e.uav}, {"force_n", e.value}, {"off_axis_m", off_axis_m}};
  const auto it = uavs_.find(e.uav);
  const bool touched = it != uavs_.end() && it->second.last_ball_contact;
  release_["part"] = touched ? it->second.last_ball_contact->part : std::string("none");
  if (touched) release_["contact_off_axis_m"] = it->second.last_ball_contact->off_axis_m;
}

// The mission-time fail-safe lands everyone still at work (MissionConfig::land_reserve before
// the end); who that was tells which work made the mission late. Read one control step before
// the agents' own check fires, while their tasks still say what they were doing.
void MissionRecord::CheckTimeFailsafe(double t) {
  if (failsafe_checked_ || t + kControlDt <= s_.duration - MissionConfig().land_reserve) return;
  failsafe_checked_ = true;
  for (const auto& [id, u] : uavs_)
    if (u.took_off && !u.landed && u.task != TaskKind::kLand && u.task != TaskKind::kIdle)
      at_work_at_failsafe_.push_back(id + ":" + ToString(u.task));
}

void MissionRecord::OnStep(const sim::World& world, bool progress) {
  const double t = world.time();
  CheckTimeFailsafe(t);
  const Pose X_AW = s_.arena.X_WA().inverse();
  // Geo-fence breach: the footprint leaves the arena.
  for (auto& [id, u] : uavs_) {
    const Vec3 p_A = X_AW.apply(world.State(id).p_W);
    const bool outside = std::abs(p_A.x()) > s_.arena.size.x() / 2 - kVehicleHalf ||
                         std::abs(p_A.y()) > s_.arena.size.y() / 2 - kVehicleHalf || p_A.z() > s_.arena.size.z();
    if (outside && !u.breaching) {
      ++breaches_;
      Emit({{"t", OnTheClock(t)}, {"uav", id}, {"kind", "geofence_breach"}});
    }
    u.breaching = outside;
  }
  // Separation between airborne interceptors.
  for (auto i = uavs_.begin(); i != uavs_.end(); ++i)
    for (auto j = std::next(i); j != uavs_.end(); ++j) {
      const VehicleState a = world.State(i->first), b = world.State(j->first);
      if (a.airborne && b.airborne) min_sep_ = std::min(min_sep_, (a.p_W - b.p_W).norm());
    }
  if (telemetry_.open() && (!last_tel_ || t - *last_tel_ >= kTelemetryDt - 1e-9)) {
    last_tel_ = t;
    char line[256];
    const sim::GroundTruth& gt = world.Truth();
    for (const UavConfig& c : s_.uavs) {
      const VehicleState st = world.State(c.id);
      std::snprintf(line, sizeof line, "%.2f,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%s\n", t, c.id.c_str(), st.p_W.x(),
                    st.p_W.y(), st.p_W.z(), st.v_W.x(), st.v_W.y(), st.v_W.z(), st.yaw, ToString(uavs_.at(c.id).task));
      telemetry_.Write(std::string(line));
    }
    std::snprintf(line, sizeof line, "%.2f,target,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,0,-\n", t, gt.target.p_W.x(),
                  gt.target.p_W.y(), gt.target.p_W.z(), gt.target.v_W.x(), gt.target.v_W.y(), gt.target.v_W.z());
    telemetry_.Write(std::string(line));
    std::snprintf(line, sizeof line, "%.2f,ball,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,0,-\n", t, gt.ball.p_W.x(),
                  gt.ball.p_W.y(), gt.ball.p_W.z(), gt.ball.v_W.x(), gt.ball.v_W.y(), gt.ball.v_W.z());
    telemetry_.Write(std::string(line));
    if (mcap_) {
      std::map<std::string, TaskKind> tasks;
      for (const auto& [id, u] : uavs_) tasks[id] = u.task;
      mcap_->OnStep(world, tasks);
    }
  }
  if (progress) PrintProgress(t);
}

// Where the mission is: the ball, the balloons, then the landings.
std::string MissionRecord::Phase() const {
  const int total = static_cast<int>(s_.balloons.positions.size());
  int down = 0, flown = 0;
  for (const auto& [id, u] : uavs_) flown += u.took_off, down += u.took_off && u.landed;
  if (flown > 0 && down == flown && captured_ && popped_ >= total) return "all down";
  const char* ball = captured_      ? "ball caught"
                     : !ball_found_ ? "searching"
                     : path_fitted_ ? "ball's path fitted"
                                    : "ball found";
  std::string phase = std::string(ball) + ", " + std::to_string(popped_) + " of " + std::to_string(total) + " balloons";
  if (down > 0) phase += ", " + std::to_string(down) + " landed";
  return phase;
}

// On a terminal a bar over the mission's duration, redrawn; otherwise a line every 30 s of
// wall time with the mission's phase (missions end long before their duration).
void MissionRecord::PrintProgress(double t) {
  const double wall = wall_s();
  const bool tty = isatty(fileno(stderr));
  if (wall - last_progress_wall_ <= (tty ? kProgressEvery : 30.0)) return;
  last_progress_wall_ = wall;
  std::string tasks;
  for (const UavConfig& c : s_.uavs) tasks += " " + c.id + ":" + ToString(uavs_.at(c.id).task);
  if (!tty) {
    std::fprintf(stderr, "%6.0f s  %.1fx  %s;%s\n", t, t / std::max(wall, 1e-6), Phase().c_str(), tasks.c_str());
    return;
  }
  const int width = 30, filled = static_cast<int>(width * t / s_.duration);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(width, '-');
  std::fprintf(stderr, "\r[%s] %5.0f/%0.0f s %5.1fx %s;%s   ", bar.c_str(), t, s_.duration, t / std::max(wall, 1e-6),
               Phase().c_str(), tasks.c_str());
}

void MissionRecord::EndProgress(bool progress) const {
  if (progress) std::fprintf(stderr, "\n");
}

bool MissionRecord::AllDown(const sim::World& world, const std::map<std::string, TaskKind>& tasks) const {
  bool all_down = true;
  for (const auto& [id, u] : uavs_) {
    const VehicleState st = world.State(id);
    const auto it = tasks.find(id);
    const bool idle = it == tasks.end() || it->second == TaskKind::kIdle;
    all_down &= (u.took_off && u.landed && !st.airborne && idle) || st.dead;
  }
  return all_down;
}

// The failure taxonomy of this mission (see app/failure_taxonomy.h), with the knock-off's
// contact, why each standing balloon stands, and who was still at work at the time fail-safe.
nlohmann::json MissionRecord::FailuresJson(const sim::World& world,
                                           const std::optional<std::vector<BalloonBelief>>& beliefs,
                                           const std::string& guidance, bool complete) const {
  MissionFacts f;
  nlohmann::json j;
  f.ball_found = ball_found_;
  f.path_fitted = path_fitted_;
  f.needs_fit = guidance != ToString(GrabStrategy::kPursuit);
  f.captured = captured_;
  f.dropped_after_grab = dropped_after_grab_;
  f.knocked_off = !release_.is_null() && !(ever_grabbed_ && release_["uav"] == captured_by_);
  f.balloons_popped = popped_;
  f.balloons_total = static_cast<int>(s_.balloons.positions.size());
  j["landed_outside"] = nlohmann::json::array();
  j["not_landed"] = nlohmann::json::array();
  for (const auto& [id, u] : uavs_) {
    f.landed_outside += u.landed && !u.landed_in_zone;
    f.not_landed += !u.landed;
    if (u.landed && !u.landed_in_zone) j["landed_outside"].push_back(id);
    if (!u.landed) j["not_landed"].push_back(id);
  }
  f.safety_events = collisions_ + crashes_ + breaches_ + net_contacts_;
  j["failures"] = nlohmann::json::array();
  for (Failure x : Failures(f)) j["failures"].push_back(ToString(x));
  if (!complete && j["failures"].empty()) j["failures"].push_back("over_time");
  j["knocked_off"] = f.knocked_off ? release_ : nlohmann::json(nullptr);
  j["standing"] = nlohmann::json::array();
  const sim::GroundTruth& gt = world.Truth();
  for (size_t i = 0; i < gt.balloons_W.size(); ++i)
    if (!gt.balloon_popped[i])
      j["standing"].push_back({{"index", i}, {"why", ToString(WhyStanding(gt.balloons_W[i], beliefs))}});
  j["at_work_at_time_failsafe"] = at_work_at_failsafe_;
  return j;
}

nlohmann::json MissionRecord::Summary(const sim::World& world, const std::string& perception,
                                      const std::string& guidance,
                                      const std::optional<std::vector<BalloonBelief>>& beliefs) const {
  nlohmann::json summary;
  summary["scenario"] = s_.name;
  summary["seed"] = s_.seed;
  summary["perception"] = perception;
  summary["guidance"] = guidance;
  const double wall = wall_s();
  int landed_in_zone = 0;
  bool everyone_home = true;
  for (const auto& [id, u] : uavs_) {
    landed_in_zone += u.landed_in_zone;
    everyone_home &= u.landed_in_zone;
  }
  const int total_balloons = static_cast<int>(s_.balloons.positions.size());
  summary["sim_time_s"] = OnTheClock(world.time());
  summary["wall_time_s"] = wall;
  summary["real_time_factor"] = world.time() / std::max(wall, 1e-9);
  const double cpu = cpu_s();
  summary["cpu_time_s"] = cpu;
  summary["real_time_factor_cpu"] = world.time() / std::max(cpu, 1e-9);
  summary["ball"] = {{"captured", captured_},
                     {"capture_time_s", captured_ ? nlohmann::json(OnTheClock(capture_t_)) : nlohmann::json(nullptr)},
                     {"captured_by", captured_ ? nlohmann::json(captured_by_) : nlohmann::json(nullptr)},
                     {"target_speed_at_capture_mps", captured_ ? s_.target.SpeedAt(capture_t_) : 0.0},
                     {"dropped_after_grab", dropped_after_grab_},
                     {"contacts", contacts_}};
  summary["balloons"] = {{"total", total_balloons}, {"popped", popped_}, {"pop_times_s", pop_times_}};
  summary["landed_in_zone"] = landed_in_zone;
  summary["safety"] = {{"uav_collisions", collisions_},
                       {"geofence_breaches", breaches_},
                       {"net_contacts", net_contacts_},
                       {"crashes", crashes_},
                       {"min_separation_m", min_sep_ < 1e8 ? min_sep_ : 0.0}};
  summary["task_switches"] = switches_;
  summary["mission_complete"] = captured_ && popped_ >= total_balloons && everyone_home && collisions_ == 0 &&
                                crashes_ == 0 && net_contacts_ == 0 && world.time() <= s_.duration + 1e-6;
  const nlohmann::json why = FailuresJson(world, beliefs, guidance, summary["mission_complete"].get<bool>());
  summary["failures"] = why["failures"];
  summary["ball"]["knocked_off"] = why["knocked_off"];
  summary["ball"]["release"] = release_;
  summary["balloons"]["standing"] = why["standing"];
  summary["time_failsafe_at_work"] = why["at_work_at_time_failsafe"];
  summary["landed_outside"] = why["landed_outside"];
  summary["not_landed"] = why["not_landed"];
  return summary;
}

}  // namespace interceptor
