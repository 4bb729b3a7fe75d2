// The master against hand-made inboxes: a restart that rebuilds the view from the agents' last
// statuses, and the balloons counted once however many vehicles confirm them.
#include <gtest/gtest.h>

#include "oms/master.h"

namespace interceptor {
namespace {

Envelope Status(const std::string& uav, TaskKind task, MissionEvent event, int seq, double stamp) {
  TaskStatusMsg st;
  st.uav = uav;
  st.task = task;
  st.event = event;
  st.assignment_seq = seq;
  st.stamp = stamp;
  return {uav, "", stamp, st};
}

std::vector<TaskAssignmentMsg> Assignments(const std::vector<std::pair<std::string, Message>>& out) {
  std::vector<TaskAssignmentMsg> a;
  for (const auto& [to, m] : out)
    if (const auto* x = std::get_if<TaskAssignmentMsg>(&m)) a.push_back(*x);
  return a;
}

TEST(Master, ARestartedMasterRebuildsItsViewAndContinuesTheNumbering) {
  const Scenario s = LoadDefaultScenario();
  Master m(s);
  // Started at 120 s, it hears each agent's last status, sent long before.
  Envelope grabbed = Status("uav2", TaskKind::kLand, MissionEvent::kGrabbed, 7, 80.0);
  std::get<TaskStatusMsg>(grabbed.msg).grabbed = true;
  const std::vector<Envelope> history = {Status("uav1", TaskKind::kExplorePop, MissionEvent::kTaskStarted, 5, 81.0),
                                         grabbed, Status("uav3", TaskKind::kPop, MissionEvent::kPopped, 4, 110.0)};
  const auto out = m.Step(120.0, history);
  // History is no event: nothing is reassigned (a replayed "grabbed" would send uav2 to land again).
  EXPECT_TRUE(Assignments(out).empty());
  EXPECT_EQ(m.TaskOf("uav1"), TaskKind::kExplorePop);
  EXPECT_EQ(m.TaskOf("uav2"), TaskKind::kLand);
  EXPECT_EQ(m.TaskOf("uav3"), TaskKind::kPop);
  int rebuilt = 0;
  for (const Allocation& a : m.log()) rebuilt += a.reason.find("view rebuilt") != std::string::npos;
  EXPECT_EQ(rebuilt, 3);
  // Rebuilt, not forgotten: the ball is held, so a grabber's lost ball hands nothing over.
  EXPECT_TRUE(
      Assignments(m.Step(120.2, {Status("uav1", TaskKind::kExplorePop, MissionEvent::kGrabMissed, 5, 120.1)})).empty());
  // And its assignments continue each agent's numbering (an agent takes only a higher one).
  std::vector<Envelope> pops;
  for (int i = 0; i < 5; ++i) {
    Envelope e = Status("uav3", TaskKind::kPop, MissionEvent::kPopped, 4, 120.3);
    std::get<TaskStatusMsg>(e.msg).point_W = Vec3(10.0 * i, 0, 2);
    pops.push_back(e);
  }
  const auto a = Assignments(m.Step(120.4, pops));
  ASSERT_FALSE(a.empty());
  for (const auto& x : a) {
    EXPECT_EQ(x.task, TaskKind::kLand);
    if (x.uav == "uav1") {
      EXPECT_EQ(x.seq, 6);
    }
    if (x.uav == "uav3") {
      EXPECT_EQ(x.seq, 5);
    }
  }
}

TEST(Master, ABalloonConfirmedByTwoVehiclesCountsOnce) {
  const Scenario s = LoadDefaultScenario();  // five balloons
  Master m(s);
  std::vector<Envelope> in;
  const auto popped = [](const std::string& uav, const Vec3& p, double t) {
    Envelope e = Status(uav, TaskKind::kPop, MissionEvent::kPopped, 1, t);
    std::get<TaskStatusMsg>(e.msg).point_W = p;
    return e;
  };
  in.push_back(Status("uav1", TaskKind::kExplorePop, MissionEvent::kTaskStarted, 1, 0.1));
  in.push_back(Status("uav3", TaskKind::kExplorePop, MissionEvent::kTaskStarted, 1, 0.1));
  m.Step(0.2, in);
  // Four balloons, one of them confirmed by both vehicles half a metre apart.
  m.Step(10.0, {popped("uav3", Vec3(10, 10, 2), 9.9), popped("uav1", Vec3(10.5, 10, 2), 9.95),
                popped("uav3", Vec3(-10, 10, 2), 9.96), popped("uav3", Vec3(20, -10, 2), 9.97)});
  const auto out = m.Step(10.2, {popped("uav3", Vec3(-20, -10, 2), 10.1)});
  EXPECT_TRUE(Assignments(out).empty()) << "four distinct balloons are not five";
  const auto done = m.Step(10.4, {popped("uav1", Vec3(0, 25, 2), 10.3)});
  const auto a = Assignments(done);
  ASSERT_EQ(a.size(), 2u);
  for (const auto& x : a) {
    EXPECT_EQ(x.task, TaskKind::kLand);
    EXPECT_EQ(x.reason, "all balloons popped");
    EXPECT_GT(x.seq, 1);
  }
}

TEST(Master, LandAllSendsEveryoneDownAndAssignsNothingElseAfter) {
  const Scenario s = LoadDefaultScenario();
  Master m(s);
  m.Step(1.0, {Status("uav1", TaskKind::kTakeoff, MissionEvent::kTaskStarted, 0, 1.0),
               Status("uav2", TaskKind::kTakeoff, MissionEvent::kTaskStarted, 0, 1.0),
               Status("uav3", TaskKind::kTakeoff, MissionEvent::kTaskStarted, 0, 1.0)});
  m.Step(5.0, {Status("uav1", TaskKind::kTakeoff, MissionEvent::kTakeoffDone, 0, 5.0),
               Status("uav2", TaskKind::kTakeoff, MissionEvent::kTakeoffDone, 0, 5.0),
               Status("uav3", TaskKind::kTakeoff, MissionEvent::kTakeoffDone, 0, 5.0)});
  const auto landing = Assignments(m.LandAll(6.0, "operator"));
  ASSERT_EQ(landing.size(), 3u);
  for (const auto& a : landing) EXPECT_EQ(a.task, TaskKind::kLand) << a.uav;
  // The events that would send a vehicle to work again send it nowhere now.
  const auto after =
      Assignments(m.Step(7.0, {Status("uav1", TaskKind::kLand, MissionEvent::kBallDetected, 1, 7.0),
                               Status("uav3", TaskKind::kLand, MissionEvent::kBalloonDetected, 1, 7.0)}));
  for (const auto& a : after) EXPECT_EQ(a.task, TaskKind::kLand) << a.uav;
  for (const char* uav : {"uav1", "uav2", "uav3"}) EXPECT_EQ(m.TaskOf(uav), TaskKind::kLand) << uav;
}

// A step at which every vehicle is heard (its heartbeat), with `inbox` besides.
std::vector<std::pair<std::string, Message>> Step(Master& m, double t, std::vector<Envelope> inbox) {
  for (const char* uav : {"uav1", "uav2", "uav3"}) inbox.push_back({uav, "", t, HeartbeatMsg{uav, t}});
  return m.Step(t, inbox);
}

// Three vehicles up and at work: uav1 tracks the ball, uav2 stands by, uav3 pops.
Master AtWork(const Scenario& s) {
  Master m(s);
  Step(m, 1.0,
       {Status("uav1", TaskKind::kTakeoff, MissionEvent::kTaskStarted, 0, 1.0),
        Status("uav2", TaskKind::kTakeoff, MissionEvent::kTaskStarted, 0, 1.0),
        Status("uav3", TaskKind::kTakeoff, MissionEvent::kTaskStarted, 0, 1.0)});
  Step(m, 5.0,
       {Status("uav1", TaskKind::kTakeoff, MissionEvent::kTakeoffDone, 0, 5.0),
        Status("uav2", TaskKind::kTakeoff, MissionEvent::kTakeoffDone, 0, 5.0),
        Status("uav3", TaskKind::kTakeoff, MissionEvent::kTakeoffDone, 0, 5.0)});
  Step(m, 6.0, {Status("uav1", TaskKind::kExploreGrab, MissionEvent::kBallDetected, 1, 6.0)});
  return m;
}

TEST(Master, AVehicleLinkLostGivesItsWorkToAnotherAfterTheGraceAndTakesOtherWorkWhenBack) {
  const Scenario s = LoadDefaultScenario();
  Master m = AtWork(s);
  ASSERT_EQ(m.TaskOf("uav1"), TaskKind::kTrack);
  ASSERT_EQ(m.TaskOf("uav2"), TaskKind::kGrabStandby);
  ASSERT_EQ(m.TaskOf("uav3"), TaskKind::kExplorePop);

  // The popper's link: its balloons go to the grabber standing by, once the grace is over.
  EXPECT_TRUE(
      Assignments(Step(m, 10.0, {Status("uav3", TaskKind::kExplorePop, MissionEvent::kVehicleLinkLost, 1, 10.0)}))
          .empty());
  EXPECT_TRUE(Assignments(Step(m, 10.8, {})).empty());
  const auto popper_lost = Assignments(Step(m, 11.0, {}));
  ASSERT_EQ(popper_lost.size(), 1u);
  EXPECT_EQ(popper_lost[0].uav, "uav2");
  EXPECT_EQ(popper_lost[0].task, TaskKind::kExplorePop);
  EXPECT_EQ(popper_lost[0].reason, "reallocated from uav3 (vehicle link lost)");
  // Back: it pops beside uav2 (they share the tally), nothing taken from anyone.
  const auto popper_back =
      Assignments(Step(m, 15.0, {Status("uav3", TaskKind::kExplorePop, MissionEvent::kVehicleLinkBack, 1, 15.0)}));
  ASSERT_EQ(popper_back.size(), 1u);
  EXPECT_EQ(popper_back[0].uav, "uav3");
  EXPECT_EQ(popper_back[0].task, TaskKind::kExplorePop);

  // The tracker's link: the other grabber searches for the ball; back, the first stands by.
  Step(m, 20.0, {Status("uav1", TaskKind::kTrack, MissionEvent::kVehicleLinkLost, 2, 20.0)});
  const auto tracker_lost = Assignments(Step(m, 21.0, {}));
  ASSERT_EQ(tracker_lost.size(), 1u);
  EXPECT_EQ(tracker_lost[0].uav, "uav2");
  EXPECT_EQ(tracker_lost[0].task, TaskKind::kExploreGrab);
  const auto tracker_back =
      Assignments(Step(m, 25.0, {Status("uav1", TaskKind::kTrack, MissionEvent::kVehicleLinkBack, 2, 25.0)}));
  ASSERT_EQ(tracker_back.size(), 1u);
  EXPECT_EQ(tracker_back[0].uav, "uav1");
  EXPECT_EQ(tracker_back[0].task, TaskKind::kGrabStandby);
}

TEST(Master, ALinkLostBrieflyOrWhileStandingByMovesNoWork) {
  const Scenario s = LoadDefaultScenario();
  Master m = AtWork(s);
  Step(m, 10.0, {Status("uav3", TaskKind::kExplorePop, MissionEvent::kVehicleLinkLost, 1, 10.0)});
  EXPECT_TRUE(
      Assignments(Step(m, 10.6, {Status("uav3", TaskKind::kExplorePop, MissionEvent::kVehicleLinkBack, 1, 10.6)}))
          .empty());
  EXPECT_TRUE(Assignments(Step(m, 12.0, {})).empty());
  Step(m, 13.0, {Status("uav2", TaskKind::kGrabStandby, MissionEvent::kVehicleLinkLost, 1, 13.0)});
  EXPECT_TRUE(Assignments(Step(m, 16.0, {})).empty());
  EXPECT_TRUE(
      Assignments(Step(m, 17.0, {Status("uav2", TaskKind::kGrabStandby, MissionEvent::kVehicleLinkBack, 1, 17.0)}))
          .empty());
  EXPECT_EQ(m.TaskOf("uav1"), TaskKind::kTrack);
  EXPECT_EQ(m.TaskOf("uav3"), TaskKind::kExplorePop);
}

Envelope MasterBeat(double epoch, double t) { return {"master", "", t, HeartbeatMsg{"master", t, epoch}}; }

bool Logged(const Master& m, const std::string& what) {
  for (const Allocation& a : m.log())
    if (a.reason.find(what) != std::string::npos) return true;
  return false;
}

// Two masters: the one of the later epoch stands by (its heartbeat only) while the older is
// heard, keeps its view from the statuses, and takes command once the older is silent.
TEST(Master, ASecondMasterStandsByAndTakesOverWhenTheFirstFallsSilent) {
  const Scenario s = LoadDefaultScenario();
  Master first(s, 100.0), second(s, 200.0);
  Step(first, 1.0, {MasterBeat(200.0, 1.0)});
  EXPECT_FALSE(first.standing_by());
  EXPECT_TRUE(Logged(first, "second master heard (epoch 200"));
  const auto statuses = std::vector<Envelope>{Status("uav1", TaskKind::kTakeoff, MissionEvent::kTaskStarted, 0, 1.0),
                                              Status("uav2", TaskKind::kTakeoff, MissionEvent::kTaskStarted, 0, 1.0),
                                              Status("uav3", TaskKind::kTakeoff, MissionEvent::kTaskStarted, 0, 1.0),
                                              MasterBeat(100.0, 1.0)};
  std::vector<std::pair<std::string, Message>> out = Step(second, 1.0, statuses);
  EXPECT_TRUE(second.standing_by());
  EXPECT_TRUE(Logged(second, "standing by: an older master commands"));
  // Take-offs done: the first allocates; the second, standing by, assigns nothing but beats.
  std::vector<Envelope> done = {Status("uav1", TaskKind::kTakeoff, MissionEvent::kTakeoffDone, 3, 5.0),
                                Status("uav2", TaskKind::kTakeoff, MissionEvent::kTakeoffDone, 3, 5.0),
                                Status("uav3", TaskKind::kTakeoff, MissionEvent::kTakeoffDone, 3, 5.0)};
  EXPECT_EQ(Assignments(Step(first, 5.0, done)).size(), 3u);
  done.push_back(MasterBeat(100.0, 5.0));
  out = Step(second, 5.0, done);
  EXPECT_TRUE(Assignments(out).empty());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(std::get<HeartbeatMsg>(out[0].second).epoch, 200.0);
  // The first falls silent: kHeartbeatTimeout later the second commands, its numbers after the
  // agents' and its view the fleet's (a ball detection makes the other grabber stand by).
  Step(second, 5.0 + Master::kHeartbeatTimeout - 0.1, {});
  EXPECT_TRUE(second.standing_by());
  Step(second, 5.0 + Master::kHeartbeatTimeout + 0.1, {});
  EXPECT_FALSE(second.standing_by());
  EXPECT_TRUE(Logged(second, "took command"));
  const auto a =
      Assignments(Step(second, 9.0, {Status("uav1", TaskKind::kExploreGrab, MissionEvent::kBallDetected, 4, 9.0)}));
  ASSERT_FALSE(a.empty());
  for (const auto& x : a) {
    EXPECT_EQ(x.epoch, 200.0);
    EXPECT_EQ(x.seq, x.uav == "uav1" ? 5 : 4) << x.uav;
  }
}

// A status with a far-off assignment number (forged) does not move the master's numbering
// beyond what its agent takes (SeqAdvances).
TEST(Master, AStatusWithAFarOffNumberDoesNotPutTheMasterBeyondItsAgent) {
  const Scenario s = LoadDefaultScenario();
  Master m(s, 100.0);
  Step(m, 1.0, {Status("uav1", TaskKind::kTakeoff, MissionEvent::kTaskStarted, 2147483000, 1.0)});
  const auto a = Assignments(Step(m, 5.0, {Status("uav1", TaskKind::kTakeoff, MissionEvent::kTakeoffDone, 0, 5.0)}));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].seq, 1);
}

}  // namespace
}  // namespace interceptor
