#include "perception/balloon_detector.h"

#include <gtest/gtest.h>

#include "synthetic.h"

namespace interceptor::perception {
namespace {

const CameraIntrinsics kK = CameraIntrinsics::FromHorizontalFov(1280, 720, 70 * std::numbers::pi / 180);

TEST(BalloonDetector, TheMajorAxisCircleOfADisc) {
  cv::Mat img(80, 80, CV_8UC3, cv::Scalar(0, 0, 0)), mask;
  testing::DrawDisc(img, {40.2, 38.6}, 15.0, cv::Scalar(255, 255, 255));
  cv::cvtColor(img, mask, cv::COLOR_BGR2GRAY);
  Circle c;
  ASSERT_TRUE(BalloonDetector::CircleFromMajorAxis(mask, c));
  EXPECT_NEAR(c.center_px.x(), 40.2, 0.3);
  EXPECT_NEAR(c.center_px.y(), 38.6, 0.3);
  EXPECT_NEAR(c.radius_px, 15.0, 0.4);
}

TEST(BalloonDetector, TheBalloonOnItsPoleIn3DWithAStableId) {
  const ColorModel model = testing::BalloonModel();
  BalloonDetector det({}, model);
  for (const Vec3& p_C : {Vec3(1.0, -0.5, 20.0), Vec3(-2.0, 0.3, 12.0)}) {
    BalloonDetector fresh({}, model);
    const Vec2 c = *ProjectToPixel(kK, p_C);
    const double r = SphereRadiusPx(kK, 0.3, p_C.norm());
    std::optional<Detection> last;
    std::set<int> ids;
    for (int k = 0; k < 5; ++k) {
      cv::Mat img = testing::Background();
      cv::line(img, cv::Point(static_cast<int>(c.x()), static_cast<int>(c.y() + r)),
               cv::Point(static_cast<int>(c.x()), static_cast<int>(c.y() + 6 * r)), cv::Scalar(215, 215, 215),
               2);  // the pole
      testing::DrawDisc(img, {c.x(), c.y()}, r, testing::kGreen);
      for (const Detection& d : fresh.Update(img, kK, 0.1)) last = d, ids.insert(d.track_id);
    }
    ASSERT_TRUE(last.has_value());
    EXPECT_EQ(ids.size(), 1u);
    EXPECT_EQ(last->cls, DetectionClass::kBalloon);
    // THEN the position from the known diameter is within 4 % of the range (the edge correction is
    // measured on the renderer's frames, whose rasterisation differs from these ideal discs)
    EXPECT_LT((last->p_C() - p_C).norm(), 0.04 * p_C.norm()) << last->p_C().transpose();
  }
}

TEST(BalloonDetector, AYellowDiscIsNotABalloon) {
  const ColorModel model = testing::BalloonModel();
  BalloonDetector det({}, model);
  for (int k = 0; k < 5; ++k) {
    cv::Mat img = testing::Background();
    testing::DrawDisc(img, {600, 300}, 12, testing::kYellow);
    EXPECT_TRUE(det.Update(img, kK, 0.1).empty());
  }
}

// The downward camera 5 m above the ground, looking straight down (C's x is W's x).
Pose DownCameraAt5m() {
  Pose X_WC;
  X_WC.p = Vec3(0, 0, 5);
  X_WC.R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  return X_WC;
}

TEST(LandingPadDetector, TheZonesCentreOnTheGround) {
  // A 2.5 m marking (80 px at 5 m, f = 160 px), its centre 1 m east.
  const CameraIntrinsics K = CameraIntrinsics::FromHorizontalFov(320, 240, std::numbers::pi / 2);
  const Pose X_WC = DownCameraAt5m();
  cv::Mat img(240, 320, CV_8UC3, testing::kSand);
  const Vec2 c = *ProjectToPixel(K, X_WC.inverse().apply(Vec3(1, 0, 0)));
  cv::rectangle(img, cv::Rect(static_cast<int>(c.x()) - 40, static_cast<int>(c.y()) - 40, 80, 80),
                cv::Scalar(255, 255, 255), 3);
  LandingPadOptions o;
  o.size_m = Vec2(2.5, 2.5);
  LandingPadDetector pad(o);
  Detection d;
  ASSERT_TRUE(pad.Detect(img, K, X_WC, d));
  const Vec3 p_W = X_WC.apply(d.range * d.los_C);
  EXPECT_NEAR(p_W.x(), 1, 0.05);
  EXPECT_NEAR(p_W.y(), 0, 0.05);
  EXPECT_NEAR(p_W.z(), 0, 1e-9);
}

TEST(LandingPadDetector, SomethingWhiteOfAnotherSizeIsNotTheMarking) {
  // A pole seen slantwise (seed 1002 with cameras: a carrier 25 m from the zone took one for the
  // marking and landed 6 m off): a white stroke 1.5 m long, where the marking is 2.5 m or 10 m.
  const CameraIntrinsics K = CameraIntrinsics::FromHorizontalFov(320, 240, std::numbers::pi / 2);
  const Pose X_WC = DownCameraAt5m();
  cv::Mat img(240, 320, CV_8UC3, testing::kSand);
  cv::line(img, {140, 100}, {174, 134}, cv::Scalar(255, 255, 255), 4);
  for (const double side : {2.5, 10.0}) {
    LandingPadOptions o;
    o.size_m = Vec2(side, side);
    Detection d;
    EXPECT_FALSE(LandingPadDetector(o).Detect(img, K, X_WC, d)) << side;
  }
  // The same stroke at the marking's size is taken.
  LandingPadOptions o;
  o.size_m = Vec2(1.5, 1.5);
  Detection d;
  EXPECT_TRUE(LandingPadDetector(o).Detect(img, K, X_WC, d));
}

}  // namespace
}  // namespace interceptor::perception
