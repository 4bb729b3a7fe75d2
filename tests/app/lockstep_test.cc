// The lockstep both mission runners share: the perception mode's one parse, the cameras each
// tick visits in oracle mode (at the scenario's rates, in camera order), the percepts by camera
// as the agent reads them, and the agent made from the scenario.
#include "app/lockstep.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/error.h"

namespace interceptor {
namespace {

TEST(PerceptionMode, ParsesItsTwoNamesAndNamesTheCommandOtherwise) {
  EXPECT_EQ(ParsePerceptionMode("oracle", "run"), PerceptionMode::kOracle);
  EXPECT_EQ(ParsePerceptionMode("camera", "run"), PerceptionMode::kCamera);
  try {
    ParsePerceptionMode("lidar", "agent");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "agent: --perception must be camera or oracle");
  }
}

// Hand camera at 30 Hz, gimbal at 10 Hz, down at 10 Hz (the default scenario): over one second of
// 50 Hz ticks the oracle is asked 30, 10 and 10 times, hand first within a tick.
TEST(SimLockstep, OracleModeVisitsEachCameraAtItsRateInCameraOrder) {
  Scenario s = LoadDefaultScenario();
  s.cameras.hand.rate = 30;
  s.cameras.gimbal.rate = 10;
  s.cameras.down.rate = 10;
  SimLockstep lockstep(s, PerceptionMode::kOracle, "test");
  std::map<sim::CameraKind, int> count;
  bool in_order = true;
  for (int tick = 0; tick < 50; ++tick) {
    lockstep.Advance();
    int last = -1;
    lockstep.Sense("uav1", TaskKind::kIdle, [&](const CameraSample& c) {
      ++count[c.camera];
      in_order = in_order && static_cast<int>(c.camera) > last;
      last = static_cast<int>(c.camera);
      EXPECT_EQ(c.bgr, nullptr);
      EXPECT_EQ(c.oracle.camera, sim::ToString(c.camera));
      EXPECT_EQ(c.oracle.uav, "uav1");
    });
  }
  EXPECT_NEAR(lockstep.world().time(), 1.0, 1e-9);
  EXPECT_EQ(count[sim::CameraKind::kHand], 30);
  EXPECT_EQ(count[sim::CameraKind::kGimbal], 10);
  EXPECT_EQ(count[sim::CameraKind::kDown], 10);
  EXPECT_TRUE(in_order);
  EXPECT_EQ(lockstep.frames(), 0);  // the oracle renders nothing
}

TEST(PerceptSet, ViewPointsAtTheDetectionsOfEachCameraThatReported) {
  PerceptSet set;
  EXPECT_EQ(set.View().hand, nullptr);
  Detections hand;
  hand.camera = "hand";
  hand.t_capture = 1.5;
  set.Put(sim::CameraKind::kHand, hand);
  const Percepts p = set.View();
  ASSERT_NE(p.hand, nullptr);
  EXPECT_EQ(p.hand->t_capture, 1.5);
  EXPECT_EQ(p.gimbal, nullptr);
  EXPECT_EQ(p.down, nullptr);
}

TEST(MakeAgent, CountsTheRoleIndexInScenarioOrderAndRejectsAnUnknownVehicle) {
  const Scenario s = LoadDefaultScenario();
  const auto uav2 = MakeAgent(s, "uav2", GrabStrategy::kStandoff, true);
  // uav2 is the scenario's second grabber: index 1 of its role (its own scan line and standby).
  const MissionConfig second = MakeMissionConfig(s, *s.FindUav("uav2"), 1, GrabStrategy::kStandoff);
  EXPECT_EQ(uav2->config().uav, "uav2");
  EXPECT_EQ(uav2->config().standby_W, second.standby_W);
  EXPECT_NE(uav2->config().standby_W, MakeMissionConfig(s, *s.FindUav("uav2"), 0, GrabStrategy::kStandoff).standby_W);
  EXPECT_THROW(MakeAgent(s, "uav9", GrabStrategy::kStandoff, true), InputError);
}

}  // namespace
}  // namespace interceptor
