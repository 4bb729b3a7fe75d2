#include "mission/agent.h"
#include "mission/tasks/task.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace interceptor {
namespace {

// A grabber searching for the ball while the ball rattles in its basket (switches on 0.2 s,
// off 0.15 s): it is a grab all the same, and the vehicle goes to land with it.
TEST(Agent, ABallRattlingInTheBasketOutsideTheGrabIsAGrab) {
  MissionConfig cfg;
  cfg.uav = "uav1";
  cfg.role = UavRole::kGrabber;
  cfg.scan_W = {Vec3(-20, 0, 10), Vec3(20, 0, 10)};
  Agent agent(cfg, Geofence::ForArena(Vec3(100, 60, 20), Pose()));
  VehicleState s;
  s.p_W = Vec3(0, 0, cfg.takeoff_altitude + 0.5);
  s.armed = s.airborne = s.arm_extended = true;
  const double dt = 0.02;
  bool grabbed_event = false;
  for (int i = 0; i < 250; ++i) {
    const double t = i * dt;
    s.stamp = t;
    const double since_switches = t - 2.0;  // switches from t = 2 s
    s.limit_switch = since_switches >= 0 && std::fmod(since_switches, 0.35) < 0.2;
    const Agent::Outputs out = agent.Step(t, dt, s, Percepts{}, {});
    grabbed_event |= std::find(out.events.begin(), out.events.end(), MissionEvent::kGrabbed) != out.events.end();
    if (t < 2.0) {
      EXPECT_FALSE(agent.grabbed()) << t;
    }
  }
  EXPECT_TRUE(grabbed_event);
  EXPECT_TRUE(agent.grabbed());
  EXPECT_EQ(agent.task(), TaskKind::kLand);
}

// On its way to land, 3 m north of its spot, the vehicle sees the zone's marking through the
// downward camera: a marking 0.5 m east of where it should be (the position estimate's drift)
// moves the spot, one 6 m east does not.
TEST(LandTask, TheMarkingCorrectsDriftNotAnythingWhite) {
  MissionConfig cfg;
  cfg.landing_spot_W = Vec3(2, 1, 0);
  cfg.zone_center_W = Vec3(0, 0, 0);
  Knowledge know;
  VehicleState s;
  s.armed = s.airborne = true;
  s.p_W = Vec3(2, 4, 4.3);  // at the landing altitude
  Pose X_WC;  // looking straight down
  X_WC.p = s.p_W;
  X_WC.R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const auto eastward = [&](const Vec3& marking_W) {
    auto task = MakeTask(TaskKind::kLand);
    Detections down;
    down.X_WC = X_WC;
    Detection d;
    d.cls = DetectionClass::kLandingPad;
    const Vec3 r_C = X_WC.inverse().apply(marking_W);
    d.range = r_C.norm();
    d.los_C = r_C / d.range;
    down.items.push_back(d);
    Percepts p;
    p.down = &down;
    task->Activate(TaskContext{0, 0.02, s, p, cfg, know, std::nullopt, std::nullopt});
    TaskOutput o;
    for (int i = 0; i < 20; ++i) o = task->Update(TaskContext{0.02 * i, 0.02, s, p, cfg, know, std::nullopt, std::nullopt});
    EXPECT_LT(o.v_W.y(), -1);  // south, to the spot
    return o.v_W.x();
  };
  EXPECT_GT(eastward(Vec3(0.5, 0, 0)), 0.3);          // the spot moved 0.5 m east
  EXPECT_NEAR(eastward(Vec3(6, 0, 0)), 0, 1e-9);      // the spot stayed
}

// The pop task keeps to its balloon when the records merge under it: it goes for B at (21, 0, 3)
// (the nearest), a later detection merges B into A at (20, 0, 3), erasing B, and C at (40, 0, 3)
// takes B's place in the list. The task flies on to the merged record, not to C.
TEST(PopTask, KeepsItsBalloonWhenRecordsMerge) {
  MissionConfig cfg;
  cfg.uav = "uav3";
  cfg.role = UavRole::kPopper;
  cfg.max_speed = 20;
  Knowledge know;
  for (const Vec3& p : {Vec3(20, 0, 3), Vec3(40, 0, 3)}) {
    BalloonRecord r;
    r.id = know.next_balloon_id++;
    r.p_W = p;
    r.sightings = 25;
    know.balloons.push_back(r);
  }
  BalloonRecord b;
  b.id = know.next_balloon_id++;
  b.p_W = Vec3(21, 0, 3);
  b.sightings = 25;
  know.balloons.insert(know.balloons.begin() + 1, b);
  VehicleState s;
  s.armed = s.airborne = true;
  s.p_W = Vec3(21, -20, 3);
  Percepts p;
  auto task = MakeTask(TaskKind::kPop);
  task->Activate(TaskContext{0, 0.02, s, p, cfg, know, std::nullopt, std::nullopt});
  const TaskOutput before = task->Update(TaskContext{0.02, 0.02, s, p, cfg, know, std::nullopt, std::nullopt});
  AbsorbDetections(know, Detections{}, s.p_W, false);  // the merge pass
  ASSERT_EQ(know.balloons.size(), 2u);
  const TaskOutput after = task->Update(TaskContext{0.04, 0.02, s, p, cfg, know, std::nullopt, std::nullopt});
  EXPECT_NEAR(after.v_W.x(), before.v_W.x(), 1.0);  // still to x of about 20.5, not to 40
  EXPECT_LT(after.v_W.x(), 2.0);
  EXPECT_EQ(BalloonIndex(know, b.id), 0);
}

}  // namespace
}  // namespace interceptor
