#include "perception/ball_detector.h"

#include <gtest/gtest.h>

#include "perception/pipeline.h"
#include "synthetic.h"

namespace interceptor::perception {
namespace {

using testing::DrawDisc;
using testing::DrawDrone;

const CameraIntrinsics kK = CameraIntrinsics::FromHorizontalFov(1280, 720, 70 * std::numbers::pi / 180);
constexpr double kDt = 1.0 / 30;

// A drone at range d [m] with the ball hanging the tether below it, as the camera sees them.
struct Scene {
  double range = 10;
  cv::Point2d drone{400, 200};
  double r() const { return kK.fx * 0.05 / range; }
  double w() const { return kK.fx * 0.5 / range; }
  double L() const { return kK.fx * 1.45 / range; }
  cv::Point2d ball() const { return drone + cv::Point2d(0, L()); }
};

class BallPipelineTest : public ::testing::Test {
 protected:
  ColorModel ball_model_ = testing::BallModel();
  ColorModel balloon_model_ = testing::BalloonModel();
  CameraPipeline MakePipeline() {
    PipelineOptions o;
    o.balloons = false;
    return CameraPipeline(o, ball_model_, balloon_model_, std::make_unique<ClassicalUavDetector>());
  }
  FrameInfo Info(int k) {
    FrameInfo f;
    f.uav = "uav1";
    f.camera = "hand";
    f.t_capture = k * kDt;
    f.K = kK;
    return f;
  }
  static const Detection* Ball(const Detections& d) {
    for (const Detection& x : d.items)
      if (x.cls == DetectionClass::kBall) return &x;
    return nullptr;
  }
};

TEST_F(BallPipelineTest, SearchFindsTheBallUnderItsDroneThenTracksIt) {
  CameraPipeline p = MakePipeline();
  Scene s;
  int found = 0;
  std::vector<BallPhase> phases;
  for (int k = 0; k < 40; ++k) {
    s.drone.x = 400 + 6 * k;
    cv::Mat img = testing::Background();
    DrawDrone(img, s.drone, s.w());
    DrawDisc(img, s.ball(), s.r(), testing::kYellow);
    const Detections d = p.Process(img, Info(k));
    if (const Detection* b = Ball(d)) {
      ++found;
      phases.push_back(b->phase);
      EXPECT_NEAR(b->center_px.x(), s.ball().x, 0.3);
      EXPECT_NEAR(b->center_px.y(), s.ball().y, 0.3);
      EXPECT_NEAR(b->range, 10.0, 0.6);  // from the known diameter
      EXPECT_NEAR(b->los_C.norm(), 1.0, 1e-9);
      EXPECT_GT(b->confidence, 0.5);
    }
  }
  // Found from the frame after the drone's track is confirmed (the flow needs a previous frame).
  EXPECT_GE(found, 36);
  ASSERT_FALSE(phases.empty());
  EXPECT_EQ(phases.front(), BallPhase::kSearch);
  EXPECT_EQ(phases.back(), BallPhase::kTrack);
  EXPECT_GE(p.ball().target_uav(), 1);
}

TEST_F(BallPipelineTest, AYellowBlobAwayFromAnyDroneIsNotTheBall) {
  CameraPipeline p = MakePipeline();
  Scene s;
  for (int k = 0; k < 20; ++k) {
    cv::Mat img = testing::Background();
    DrawDrone(img, s.drone, s.w());
    DrawDisc(img, s.drone + cv::Point2d(300, 40), s.r(), testing::kYellow);       // beside, not below
    DrawDisc(img, s.drone + cv::Point2d(0, 3 * s.L()), s.r(), testing::kYellow);  // far too low for its size
    EXPECT_EQ(Ball(p.Process(img, Info(k))), nullptr) << "frame " << k;
  }
}

TEST_F(BallPipelineTest, AStaticDistractorUnderAMovingDroneIsRejectedByTheFlow) {
  // GIVEN a yellow disc fixed on the sand and a drone flying over it at the tether's height
  CameraPipeline p = MakePipeline();
  Scene s;
  s.drone = {300, 430 - s.L()};
  const cv::Point2d fixed(520, 430);
  int found = 0;
  for (int k = 0; k < 40; ++k) {
    s.drone.x = 300 + 12 * k;
    cv::Mat img = testing::Background(1280, 720, 300);
    DrawDrone(img, s.drone, s.w());
    DrawDisc(img, fixed, s.r(), testing::kYellow);
    found += Ball(p.Process(img, Info(k))) != nullptr;
  }
  // THEN it never becomes the ball: it moves with the ground, not with the drone
  EXPECT_EQ(found, 0);
}

TEST_F(BallPipelineTest, TheGrabPhaseFollowsTheBallOnceTheDroneLeavesTheFrame) {
  CameraPipeline p = MakePipeline();
  Scene s;
  s.drone = {640, 200};
  std::vector<BallPhase> phases;
  for (int k = 0; k < 50; ++k) {
    // Closing in: the scene grows, and from frame 25 the drone is above the frame.
    s.range = 10 - 0.15 * k;
    s.drone.y = 300 - s.L();
    cv::Mat img = testing::Background(1280, 720, 650);
    if (s.drone.y - s.w() * 0.2 > 0) DrawDrone(img, s.drone, s.w());
    DrawDisc(img, s.ball(), s.r(), testing::kYellow);
    const Detections d = p.Process(img, Info(k));
    if (const Detection* b = Ball(d)) {
      phases.push_back(b->phase);
      EXPECT_NEAR(b->range, s.range, 0.08 * s.range);
    }
  }
  ASSERT_GE(phases.size(), 40u);
  EXPECT_EQ(phases.back(), BallPhase::kGrab);
  EXPECT_NE(std::find(phases.begin(), phases.end(), BallPhase::kTrack), phases.end());
}

TEST(BallDetector, BlobsMeasureDiscsToASubpixel) {
  cv::Mat mask(60, 60, CV_8UC1, cv::Scalar(0));
  cv::Mat img(60, 60, CV_8UC3, cv::Scalar(0, 0, 0));
  DrawDisc(img, {30.3, 27.8}, 6.0, cv::Scalar(255, 255, 255));
  cv::cvtColor(img, mask, cv::COLOR_BGR2GRAY);
  const auto blobs = BallDetector::Blobs(mask, {100, 200}, 3);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_NEAR(blobs[0].center_px.x(), 130.3, 0.1);
  EXPECT_NEAR(blobs[0].center_px.y(), 227.8, 0.1);
  EXPECT_NEAR(blobs[0].radius_px, 6.0, 0.15);
  EXPECT_GT(blobs[0].circularity, 0.8);
}

}  // namespace
}  // namespace interceptor::perception
