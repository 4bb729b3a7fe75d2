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

// A teammate's pop under way, heard from its task_started, is a claim on that balloon; its next
// task ends the claim, and so does its silence. Its shared fit of the ball's path is kept.
TEST(Agent, HearsTheTeamsPopClaimsAndSharedPath) {
  MissionConfig cfg;
  cfg.uav = "uav1";
  cfg.role = UavRole::kPopper;
  cfg.lawnmower_W = {Vec3(-10, -10, 4), Vec3(10, -10, 4)};
  Agent agent(cfg, Geofence::ForArena(Vec3(100, 60, 20), Pose()));
  VehicleState s;
  s.p_W = Vec3(0, 0, 5);
  s.armed = s.airborne = s.arm_extended = true;
  UavStateMsg peer;
  peer.uav = "uav3";
  peer.airborne = true;
  TaskStatusMsg pop;
  pop.uav = "uav3";
  pop.task = TaskKind::kPop;
  pop.event = MissionEvent::kTaskStarted;
  pop.stamp = 1.0;
  pop.point_W = Vec3(10, 5, 3);
  TargetEstimateMsg est;
  est.sender = "uav2";
  est.path_valid = true;
  est.shape = static_cast<int>(PathShape::kLemniscate);
  est.center_W = Vec3(0, 0, 8);
  est.length = 40;
  est.width = 16;
  const auto step = [&](double t, std::vector<Message> msgs) {
    std::vector<Envelope> inbox;
    for (Message& m : msgs) inbox.push_back({"peer", "", t, std::move(m)});
    peer.stamp = t;
    if (t < 3.0) inbox.push_back({"uav3", "", t, peer});
    agent.Step(t, 0.02, s, Percepts{}, inbox);
  };
  step(1.0, {pop, est});
  ASSERT_EQ(agent.knowledge().pop_claims.size(), 1u);
  EXPECT_EQ(agent.knowledge().pop_claims[0].uav, "uav3");
  EXPECT_DOUBLE_EQ(agent.knowledge().pop_claims[0].since, 1.0);
  ASSERT_TRUE(agent.knowledge().team_path);
  EXPECT_DOUBLE_EQ(agent.knowledge().team_path->params().length, 40);
  TaskStatusMsg next = pop;
  next.task = TaskKind::kExplorePop;
  next.point_W.reset();
  step(2.0, {next});
  EXPECT_TRUE(agent.knowledge().pop_claims.empty());
  step(2.5, {pop});
  EXPECT_EQ(agent.knowledge().pop_claims.size(), 1u);
  step(7.0, {});  // uav3 silent since 2.98 s
  EXPECT_TRUE(agent.knowledge().pop_claims.empty());
}

// A grabber after the ball that hears neither the master nor any teammate for kAloneAfter (its
// network cut from the fleet's) leaves the ball to the other grabber, whom the master sends; one
// that still hears a teammate (only the master gone) keeps after it.
TEST(Agent, AGrabberCutOffFromTheFleetLeavesTheBall) {
  const auto fly = [](bool teammate_heard) {
    MissionConfig cfg;
    cfg.uav = "uav2";
    cfg.role = UavRole::kGrabber;
    cfg.scan_W = {Vec3(-20, 0, 10), Vec3(20, 0, 10)};
    Agent agent(cfg, Geofence::ForArena(Vec3(100, 60, 20), Pose()));
    VehicleState s;
    s.p_W = Vec3(0, 0, 10);
    s.armed = s.airborne = true;
    UavStateMsg peer;
    peer.uav = "uav1";
    peer.p_W = Vec3(30, 20, 10);
    peer.airborne = true;
    TaskAssignmentMsg order;
    order.uav = "uav2";
    order.task = TaskKind::kExploreGrab;
    order.seq = 1;
    order.epoch = 100;
    order.reason = "the test's";
    std::string switched_why;
    for (int i = 0; i < 600; ++i) {
      const double t = i * 0.02;
      s.stamp = t;
      std::vector<Envelope> inbox;
      if (t < 5.0) inbox.push_back({"master", "", t, HeartbeatMsg{"master", t, 100}});
      if (i == 10) inbox.push_back({"master", "uav2", t, order});
      peer.stamp = t;
      if (t < 5.0 || teammate_heard) inbox.push_back({"uav1", "", t, peer});
      const Agent::Outputs out = agent.Step(t, 0.02, s, Percepts{}, inbox);
      for (const TaskSwitch& sw : out.switches)
        if (sw.to == TaskKind::kGrabStandby) switched_why = sw.reason + " at " + std::to_string(t);
      if (t < 7.9) {
        EXPECT_NE(agent.task(), TaskKind::kGrabStandby) << t;
      }
    }
    return std::make_pair(agent.task(), switched_why);
  };
  const auto [alone, why] = fly(false);
  EXPECT_EQ(alone, TaskKind::kGrabStandby);
  EXPECT_NE(why.find("alone: cut off from the fleet"), std::string::npos) << why;
  EXPECT_EQ(fly(true).first, TaskKind::kExploreGrab) << "a teammate heard: only the master is gone";
}

}  // namespace
}  // namespace interceptor
