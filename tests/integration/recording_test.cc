// Perception on a recorded flight: `interceptor sim --record` writes 20 s of each vehicle's hand
// camera as a lossless video (FFV1) with its calibration and truth, from the same frames as a
// labelled dataset (`--dataset`); `interceptor perception run` on uav1's recording gives the figures
// `perception eval` gives on its live frames, exactly (the codec loses nothing). The binary runs as
// a user runs it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void Shell(const std::string& cmd) { ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd; }

TEST(Recording, APlayedBackRecordingScoresAsItsLiveFramesDo) {
  const std::string dir = std::string(TEST_OUT_DIR) + "/recording";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string bin = INTERCEPTOR_BIN;
  // 24 s simulated, uav1's frames from 4 s on at 10 a second (the trackers' gap allows 0.1 s).
  Shell(bin + " sim --duration 24 --dataset-every 0.1 --camera-uav uav1 --dataset " + dir + "/dataset --record " + dir +
        "/rec --json > " + dir + "/sim.json");
  Shell(bin + " perception eval --dataset " + dir + "/dataset --json > " + dir + "/live.json");
  Shell(bin + " perception run --video " + dir + "/rec/uav1_hand.avi --calibration " + dir +
        "/rec/uav1_hand.yaml --truth " + dir + "/rec/uav1_hand.truth.jsonl --out " + dir + "/played > " + dir +
        "/played.json");
  const nlohmann::json a = nlohmann::json::parse(Slurp(dir + "/live.json"));
  const nlohmann::json run = nlohmann::json::parse(Slurp(dir + "/played.json"));
  const nlohmann::json& b = run["eval"];
  EXPECT_EQ(run["frames"].get<int>(), a["frames"].get<int>());
  EXPECT_GE(a["frames"].get<int>(), 195);  // 20 s at 10 a second
  for (const char* k : {"ball", "balloon", "uav"}) EXPECT_EQ(a[k], b[k]) << k;
  EXPECT_GT(a["ball"]["truth_frames_15m"].get<int>(), 50);  // the ball was in sight: the comparison says something
  // The run's other outputs: a detections line a frame and the annotated video.
  std::ifstream det(dir + "/played/detections.jsonl");
  int lines = 0;
  for (std::string line; std::getline(det, line);) ++lines;
  EXPECT_EQ(lines, a["frames"].get<int>());
  EXPECT_GT(std::filesystem::file_size(dir + "/played/annotated.avi"), 10000u);
  EXPECT_TRUE(std::filesystem::exists(dir + "/rec/uav1_hand.yaml"));
  if (!::testing::Test::HasFailure())  // 300 MB of frames and videos: kept only to look into a failure
    for (const char* sub : {"/dataset", "/rec", "/played"}) std::filesystem::remove_all(dir + sub);
}

}  // namespace
