#include "mission/tasks/task_util.h"

#include <gtest/gtest.h>

#include <cmath>

#include "task_fixture.h"

namespace interceptor {
namespace {

using namespace tasks;

TEST(TaskUtil, GoToIsProportionalUpToTheSpeedLimit) {
  VehicleState s;
  s.p_W = Vec3(1, 1, 1);
  EXPECT_TRUE(GoTo(Vec3(2, 1, 1), s, 5).isApprox(Vec3(0.9, 0, 0)));
  EXPECT_TRUE(GoTo(Vec3(11, 1, 1), s, 5).isApprox(Vec3(5, 0, 0)));
}

TEST(TaskUtil, YawToWrapsTheErrorAndClampsTheRate) {
  VehicleState s;
  s.yaw = 3.0;
  EXPECT_NEAR(YawTo(-3.0, s), kYawGain * (2 * M_PI - 6.0), 1e-12);  // the short way, left
  EXPECT_DOUBLE_EQ(YawTo(0.0, s), -kYawRateMax);
  EXPECT_NEAR(YawOf(Vec3(0, 2, 5)), M_PI / 2, 1e-12);
}

TEST(TaskUtil, FindTakesTheMostConfidentOrTheNearest) {
  Detections d;
  Detection a, b, c;
  a.cls = b.cls = DetectionClass::kUav;
  c.cls = DetectionClass::kBall;
  a.confidence = 0.5, b.confidence = 0.8, c.confidence = 1.0;
  a.range = 10, b.range = 20;  // along the camera's z, which is W's z for an identity pose
  d.items = {a, b, c};
  EXPECT_EQ(Find(&d, DetectionClass::kUav), &d.items[1]);
  const Vec3 near(0, 0, 11);
  EXPECT_EQ(Find(&d, DetectionClass::kUav, &near), &d.items[0]);
  EXPECT_EQ(Find(&d, DetectionClass::kBalloon), nullptr);
  EXPECT_EQ(Find(nullptr, DetectionClass::kUav), nullptr);
}

TEST(TaskUtil, ClearOfTargetPathMovesAPointOffTheBallsTrack) {
  Knowledge k;
  k.ball_track_W = {Vec3(0, 0, 8)};
  const Vec3 p = ClearOfTargetPath(Vec3(1, 0, 6), k);
  EXPECT_NEAR(p.x(), kStandbyClearance + 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(p.z(), 6);
  EXPECT_TRUE(ClearOfTargetPath(Vec3(10, 0, 6), k).isApprox(Vec3(10, 0, 6)));
}

// Without a fit of its own (it lost the ball early), a vehicle keeps clear of the path a
// teammate shares.
TEST(TaskUtil, ClearOfTargetPathKeepsOffATeammatesPath) {
  Knowledge k;
  FigureEightParams p;
  p.center = Vec3(0, 0, 8);
  p.length = 40;
  p.width = 16;
  k.team_path.emplace(p, 512);
  const Vec3 on_path = k.team_path->Position(5.0);
  const Vec3 q = ClearOfTargetPath(Vec3(on_path.x(), on_path.y(), 6), k);
  EXPECT_GE(k.team_path->DistanceTo(Vec3(q.x(), q.y(), 8)), kStandbyClearance - 0.5);
}

}  // namespace
}  // namespace interceptor
