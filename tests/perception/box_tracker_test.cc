#include "perception/box_tracker.h"

#include <gtest/gtest.h>

namespace interceptor::perception {
namespace {

BoxMeasurement Box(double x, double y, double s = 20) { return {Vec2(x, y), Vec2(s, s / 2), 1}; }

TEST(BoxTracker, ATrackIsConfirmedAfterMHitsInNFrames) {
  TrackerOptions o;
  o.min_hits = 3, o.window = 5;
  BoxTracker t(o);
  t.Update({Box(100, 100)}, 0.1);
  t.Update({Box(101, 100)}, 0.1);
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_FALSE(t.tracks()[0].confirmed);
  t.Update({Box(102, 100)}, 0.1);
  EXPECT_TRUE(t.tracks()[0].confirmed);
}

TEST(BoxTracker, TwoCrossingTargetsKeepTheirIds) {
  // GIVEN two targets moving toward each other on parallel lines 30 px apart
  BoxTracker t;
  std::map<int, double> first_y;
  for (int k = 0; k < 60; ++k) {
    const double dt = 1.0 / 30, a = 100 + 8 * k, b = 580 - 8 * k;
    t.Update({Box(a, 200), Box(b, 230)}, dt);
    for (const BoxTrack& tr : t.tracks()) {
      if (!tr.confirmed) continue;
      first_y.try_emplace(tr.id, tr.center().y());
      // THEN each id stays on its own line
      EXPECT_NEAR(tr.center().y(), first_y[tr.id], 6) << "frame " << k << " id " << tr.id;
    }
  }
  EXPECT_EQ(first_y.size(), 2u);
}

TEST(BoxTracker, ATrackDiesAfterKMissesAndAFarDetectionIsGated) {
  TrackerOptions o;
  o.max_misses = 3;
  BoxTracker t(o);
  for (int k = 0; k < 5; ++k) t.Update({Box(100 + k, 100)}, 0.1);
  const int id = t.tracks().front().id;
  // A detection far outside the gate is a new track, not this one.
  t.Update({Box(600, 400)}, 0.1);
  ASSERT_NE(t.Find(id), nullptr);
  EXPECT_EQ(t.Find(id)->misses, 1);
  for (int k = 0; k < 3; ++k) t.Update({}, 0.1);
  EXPECT_EQ(t.Find(id), nullptr);
}

TEST(BoxTracker, TheFilterLearnsTheVelocity) {
  BoxTracker t;
  for (int k = 0; k < 30; ++k) t.Update({Box(100 + 5 * k, 100 - 2 * k)}, 0.1);
  const BoxTrack& tr = t.tracks().front();
  EXPECT_NEAR(tr.velocity().x(), 50, 3);
  EXPECT_NEAR(tr.velocity().y(), -20, 3);
}

}  // namespace
}  // namespace interceptor::perception
