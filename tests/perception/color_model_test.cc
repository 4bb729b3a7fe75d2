#include "perception/color_model.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "perception/pipeline.h"
#include "synthetic.h"

namespace interceptor::perception {
namespace {

using testing::kGreen;
using testing::kSand;
using testing::kSky;
using testing::kYellow;

TEST(ColorModel, SeparatesTheTargetFromItsBackground) {
  const ColorModel m = testing::BallModel();
  EXPECT_TRUE(m.IsTarget(cv::Vec3b(20, 215, 250)));
  EXPECT_TRUE(m.IsTarget(cv::Vec3b(12, 150, 180)));  // the shaded side
  EXPECT_FALSE(m.IsTarget(cv::Vec3b(235, 200, 150)));
  EXPECT_FALSE(m.IsTarget(cv::Vec3b(110, 140, 158)));
  EXPECT_FALSE(m.IsTarget(cv::Vec3b(40, 190, 26)));
}

TEST(ColorModel, TheTableAgreesWithTheMixtures) {
  const ColorModel m = testing::BallModel();
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> u(0, 255);
  int disagree = 0, n = 4000;
  for (int i = 0; i < n; ++i) {
    // Colours at the centre of a table cell, where the table was evaluated.
    const cv::Vec3b bgr(static_cast<uchar>((u(rng) & ~3) | 2), static_cast<uchar>((u(rng) & ~3) | 2),
                        static_cast<uchar>((u(rng) & ~3) | 2));
    cv::Mat one(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2])), hsv;
    cv::cvtColor(one, hsv, cv::COLOR_BGR2HSV);
    const cv::Vec3b h = hsv.at<cv::Vec3b>(0, 0);
    disagree += (m.LogRatio(cv::Vec3d(h[0], h[1], h[2])) > 0) != m.IsTarget(bgr);
  }
  EXPECT_EQ(disagree, 0);
}

TEST(ColorModel, RedAcrossTheHueWrapIsOneTarget) {
  // Red straddles OpenCV's hue 0/180: samples at hue 178..2 must fit one blob, not two halves.
  const cv::Scalar red(30, 20, 230);
  const ColorModel m = testing::TrainModel(red, {kSky, kSand, kGreen, kYellow});
  EXPECT_TRUE(m.IsTarget(cv::Vec3b(30, 20, 230)));
  EXPECT_TRUE(m.IsTarget(cv::Vec3b(40, 10, 225)));  // hue just below 180
  EXPECT_TRUE(m.IsTarget(cv::Vec3b(10, 30, 225)));  // hue just above 0
  // The mixture's mean hue sits at 90 after the shift, far from the wrap.
  for (const auto& mu : m.target().means) EXPECT_NEAR(mu[0], 90, 20);
}

TEST(ColorModel, SavesAndLoads) {
  const ColorModel m = testing::BallModel();
  const std::string path = (std::filesystem::temp_directory_path() / "interceptor_color_model_test.yml").string();
  m.Save(path);
  const ColorModel back = ColorModel::Load(path);
  for (int b = 2; b < 256; b += 24)
    for (int g = 2; g < 256; g += 24)
      for (int r = 2; r < 256; r += 24) {
        const cv::Vec3b c(static_cast<uchar>(b), static_cast<uchar>(g), static_cast<uchar>(r));
        EXPECT_EQ(m.IsTarget(c), back.IsTarget(c));
      }
  std::filesystem::remove(path);
  EXPECT_THROW(ColorModel::Load("/nonexistent/model.yml"), InputError);
}

TEST(ColorModel, TheShippedModelsLoad) {
  // config/models/*.yml, compiled in: the simulator's ball and balloon colours.
  EXPECT_EQ(DefaultBallColorModel().name(), "ball");
  EXPECT_EQ(DefaultBalloonColorModel().name(), "balloon");
  // The ball's yellow (lit, rgba 1 0.85 0) and the balloons' green are told apart.
  EXPECT_TRUE(DefaultBallColorModel().IsTarget(cv::Vec3b(0, 200, 236)));
  EXPECT_FALSE(DefaultBalloonColorModel().IsTarget(cv::Vec3b(0, 200, 236)));
  EXPECT_TRUE(DefaultBalloonColorModel().IsTarget(cv::Vec3b(35, 176, 23)));
  EXPECT_FALSE(DefaultBallColorModel().IsTarget(cv::Vec3b(35, 176, 23)));
}

}  // namespace
}  // namespace interceptor::perception
