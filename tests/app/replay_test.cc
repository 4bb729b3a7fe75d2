#include "app/replay.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/palette.h"

namespace interceptor {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("replay_test_" + name)).string();
  std::ofstream(path) << text;
  return path;
}

// telemetry.csv by id in time order; a partial last line (a run cut short) is skipped.
TEST(Replay, ReadsTelemetryAndSkipsAPartialLine) {
  const std::string path = TempFile("t.csv",
                                    "t,id,x,y,z,vx,vy,vz,yaw,task\n"
                                    "0.1,uav1,1,2,3,0.1,0.2,0.3,0.5,takeoff\n"
                                    "0.1,target,4,5,6,0,0,0,0,\n"
                                    "0.2,uav1,1.5,2,3,0,0,0,0.5,track\n"
                                    "0.3,uav1,1.");
  const auto tel = ReadTelemetry(path);
  ASSERT_EQ(tel.size(), 2u);
  ASSERT_EQ(tel.at("uav1").size(), 2u);
  EXPECT_DOUBLE_EQ(tel.at("uav1")[1].p_W.x(), 1.5);
  EXPECT_EQ(tel.at("uav1")[1].task, "track");
  EXPECT_DOUBLE_EQ(tel.at("uav1")[0].v_W.z(), 0.3);
  EXPECT_EQ(tel.at("target")[0].task, "");
}

// A vehicle dies at its first "dead" fault or crash; other faults do not kill it.
TEST(Replay, DeathTimesAreTheFirstDeadFaultOrCrash) {
  const std::vector<nlohmann::json> events = {
      {{"t", 5.0}, {"kind", "fault"}, {"fault", "camera_blackout"}, {"uav", "uav1"}},
      {{"t", 7.0}, {"kind", "fault"}, {"fault", "dead"}, {"uav", "uav1"}},
      {{"t", 9.0}, {"kind", "crash"}, {"uav", "uav1"}},
      {{"t", 11.0}, {"kind", "crash"}, {"uav", "uav2"}}};
  const auto d = DeathTimes(events);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d.at("uav1"), 7.0);
  EXPECT_DOUBLE_EQ(d.at("uav2"), 11.0);
}

// The replay's record: each vehicle's track with its task index and colour from the palette,
// the balloon's burst time, the events without the many fits, the frames as data URIs.
TEST(Replay, RecordHoldsTracksBurstsEventsAndFrames) {
  Scenario s = LoadDefaultScenario();
  std::map<std::string, std::vector<TelemetrySample>> tel;
  TelemetrySample a;
  a.t = 1.0, a.p_W = {1.234, 2.345, 3.456}, a.yaw = 0.12345, a.task = "track";
  tel[s.uavs[0].id] = {a};
  a.task.clear();
  tel["target"] = {a};
  const std::vector<nlohmann::json> events = {
      {{"t", 2.0}, {"kind", "balloon_burst"}, {"balloon", 1}, {"uav", s.uavs[2].id}},
      {{"t", 2.5}, {"kind", "path_fit"}, {"uav", s.uavs[0].id}, {"detail", "x"}},
      {{"t", 3.0}, {"kind", "fault"}, {"fault", "dead"}, {"uav", s.uavs[0].id}}};
  const std::vector<FittedPath> fits;
  const std::vector<CameraStill> stills = {{s.uavs[0].id, "gimbal", 1.0, std::string("\xff\xd8\xff", 3)}};
  const nlohmann::json j = ReplayData({s, tel, events, fits, stills});
  ASSERT_EQ(j["vehicles"].size(), 1u);
  const auto& v = j["vehicles"][0];
  EXPECT_EQ(v["id"], s.uavs[0].id);
  EXPECT_EQ(v["color"], Hex(VehicleColor(0)));
  EXPECT_EQ(v["task"][0], static_cast<int>(TaskKind::kTrack));
  EXPECT_DOUBLE_EQ(v["p"][0].get<double>(), 1.23);
  EXPECT_DOUBLE_EQ(v["yaw"][0].get<double>(), 0.123);
  EXPECT_DOUBLE_EQ(v["dead_t"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["balloons"]["items"][1]["burst_t"].get<double>(), 2.0);
  EXPECT_TRUE(j["balloons"]["items"][0]["burst_t"].is_null());
  ASSERT_EQ(j["events"].size(), 2u);
  EXPECT_EQ(j["events"][0]["mark"], "pop");
  EXPECT_EQ(j["events"][1]["mark"], "fault");
  EXPECT_EQ(j["stills"][0]["src"], "data:image/jpeg;base64,/9j/");
  EXPECT_EQ(j["tasks"].size(), static_cast<std::size_t>(kLastTaskKind) + 1);
  EXPECT_TRUE(j["ball"].is_null());
  EXPECT_DOUBLE_EQ(j["tether_m"].get<double>(), s.target.ball.tether);
  EXPECT_DOUBLE_EQ(j["cameras"]["hand"]["hfov"].get<double>(), s.cameras.hand.hfov);
  EXPECT_DOUBLE_EQ(j["end_s"].get<double>(), 1.0);
}

}  // namespace
}  // namespace interceptor
