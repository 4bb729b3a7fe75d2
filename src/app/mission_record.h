// What a mission leaves behind, shared by the lockstep runner (`interceptor run`) and the
// distributed simulator (`interceptor sim --serve`): events.jsonl, telemetry.csv, the counts
// that make summary.json, the safety checks that need the truth (geo-fence breaches, separation)
// and the progress bar. The simulator side of the run: it reads the world and what the agents
// and the master said, and never drives anything.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/failure_taxonomy.h"
#include "app/mcap_record.h"
#include "core/file_io.h"
#include "msgs/messages.h"
#include "core/scenario.h"
#include "sim/world.h"

namespace interceptor {

// The lockstep's rates, in-process or distributed.
inline constexpr double kControlDt = 0.02;  // [s] 50 Hz agents
inline constexpr double kMasterDt = 0.2;    // [s] the master

// What a checkpoint says of a line log: its first `lines` lines, `bytes` long, with FNV-1a 64
// `digest` (absent in checkpoints that predate it: then only the line count is checked).
struct LineLogMark {
  long lines = -1;  // -1: not a resume
  std::optional<std::uint64_t> bytes, digest;
};

// A line-per-record file of the run folder. On a resume it keeps the lines the checkpoint
// counted (a killed process may have written more, or half a line) and appends after them,
// after checking that those lines are the ones the checkpoint saw (InputError otherwise: the
// folder was changed since); while the runner replays up to the checkpoint, lines are counted,
// not written. Every counted line goes into the running length and digest (mark()). A write the
// system refuses throws IoError (core/file_io.h).
class LineLog {
 public:
  void Open(const std::string& path, const LineLogMark& keep);
  void Write(const std::string& line);
  void Write(const nlohmann::json& j) { Write(j.dump() + "\n"); }
  void Flush() { file_.Flush(); }
  // The file finished: IoError if its last bytes could not be written.
  void Close() { file_.Close(); }
  long lines() const { return lines_; }
  LineLogMark mark() const { return {lines_, bytes_, digest_}; }
  bool open() const { return file_.is_open(); }

 private:
  OutFile file_;
  long lines_ = 0;
  long suppress_ = 0;
  std::uint64_t bytes_ = 0;
  std::uint64_t digest_ = 0xcbf29ce484222325ULL;  // FNV-1a 64's offset basis
};

class MissionRecord {
 public:
  // out_dir empty: nothing is written. Marks with lines >= 0: a resume (see LineLog). `mcap`:
  // run.mcap beside the line logs, written whole on a resume too (the replay passes every step).
  MissionRecord(const Scenario& s, const std::string& out_dir, const LineLogMark& keep_events = {},
                const LineLogMark& keep_telemetry = {}, bool mcap = true);

  // The simulator's events of this step (grabs, pops, landings, contacts).
  void OnSimEvents(const sim::World& world, const std::vector<sim::SimEvent>& events);
  // An agent's task switch, and its other events (path fits, detections, ...).
  void OnTaskSwitch(double t, const std::string& uav, TaskKind from, TaskKind to, const std::string& reason);
  void OnAgentEvent(double t, const std::string& uav, MissionEvent event, const std::string& detail = "");
  void OnAllocation(double t, const std::string& uav, TaskKind task, const std::string& reason);
  void Write(const nlohmann::json& event) { Emit(event); }
  // run.mcap's camera frames (app/mcap_record.h): whether one is wanted now, and the frame.
  bool WantsFrame(const std::string& uav, const std::string& camera, double t) const {
    return mcap_ && mcap_->FrameDue(uav, camera, t);
  }
  void OnCameraFrame(const Detections& d, const cv::Mat& bgr) {
    if (mcap_) mcap_->OnCameraFrame(d, bgr);
  }
  // Once per control step, after the agents: breaches, separation, telemetry, progress.
  void OnStep(const sim::World& world, bool progress);
  // Everyone who flew is down again (or dead), and the agents say they are idle.
  bool AllDown(const sim::World& world, const std::map<std::string, TaskKind>& tasks) const;

  // summary.json without what only the caller knows (camera timings, bus counts, allocations).
  // `beliefs`: every agent's balloon records at the end, which tell why a balloon still stands
  // (absent where the agents run in their own processes).
  nlohmann::json Summary(const sim::World& world, const std::string& perception, const std::string& guidance,
                         const std::optional<std::vector<BalloonBelief>>& beliefs = std::nullopt) const;
  void Flush() {
    events_.Flush();
    telemetry_.Flush();
  }
  void Close() {
    events_.Close();
    telemetry_.Close();
    if (mcap_) mcap_->Close();
  }
  // run.mcap's camera frames, kept for the report's replay (none without run.mcap).
  std::vector<CameraStill> stills() const { return mcap_ ? mcap_->stills() : std::vector<CameraStill>{}; }
  long event_lines() const { return events_.lines(); }
  long telemetry_lines() const { return telemetry_.lines(); }
  LineLogMark events_mark() const { return events_.mark(); }
  LineLogMark telemetry_mark() const { return telemetry_.mark(); }
  int popped() const { return popped_; }
  bool captured() const { return captured_; }
  int task_switches() const { return switches_; }
  double wall_s() const;
  // The process's CPU time since the record began [s].
  double cpu_s() const;
  void EndProgress(bool progress) const;

 private:
  struct BallTouch {
    std::string part;
    double off_axis_m = 0;
  };
  struct Uav {
    bool took_off = false, landed = false, landed_in_zone = false, breaching = false;
    TaskKind task = TaskKind::kIdle;
    std::optional<BallTouch> last_ball_contact;  // its latest touch of the hanging ball
  };
  void Emit(const nlohmann::json& event);  // to events.jsonl and run.mcap
  void OnBallTouch(const sim::World& world, const sim::SimEvent& e, nlohmann::json& j);
  void OnBallReleased(const sim::SimEvent& e, double off_axis_m);
  void CheckTimeFailsafe(double t);
  std::string Phase() const;
  void PrintProgress(double t);
  nlohmann::json FailuresJson(const sim::World& world, const std::optional<std::vector<BalloonBelief>>& beliefs,
                              const std::string& guidance, bool complete) const;
  const Scenario& s_;
  LineLog events_, telemetry_;
  std::unique_ptr<McapRecord> mcap_;
  std::map<std::string, Uav> uavs_;
  int collisions_ = 0, net_contacts_ = 0, crashes_ = 0, breaches_ = 0, switches_ = 0, popped_ = 0;
  bool captured_ = false, dropped_after_grab_ = false, ever_grabbed_ = false;
  bool ball_found_ = false, path_fitted_ = false;
  // The link's release by a vehicle's touch: a grab when that vehicle keeps the ball, else a
  // knock-off (its part and offset are those of the touch that released it).
  nlohmann::json release_;
  // The vehicles still at work when the mission-time fail-safe sent everyone home.
  std::vector<std::string> at_work_at_failsafe_;
  bool failsafe_checked_ = false;
  double capture_t_ = -1;
  std::string captured_by_;
  std::vector<double> pop_times_;
  nlohmann::json contacts_ = nlohmann::json::array();  // the hanging ball's contacts with the vehicles
  double min_sep_ = 1e9;
  std::optional<double> last_tel_;  // [s] simulated, the last telemetry row
  double last_progress_wall_ = -1;
  std::chrono::steady_clock::time_point wall0_;
  double cpu0_s_ = 0;
};

}  // namespace interceptor
