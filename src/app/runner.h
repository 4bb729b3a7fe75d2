// The lockstep runner of ARCHITECTURE.md: one whole mission, the simulator, the agents, the
// master and the in-process bus wired together, ticking in simulated time.
//
//   sim.advance(dt) -> percepts (oracle or camera) -> agent.step per UAV -> master.step (0.2 s)
//   -> bus delivery (latency, loss, partitions from the scenario's comm_loss faults) -> events
//
// It writes the run folder (summary.json, events.jsonl, telemetry.csv) and returns the summary.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/scenario.h"
#include "mission/mission_config.h"

namespace interceptor {

struct RunOptions {
  std::string out_dir;                  // empty: write nothing
  std::string perception = "oracle";    // oracle | camera
  GrabStrategy strategy = GrabStrategy::kStandoff;
  bool adaptive_control = true;
  bool progress = false;                // a progress bar on stderr
  double bus_latency = 0.02;            // [s]
  double bus_loss = 0.0;
  bool stop_when_done = true;           // end once everyone is down after the work
};

// Runs the scenario; throws InputError for options it cannot honour.
nlohmann::json RunMission(const Scenario& scenario, const RunOptions& options);

}  // namespace interceptor
