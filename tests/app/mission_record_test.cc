#include "app/mission_record.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace interceptor {
namespace {

// Times go into the record as the clock keeps them, to the microsecond: 0.1 + 0.2 is written
// 0.3, not 0.30000000000000004, and a step sum of 54.64400000002082 s as 54.644.
TEST(MissionRecord, WritesTimesToTheMicrosecond) {
  const auto dir = std::filesystem::temp_directory_path() / "interceptor_mission_record_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Scenario s = LoadDefaultScenario();
  {
    MissionRecord record(s, dir.string());
    record.OnAgentEvent(0.1 + 0.2, "uav1", MissionEvent::kBallDetected);
    record.OnTaskSwitch(54.64400000002082, "uav1", TaskKind::kTrack, TaskKind::kGrab, "path_estimated");
    record.Flush();
  }
  std::ifstream in(dir / "events.jsonl");
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_NE(first.find("\"t\":0.3,"), std::string::npos) << first;
  EXPECT_NE(second.find("\"t\":54.644,"), std::string::npos) << second;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interceptor
