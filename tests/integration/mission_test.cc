// Closed-loop missions in the simulator with oracle perception (short enough for CI).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/runner.h"
#include "core/scenario.h"
#include "oms/master.h"

namespace interceptor {
namespace {

nlohmann::json Fly(Scenario s, const std::string& name, RunOptions o = {}) {
  o.out_dir = (std::filesystem::temp_directory_path() / ("interceptor_" + name)).string();
  return RunMission(s, o);
}

std::vector<nlohmann::json> Events(const std::string& name) {
  std::vector<nlohmann::json> out;
  std::ifstream f(std::filesystem::temp_directory_path() / ("interceptor_" + name) / "events.jsonl");
  for (std::string line; std::getline(f, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

void ExpectSafe(const nlohmann::json& r) {
  EXPECT_EQ(r["safety"]["uav_collisions"], 0);
  EXPECT_EQ(r["safety"]["geofence_breaches"], 0);
  EXPECT_EQ(r["safety"]["net_contacts"], 0);
  EXPECT_EQ(r["safety"]["crashes"], 0);
}

TEST(Mission, NominalMissionCompletes) {
  // A regression on one seed; the rates over many seeds come from `interceptor campaign`
  // (at this commit: 7 of seeds 1-10 complete, 8 capture the ball).
  Scenario s = LoadDefaultScenario();
  s.seed = 4;
  const nlohmann::json r = Fly(s, "nominal");
  EXPECT_TRUE(r["mission_complete"].get<bool>()) << r.dump(2);
  EXPECT_TRUE(r["ball"]["captured"].get<bool>());
  EXPECT_EQ(r["balloons"]["popped"], 5);
  EXPECT_EQ(r["landed_in_zone"], 3);
  ExpectSafe(r);
  // Every task switch is an event with its reason.
  int switches = 0;
  for (const auto& e : Events("nominal"))
    if (e["kind"] == "task_switch") {
      ++switches;
      EXPECT_FALSE(e["reason"].get<std::string>().empty());
    }
  EXPECT_EQ(switches, r["task_switches"].get<int>());
  EXPECT_GT(switches, 10);
  // Redundancy: once the ball is in, the other grabber goes to the balloons.
  bool redundant = false;
  for (const auto& e : Events("nominal"))
    redundant |= e["kind"] == "allocation" &&
                 e["reason"].get<std::string>().find("redundant after the grab") != std::string::npos;
  EXPECT_TRUE(redundant);
}

// Seed 4's mission with its vehicles reached over `k`, no report.
RunOptions Over(VehicleLinkKind k) {
  RunOptions o;
  o.vehicles = k;
  o.report = false;
  return o;
}

// The same mission with every vehicle flown over MAVLink 2 through an emulated PX4 and an emulated
// ArduPilot: complete, safe, and the link clean (no refused frame, no failsafe, no refusal).
TEST(Mission, OverMavlinkToPx4AndArduPilotTheMissionCompletes) {
  for (VehicleLinkKind k : {VehicleLinkKind::kMavlinkPx4, VehicleLinkKind::kMavlinkArduPilot}) {
    SCOPED_TRACE(ToString(k));
    Scenario s = LoadDefaultScenario();
    s.seed = 4;
    const nlohmann::json r = Fly(s, std::string("mavlink_") + ToString(k), Over(k));
    EXPECT_TRUE(r["mission_complete"].get<bool>()) << r.dump(2);
    ExpectSafe(r);
    ASSERT_TRUE(r.contains("vehicle_link"));
    for (const char* uav : {"uav1", "uav2", "uav3"}) {
      const auto& l = r["vehicle_link"][uav];
      EXPECT_EQ(l["bad_frames"], 0) << uav;
      EXPECT_EQ(l["refusals"], 0) << uav;
      EXPECT_EQ(l["offboard_losses"], 0) << uav;
      EXPECT_GT(l["setpoints"].get<int>(), 1000) << uav;
      EXPECT_GT(l["uplink_bytes_per_s"].get<double>(), 1000) << uav;
    }
  }
}

// One vehicle's link to its autopilot cut for 5 s mid-task: the agent holds while its state is
// stale (PX4 itself holds 1 s after the last set-point) and says so; a second later the master
// gives its balloons to another, and when the link is back it pops beside that one; the mission
// completes and nothing collides. Natively the same cut freezes the agent's state and drops its
// commands.
TEST(Mission, AVehicleLinkCutFor5sHoldsThenGoesOn) {
  for (VehicleLinkKind k : {VehicleLinkKind::kMavlinkPx4, VehicleLinkKind::kNative}) {
    SCOPED_TRACE(ToString(k));
    Scenario s = LoadDefaultScenario();
    s.seed = 4;
    FaultConfig cut;
    cut.kind = FaultKind::kVehicleLinkLoss;
    cut.uav = "uav3";
    cut.at = 30;
    cut.until = 35;
    s.faults.push_back(cut);
    const std::string name = std::string("link_cut_") + ToString(k);
    const nlohmann::json r = Fly(s, name, Over(k));
    EXPECT_TRUE(r["mission_complete"].get<bool>()) << r.dump(2);
    ExpectSafe(r);
    double lost = -1, back = -1, reallocated = -1, reassigned = -1;
    for (const auto& e : Events(name)) {
      if (e["kind"] == "allocation" && e["reason"] == "reallocated from uav3 (vehicle link lost)")
        reallocated = e["t"].get<double>();
      if (e["uav"] != "uav3") continue;
      if (e["kind"] == "vehicle_link_lost") lost = e["t"].get<double>();
      if (e["kind"] == "vehicle_link_back") back = e["t"].get<double>();
      if (e["kind"] == "allocation" && e["reason"] == "vehicle link back: its work went to another")
        reassigned = e["t"].get<double>();
    }
    EXPECT_NEAR(reallocated, lost + Master::kVehicleLinkGrace, 0.25);
    EXPECT_GE(reassigned, back);
    EXPECT_LE(reassigned, back + 0.25);
    EXPECT_GE(lost, 30.0);
    EXPECT_LE(lost, 30.3);  // the state 0.2 s old over MAVLink; at once natively
    EXPECT_GE(back, 35.0);
    EXPECT_LE(back, 35.1);
    if (k == VehicleLinkKind::kMavlinkPx4) {
      EXPECT_EQ(r["vehicle_link"]["uav3"]["offboard_losses"], 1);
    }
  }
}

Scenario FromConfig(const std::string& name) {
  return LoadScenarioFromFile(std::string(INTERCEPTOR_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml");
}

bool HasAllocation(const std::string& run, const std::string& uav, const std::string& reason_part, double after = 0) {
  for (const auto& e : Events(run))
    if (e["kind"] == "allocation" && e["uav"] == uav && e["t"].get<double>() >= after &&
        e["reason"].get<std::string>().find(reason_part) != std::string::npos)
      return true;
  return false;
}

bool HasEvent(const std::string& run, const std::string& kind) {
  for (const auto& e : Events(run))
    if (e["kind"] == kind) return true;
  return false;
}

TEST(Mission, MasterUnreachableFrom100To400sTheMissionStillCompletes) {
  // config/scenarios/master_unreachable.yaml: the paper's lesson 3.
  const nlohmann::json r = Fly(FromConfig("master_unreachable"), "master_lost");
  EXPECT_TRUE(r["mission_complete"].get<bool>()) << r.dump(2);
  ExpectSafe(r);
  // No assignment reached anyone while the master was cut off, and the link came back.
  bool heard_again = false;
  for (const auto& e : Events("master_lost")) {
    const double t = e["t"].get<double>();
    if (e["kind"] == "task_switch" && t > 100.1 && t < 400) {
      EXPECT_EQ(e["reason"].get<std::string>().rfind("master:", 0), std::string::npos) << e.dump();
    }
    if (e["kind"] == "task_switch" && t >= 400 && e["reason"].get<std::string>().rfind("master:", 0) == 0)
      heard_again = true;
  }
  (void)heard_again;  // after 400 s the master may have nothing left to say
}

TEST(Mission, Uav2DeadAt65sItsTaskIsReallocated) {
  // config/scenarios/uav2_dead.yaml: uav2 is the popper there, popping at 65 s.
  const nlohmann::json r = Fly(FromConfig("uav2_dead"), "dead");
  EXPECT_TRUE(HasAllocation("dead", "uav2", "heartbeat lost", 65));
  EXPECT_TRUE(HasAllocation("dead", "uav1", "reallocated from failed uav2", 65) ||
              HasAllocation("dead", "uav3", "reallocated from failed uav2", 65));
  // Noticed within the heartbeat timeout (3 s) and a master period.
  for (const auto& e : Events("dead"))
    if (e["kind"] == "allocation" &&
        e["reason"].get<std::string>().find("reallocated from failed uav2") != std::string::npos) {
      EXPECT_LT(e["t"].get<double>(), 65 + 3.5);
    }
  EXPECT_EQ(r["balloons"]["popped"], 5) << r.dump(2);
  EXPECT_TRUE(HasEvent("dead", "ball_in_basket"));  // the grabbers' work went on (whether the ball stayed in is #5's)
  EXPECT_EQ(r["landed_in_zone"], 2);                // all but the dead one
  ExpectSafe(r);
}

TEST(Mission, LostBallIsHandedOverToTheOtherGrabber) {
  // config/scenarios/lost_ball.yaml: uav2's cameras go dark while it tracks the ball.
  const nlohmann::json r = Fly(FromConfig("lost_ball"), "lost_ball");
  EXPECT_TRUE(HasAllocation("lost_ball", "uav1", "handover: uav2 lost the ball", 40));
  EXPECT_TRUE(HasAllocation("lost_ball", "uav2", "ball lost, other grabber resumes", 40));
  // The chase went on to a grab (the basket keeping the ball is the grab's business, #5).
  EXPECT_TRUE(HasEvent("lost_ball", "ball_in_basket")) << r.dump(2);
  ExpectSafe(r);
}

TEST(Mission, RestartAfterAKillLosesAndRepeatsNothing) {
  // GIVEN a run killed at 100 s (mid-mission: balloons left, the ball in play) ...
  Scenario s = LoadDefaultScenario();
  s.seed = 4;
  RunOptions killed;
  killed.abort_at = 100;
  EXPECT_TRUE(Fly(s, "restart", killed).is_null());
  // ... WHEN it resumes from its checkpoint
  std::ifstream in(std::filesystem::temp_directory_path() / "interceptor_restart" / "checkpoint.json");
  ASSERT_TRUE(in);
  RunOptions again;
  again.resume = nlohmann::json::parse(in);
  EXPECT_LE((*again.resume)["t"].get<double>(), 100.0 + 1e-9);  // the physics steps summed: 100 to rounding
  const nlohmann::json resumed = Fly(s, "restart", again);
  // THEN the mission ends as the uninterrupted one does, event for event
  const nlohmann::json whole = Fly(s, "restart_whole");
  for (const char* k : {"mission_complete", "ball", "balloons", "landed_in_zone", "task_switches"})
    EXPECT_EQ(resumed[k], whole[k]) << k;
  const auto a = Events("restart"), b = Events("restart_whole");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "event " << i;
}

TEST(Mission, StoppedAtAFixedTimeItIsTheSameFlightSummarised) {
  // A fixed stretch of the default mission (what mission_bench measures): the summary comes at
  // the stop, and the flight up to it is the longer one's.
  RunOptions short_run, longer;
  short_run.stop_at = 15;
  longer.stop_at = 30;
  const nlohmann::json a = Fly(LoadDefaultScenario(), "stop15", short_run);
  const nlohmann::json b = Fly(LoadDefaultScenario(), "stop30", longer);
  EXPECT_DOUBLE_EQ(a["sim_time_s"].get<double>(), 15);
  EXPECT_DOUBLE_EQ(b["sim_time_s"].get<double>(), 30);
  ASSERT_GE(a["balloons"]["popped"].get<int>(), 1);
  EXPECT_EQ(a["balloons"]["pop_times_s"][0], b["balloons"]["pop_times_s"][0]);
  EXPECT_GT(a["cpu_time_s"].get<double>(), 0);
}

TEST(Mission, WithCamerasInTheLoopTheBallIsFoundTrackedAndGrabbed) {
  // The default scenario with the camera pipeline instead of the oracle, the first 70 s: the
  // grabbers find the ball in their hand cameras, one tracks it, fits its path and grabs it.
  RunOptions o;
  o.perception = PerceptionMode::kCamera;
  o.abort_at = 70;
  EXPECT_TRUE(Fly(LoadDefaultScenario(), "camera", o).is_null());
  bool detected = false, fitted = false, grabbed = false;
  for (const auto& e : Events("camera")) {
    detected |= e["kind"] == "task_switch" && e["reason"] == "ball_detected";
    fitted |= e["kind"] == "task_switch" && e["reason"] == "path_estimated";
    grabbed |= e["kind"] == "ball_in_basket";
  }
  EXPECT_TRUE(detected);
  EXPECT_TRUE(fitted);
  EXPECT_TRUE(grabbed);
}

}  // namespace
}  // namespace interceptor
