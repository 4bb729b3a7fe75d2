#include "app/plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace interceptor {
namespace {

std::string Temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("plot_test_" + name)).string();
}

// PNG's own header: 8 signature bytes, then IHDR's width and height (big-endian).
std::pair<int, int> PngSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  const auto be = [&](int at) { return (h[at] << 24) | (h[at + 1] << 16) | (h[at + 2] << 8) | h[at + 3]; };
  return {be(16), be(20)};
}

// A timeline with named rows, wide bars, time marks and an outside legend is written whole at
// the size asked for.
TEST(Plot, TimelineWithNamedRowsAndMarks) {
  LinePlot p{"tasks", "time [s]", "", {}, 800, 300, false, true, {"uav1", "uav2"}, {}};
  p.series.push_back({"track", {0, 10}, {1, 1}, {0, 0.45, 0.7}, false, 14});
  p.series.push_back({"grab", {10, 20}, {2, 2}, {0.84, 0.15, 0.16}, false, 14});
  p.marks.push_back({12, NAN, "ball caught", {0.8, 0, 0}});
  std::string error;
  const std::string path = Temp("timeline.png");
  ASSERT_TRUE(WriteLinePlotPng(p, path, &error)) << error;
  EXPECT_EQ(PngSize(path), std::make_pair(800, 300));
}

// A 3D view of tracks and marks, with a series of one point and one of none.
TEST(Plot, ThreeDimensionalTracks) {
  Plot3d p;
  p.title = "tracks";
  p.width_px = 640, p.height_px = 480;
  p.series.push_back({"uav1", {0, 10, 20}, {0, 5, 0}, {0, 8, 10}, {0, 0.45, 0.7}, false});
  p.series.push_back({"balloon", {3}, {4}, {1.5}, {0.85, 0.1, 0.5}, true});
  p.series.push_back({"nothing", {}, {}, {}, {0, 0, 0}, false});
  p.marks.push_back({10, 5, 8, "pop", {0.45, 0.25, 0.1}});
  std::string error;
  const std::string path = Temp("3d.png");
  ASSERT_TRUE(WritePlot3dPng(p, path, &error)) << error;
  EXPECT_EQ(PngSize(path), std::make_pair(640, 480));
}

// A plot into a folder that does not exist says so instead of leaving half a file.
TEST(Plot, UnwritablePathIsAnError) {
  LinePlot p{"t", "x", "y", {{"a", {0, 1}, {0, 1}, {0, 0, 0}, false, 1}}, 300, 200, false, false, {}, {}};
  std::string error;
  EXPECT_FALSE(WriteLinePlotPng(p, "/nonexistent-dir/p.png", &error));
  EXPECT_NE(error.find("/nonexistent-dir/p.png"), std::string::npos);
}

}  // namespace
}  // namespace interceptor
