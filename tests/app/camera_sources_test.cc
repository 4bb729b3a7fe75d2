#include "app/camera_sources.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace interceptor {
namespace {

using sim::CameraKind;

TEST(CameraSourcesTest, EntriesSplitOnlyWhereTheNextCameraBegins) {
  const auto m = ParseCameraList(
      "hand=tcpclientsrc host=127.0.0.1 port=5600 ! matroskademux ! videoconvert ! video/x-raw,format=BGR ! appsink,"
      "down=/dev/video2",
      "--camera");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m.at(CameraKind::kHand),
            "tcpclientsrc host=127.0.0.1 port=5600 ! matroskademux ! videoconvert ! video/x-raw,format=BGR ! appsink");
  EXPECT_EQ(m.at(CameraKind::kDown), "/dev/video2");
  EXPECT_EQ(ParseCameraList("gimbal=rtsp://127.0.0.1:8554/g", "--camera").at(CameraKind::kGimbal),
            "rtsp://127.0.0.1:8554/g");
  EXPECT_TRUE(ParseCameraList("", "--camera").empty());
}

TEST(CameraSourcesTest, AnUnknownEmptyOrRepeatedCameraIsRefused) {
  EXPECT_THROW(ParseCameraList("tail=/dev/video0", "--camera"), InputError);
  EXPECT_THROW(ParseCameraList("hand=", "--camera"), InputError);
  EXPECT_THROW(ParseCameraList("hand=/dev/video0,hand=/dev/video1", "--camera"), InputError);
  EXPECT_THROW(ParseCameraList("/dev/video0", "--camera"), InputError);
}

TEST(CameraSourcesTest, ACameraWithoutAFileIsTheScenariosIdealOne) {
  const Scenario s;
  const auto cal = CalibrationsFor(s, {{CameraKind::kHand, "/dev/video0"}}, {});
  ASSERT_EQ(cal.size(), 1u);
  EXPECT_EQ(cal.at(CameraKind::kHand).K.width, s.cameras.hand.width);
  EXPECT_EQ(cal.at(CameraKind::kHand).K.height, s.cameras.hand.height);
  EXPECT_EQ(cal.at(CameraKind::kHand).distortion[0], 0);
  EXPECT_THROW(CalibrationsFor(s, {}, {{CameraKind::kDown, "down.yaml"}}), InputError) << "a file without a camera";
  EXPECT_THROW(CalibrationsFor(s, {{CameraKind::kDown, "/dev/video0"}}, {{CameraKind::kDown, "/nonexistent.yaml"}}),
               InputError);
}

}  // namespace
}  // namespace interceptor
