// The lockstep runner (docs/architecture.md): one whole mission, the simulator, the agents, the
// master and the in-process bus wired together, ticking in simulated time.
//
//   SimLockstep::Advance(dt) -> percepts per UAV (SimLockstep::Sense: oracle or camera)
//   -> agent.step per UAV -> master.step (0.2 s) -> bus delivery (latency, loss, partitions from the scenario's comm_loss faults) -> events
//
// It writes the run folder (summary.json, events.jsonl, telemetry.csv) and returns the summary.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "app/perception_mode.h"
#include "app/vehicle_link.h"
#include "core/scenario.h"
#include "mission/mission_config.h"

namespace interceptor {

struct RunOptions {
  std::string out_dir;  // empty: write nothing
  PerceptionMode perception = PerceptionMode::kOracle;
  std::string uav_model;  // camera mode: a YOLO model for the UAV detector (empty: classical)
  GrabStrategy strategy = GrabStrategy::kStandoff;
  bool adaptive_control = true;
  bool progress = false;      // a progress bar on stderr
  double bus_latency = 0.02;  // [s]
  double bus_loss = 0.0;
  // How the agents reach their vehicles (app/vehicle_link.h): natively, or over MAVLink to an
  // emulated PX4 or ArduPilot.
  VehicleLinkKind vehicles = VehicleLinkKind::kNative;
  bool stop_when_done = true;  // end once everyone is down after the work
  bool report = true;          // plots/*.png and report.html (campaigns turn it off)
  bool mcap = true;            // run.mcap (app/mcap_record.h)
  // Restart after a kill: the run folder's checkpoint.json (written every checkpoint_every
  // simulated seconds). The run is deterministic, so the runner replays it to the checkpoint
  // without writing, checks each agent's mission state against the saved one, and appends to
  // events.jsonl and telemetry.csv from there: nothing lost, nothing repeated.
  std::optional<nlohmann::json> resume;
  double checkpoint_every = 10;  // [s] simulated
  double abort_at = -1;          // [s] stop dead here, as a kill would (tests); returns null
  // [s] end the mission here, summary and all, as if its time were up (a benchmark's fixed
  // stretch of the real mission: a shorter scenario duration would move its fail-safes too).
  double stop_at = -1;
  // Set (by a signal handler) to stop at the next tick: the checkpoint, the summary (with
  // "interrupted": the simulated time) and the report are written as at the end.
  const std::atomic<bool>* interrupt = nullptr;
};

// A run folder's checkpoint.json: the scenario as it was resolved and the options it flew
// with (perception, UAV model, guidance, adaptive control, vehicles), and the checkpoint
// itself. InputError when the folder has none or it is not one.
struct RecordedRun {
  Scenario scenario;
  RunOptions options;
  nlohmann::json checkpoint;
};
RecordedRun LoadRecordedRun(const std::string& dir);

// InputError unless the scenario's duration leaves time to work before the landing reserve
// (MissionConfig::land_reserve: everyone lands that long before the end): a shorter one would
// never take off. `who` names the command; a mission is ended early with RunOptions::stop_at.
void CheckDurationLeavesWork(const Scenario& s, const std::string& who);

// Runs the scenario; throws InputError for options it cannot honour.
nlohmann::json RunMission(const Scenario& scenario, const RunOptions& options);

// The summary a person reads at the end of a run (stdout).
void PrintRunSummary(const Scenario& s, const nlohmann::json& summary, const std::string& out_dir);

}  // namespace interceptor
