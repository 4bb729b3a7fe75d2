// Ties the simulator's cameras to the perception code's camera model: the ball projected with
// CameraIntrinsics lands within 1 px of the centre of the yellow blob in the rendered frame.
#include <gtest/gtest.h>

#include "core/camera_model.h"
#include "core/scenario.h"
#include "sim/oracle.h"
#include "sim/renderer.h"

namespace interceptor::sim {
namespace {

// Centroid of yellow pixels (the ball's colour, lit or shaded).
bool YellowCentroid(const Image& img, Vec2& c, int& count) {
  double sx = 0, sy = 0;
  count = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = &img.rgb[3 * (static_cast<size_t>(y) * img.width + x)];
      // Yellow in light and in shade: red and green well above blue, similar to each other.
      if (p[0] > 50 && p[1] > 40 && p[0] > 2 * p[2] + 30 && p[1] > 2 * p[2] + 20 && std::abs(p[0] - p[1]) < 70) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++count;
      }
    }
  if (count == 0) return false;
  c = Vec2(sx / count, sy / count);
  return true;
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Scenario s = LoadDefaultScenario();
    s.target.speed_schedule = {{900, 0.1}};
    world_ = std::make_unique<World>(s);
    world_->SetTargetFrozen(true);
    world_->Advance(1.0);
    std::string error;
    renderer_ = Renderer::Create(*world_, GlBackend::kAuto, &error);
    if (!renderer_) GTEST_SKIP() << "no headless GL here: " << error;
  }
  std::unique_ptr<World> world_;
  std::unique_ptr<Renderer> renderer_;
};

TEST_F(RenderTest, ProjectedBallMatchesTheRenderedBlob) {
  const Vec3 ball = world_->Truth().ball.p_W;
  // Several viewpoints: ahead, off to one side, above; all near the hand camera's axis.
  const Vec3 offsets[] = {Vec3(-4, 0.0, -0.1), Vec3(-3, 0.8, 0.3), Vec3(-6, -1.5, -0.6)};
  // Full resolution, and binned 2 x 2 (the balloon survey's read-out).
  for (const int binning : {1, 2})
    for (const Vec3& off : offsets) {
      world_->PlaceUav("uav1", ball + off, 0, true);
      world_->Advance(0.1);  // the arm slides out
      RenderedFrame f;
      renderer_->Render("uav1", CameraKind::kHand, f, binning);
      EXPECT_EQ(f.image.width, world_->Intrinsics(CameraKind::kHand).width / binning);
      const auto px = ProjectToPixel(f.K, f.X_WC.inverse().apply(world_->Truth().ball.p_W));
      ASSERT_TRUE(px.has_value());
      Vec2 blob;
      int count = 0;
      ASSERT_TRUE(YellowCentroid(f.image, blob, count))
          << "no yellow pixels from offset " << off.transpose() << " projected at " << px->transpose();
      EXPECT_GT(count, 10);
      EXPECT_LT((blob - *px).norm(), 1.0) << "blob " << blob.transpose() << " projected " << px->transpose();
      // The blob's area agrees with the apparent radius as well.
      const double r = SphereRadiusPx(f.K, 0.05, (f.X_WC.p - world_->Truth().ball.p_W).norm());
      EXPECT_NEAR(std::sqrt(count / 3.14159265), r, 0.15 * r + 1.0);
    }
}

TEST_F(RenderTest, FramesCarryCaptureTimePoseAndIntrinsics) {
  RenderedFrame f;
  renderer_->Render("uav2", CameraKind::kGimbal, f);
  EXPECT_DOUBLE_EQ(f.t_capture, world_->time());
  EXPECT_EQ(f.image.width, 640);
  EXPECT_EQ(f.image.height, 480);
  EXPECT_EQ(f.image.rgb.size(), 640u * 480u * 3u);
  EXPECT_NEAR((f.X_WC.p - world_->CameraPose("uav2", CameraKind::kGimbal).p).norm(), 0, 1e-12);
}

// The loader's largest camera (kMaxCameraPx on each side) renders: the offscreen buffer follows
// the scenario's cameras.
TEST(Render, TheLargestCameraTheLoaderAcceptsRenders) {
  Scenario s = LoadDefaultScenario();
  s.cameras.hand.width = s.cameras.hand.height = kMaxCameraPx;
  World world(s);
  world.Advance(0.1);
  std::string error;
  const std::unique_ptr<Renderer> r = Renderer::Create(world, GlBackend::kAuto, &error);
  ASSERT_TRUE(r) << error;
  RenderedFrame f;
  r->Render(world.uav_ids()[0], CameraKind::kHand, f);
  EXPECT_EQ(f.image.width, kMaxCameraPx);
  EXPECT_EQ(f.image.height, kMaxCameraPx);
  EXPECT_EQ(f.image.rgb.size(), 3u * kMaxCameraPx * kMaxCameraPx);
}

TEST(Oracle, SeesTheBallFromTheHandCameraAndNotThroughTheGround) {
  Scenario s = LoadDefaultScenario();
  s.target.speed_schedule = {{900, 0.1}};
  World w(s);
  w.SetTargetFrozen(true);
  w.Advance(1.0);
  const Vec3 ball = w.Truth().ball.p_W;
  w.PlaceUav("uav1", ball + Vec3(-5, 0, 0), 0, true);
  w.Advance(0.1);
  const Detections d = OraclePerception::Truth(w, "uav1", CameraKind::kHand);
  bool saw_ball = false;
  for (const auto& item : d.items)
    if (item.cls == DetectionClass::kBall) {
      saw_ball = true;
      EXPECT_NEAR(item.range, (w.CameraPose("uav1", CameraKind::kHand).p - w.Truth().ball.p_W).norm(), 1e-9);
    }
  EXPECT_TRUE(saw_ball);
  // Another vehicle in between hides it.
  w.PlaceUav("uav2", ball + Vec3(-2.5, 0, 0), 0, false);
  w.Advance(0.02);
  bool hidden = true;
  for (const auto& item : OraclePerception::Truth(w, "uav1", CameraKind::kHand).items)
    if (item.cls == DetectionClass::kBall) hidden = false;
  EXPECT_TRUE(hidden);
}

}  // namespace
}  // namespace interceptor::sim
