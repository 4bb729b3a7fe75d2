#include "mission/knowledge.h"

#include <gtest/gtest.h>

namespace interceptor {
namespace {

// A camera at the origin looking along +z of C; W = C (identity pose): a detection's position is
// range * los.
Detections Frame(double t, const std::vector<Vec3>& uavs_W) {
  Detections d;
  d.t_capture = t;
  for (const Vec3& p : uavs_W) {
    Detection u;
    u.cls = DetectionClass::kUav;
    u.range = p.norm();
    u.los_C = p.normalized();
    d.items.push_back(u);
  }
  return d;
}

TEST(IntruderTrack, ATeammatesDetectionIsNoIntruder) {
  IntruderTrack k;
  k.Absorb(Frame(0.0, {Vec3(10, 0, 0)}), {Vec3(10.5, 0.5, 0)});
  EXPECT_FALSE(k.Fresh(0.0, 2.0));
  // The nearest detection that is not a teammate is taken.
  k.Absorb(Frame(0.1, {Vec3(10, 0, 0), Vec3(20, 0, 0), Vec3(0, 15, 0)}), {Vec3(10, 0, 0)});
  ASSERT_TRUE(k.Fresh(0.1, 2.0));
  EXPECT_NEAR((k.position() - Vec3(0, 15, 0)).norm(), 0, 1e-9);
  EXPECT_FALSE(k.Fresh(2.2, 2.0));
}

TEST(IntruderTrack, VelocityConvergesOnAStraightFlight) {
  IntruderTrack k;
  for (int i = 0; i <= 60; ++i) {
    const double t = i / 30.0;
    k.Absorb(Frame(t, {Vec3(5 + 3 * t, 10, 2)}), {});
  }
  EXPECT_NEAR(k.velocity().x(), 3.0, 0.01);
  EXPECT_NEAR(k.velocity().y(), 0.0, 1e-9);
  // Unseen for longer than the restart, the velocity starts again from zero.
  k.Absorb(Frame(10.0, {Vec3(0, 0, 5)}), {});
  EXPECT_EQ(k.velocity(), Vec3::Zero());
}

TEST(IntruderTrack, IgnoresNonFiniteAndRangelessDetections) {
  IntruderTrack k;
  Detections d = Frame(0.0, {Vec3(5, 0, 0)});
  d.items[0].range = 0;
  k.Absorb(d, {});
  EXPECT_FALSE(k.Fresh(0.0, 2.0));
}

TEST(BalloonTally, EstimatesOfOneBalloonCountOnce) {
  BalloonTally t;
  t.Add(Vec3(0, 0, 2));
  t.Add(Vec3(1.0, 0.5, 2));   // the same balloon, seen from elsewhere
  t.Add(Vec3(6, 0, 2));
  EXPECT_EQ(t.count(), 2);
}

}  // namespace
}  // namespace interceptor
