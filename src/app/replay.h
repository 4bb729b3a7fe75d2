// The record of a run that report.html's 3D replay plays (app/report/replay.js): the arena, the
// balloons and when each burst, every vehicle's track with its task and the time it died, the
// target's and the ball's tracks, the fitted figure-eights, the events and the recorded camera
// frames, as one JSON document built from the run folder's telemetry.csv and events.jsonl.
// Colours come from app/palette.h, as in the MCAP scene and the plots
// (tests/app/replay_test.cc).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/frames.h"
#include "core/scenario.h"

namespace interceptor {

struct FittedPath {
  std::string uav;
  std::vector<Vec3> points_W;    // the fitted curve, sampled
  std::vector<Vec3> measured_W;  // the ball positions it was fitted to
  double rms = 0;                // [m]
};

// A camera frame as recorded into run.mcap (JPEG bytes).
struct CameraStill {
  std::string uav, camera;
  double t = 0;  // [s] capture time
  std::string jpeg;
};

// One line of telemetry.csv.
struct TelemetrySample {
  double t = 0;
  Vec3 p_W = Vec3::Zero();
  Vec3 v_W = Vec3::Zero();
  double yaw = 0;    // [rad] in W
  std::string task;  // empty for the target and the ball
};
// telemetry.csv by id (each vehicle, "target", "ball"), in time order. Lines that do not parse
// are skipped (a run cut short ends in a partial line).
std::map<std::string, std::vector<TelemetrySample>> ReadTelemetry(const std::string& path);
// events.jsonl, one object a line (lines that are not JSON objects skipped).
std::vector<nlohmann::json> ReadEvents(const std::string& path);

// When each vehicle died (a "fault" event whose fault is "dead", or a crash): its last moment
// as a working vehicle, by id.
std::map<std::string, double> DeathTimes(const std::vector<nlohmann::json>& events);

// Each balloon's centre in W (on its pole, in scenario order), and when each burst (the first
// "balloon_burst" of its index; none for one still standing).
std::vector<Vec3> BalloonsW(const Scenario& s);
std::vector<std::optional<double>> BurstTimes(const std::vector<nlohmann::json>& events, std::size_t balloons);
// The arena's floor outline in W, closed (five corners, the first again).
std::vector<Vec3> ArenaOutlineW(const Scenario& s);

struct ReplayInputs {
  const Scenario& scenario;
  const std::map<std::string, std::vector<TelemetrySample>>& telemetry;
  const std::vector<nlohmann::json>& events;
  const std::vector<FittedPath>& fits;
  const std::vector<CameraStill>& stills;
};
nlohmann::json ReplayData(const ReplayInputs& in);

}  // namespace interceptor
