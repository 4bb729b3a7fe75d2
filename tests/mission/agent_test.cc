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

}  // namespace
}  // namespace interceptor
