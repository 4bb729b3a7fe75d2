#include "mission/tasks/pop.h"

#include <gtest/gtest.h>

#include <cmath>

#include "task_fixture.h"

namespace interceptor {
namespace {

using testing::ForwardCamera;
using testing::SeenAt;
using testing::TaskBench;

// A balloon at (10, 0, 3) seen 25 times; the approach point is 5 m short of it along the line
// from the vehicle, at the balloon's height less the needles' drop (arm_drop -0.06: 2.94 m).
struct PopBench : TaskBench {
  PopBench() : TaskBench(TaskKind::kPop) {
    BalloonRecord r;
    r.p_W = Vec3(10, 0, 3);
    r.id = know.next_balloon_id++;
    r.sightings = 25;
    know.balloons = {r};
    state.p_W = Vec3(5, 0, 2.94);  // at the approach point, facing the balloon
    AimHandCamera();
  }
  // Applies the verdict as the agent does.
  TaskOutput Step(double t) {
    TaskOutput o = Update(t);
    if (o.balloon) ApplyVerdict(*o.balloon, know);
    return o;
  }
  // From the approach point through the servo (the balloon unseen for 4 s ends it) and back.
  TaskOutput FlyOnePass(double t0) {
    Step(t0);               // at the approach point, aligned: the servo starts
    Step(t0 + 4.1);         // unseen for 4 s: back to look
    return Step(t0 + 4.2);  // at the approach point: looking
  }
};

TEST(PopTask, FliesToTheApproachPointFirst) {
  PopBench b;
  b.state.p_W = Vec3(-5, 0, 2.94);
  b.cfg.max_speed = 20;
  b.Activate(0);
  const TaskOutput o = b.Update(0.02);
  EXPECT_NEAR(o.v_W.x(), 0.9 * 10, 1e-9);  // to (5, 0, 2.94)
  EXPECT_EQ(o.priority, 1);
  EXPECT_FALSE(o.balloon);
}

// Seen by the servo, then gone when not seen in 1.5 s of looking: popped, the verdict's index the
// record's, and the point told to the team (seen more than 20 times).
TEST(PopTask, PoppedWhenItIsGoneOnReturn) {
  PopBench b;
  b.Activate(0);
  b.Step(0.02);  // the servo starts
  b.hand.items = {SeenAt(b.hand.X_WC, b.know.balloons[0].p_W, DetectionClass::kBalloon)};
  b.percepts.hand = &b.hand;
  EXPECT_FALSE(b.Step(1.0).done);  // the servo sees it
  b.percepts.hand = nullptr;
  EXPECT_FALSE(b.Step(5.1).done);  // unseen for 4 s: back to look
  EXPECT_FALSE(b.Step(5.2).done);  // looking
  const TaskOutput o = b.Step(6.8);
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kPopped);
  ASSERT_TRUE(o.event_point_W);
  EXPECT_DOUBLE_EQ(o.event_point_W->x(), 10);
  EXPECT_TRUE(b.know.balloons[0].popped);
  EXPECT_TRUE(b.know.balloons[0].popped_here);
  EXPECT_EQ(b.know.popped, 1);
}

// Never seen by the servo and gone on return: a teammate burst it before this vehicle came. The
// record is closed, but this vehicle counts no pop and tells the team no point, which the
// master's tally would have taken for another balloon when the record lies more than 3 m from
// the teammate's.
TEST(PopTask, ABalloonGoneBeforeTheServoSawItIsNoPop) {
  PopBench b;
  b.Activate(0);
  EXPECT_FALSE(b.FlyOnePass(0.02).done);
  const TaskOutput o = b.Step(5.8);
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kPoppedByTeam);
  EXPECT_FALSE(o.event_point_W);
  EXPECT_TRUE(b.know.balloons[0].popped);
  EXPECT_FALSE(b.know.balloons[0].popped_here);
  EXPECT_EQ(b.know.popped, 0);
}

// Still there: a second attempt; still there again: given up with pop_failed.
TEST(PopTask, GivenUpAfterTwoLooksThatFindItStillThere) {
  PopBench b;
  b.Activate(0);
  b.FlyOnePass(0.02);
  b.hand.items = {SeenAt(b.hand.X_WC, b.know.balloons[0].p_W, DetectionClass::kBalloon)};
  b.percepts.hand = &b.hand;
  TaskOutput o = b.Step(4.3);
  o = b.Step(5.8);
  EXPECT_FALSE(o.done || o.failed);
  EXPECT_EQ(b.know.balloons[0].attempts, 1);
  EXPECT_FALSE(b.know.balloons[0].abandoned);
  b.percepts.hand = nullptr;
  b.FlyOnePass(5.82);
  b.percepts.hand = &b.hand;
  o = b.Step(11.7);
  EXPECT_TRUE(o.failed);
  EXPECT_EQ(o.event, MissionEvent::kPopFailed);
  EXPECT_EQ(b.know.balloons[0].attempts, 2);
  EXPECT_TRUE(b.know.balloons[0].abandoned);
  EXPECT_FALSE(b.know.balloons[0].popped);
}

TEST(PopTask, AnUnreachableBalloonIsGivenUpAfterFortySeconds) {
  PopBench b;
  b.state.p_W = Vec3(-30, 0, 3);
  b.Activate(0);
  EXPECT_FALSE(b.Step(39.9).failed);
  const TaskOutput o = b.Step(40.1);
  EXPECT_TRUE(o.failed);
  EXPECT_EQ(o.event, MissionEvent::kPopFailed);
  EXPECT_TRUE(b.know.balloons[0].abandoned);
  EXPECT_EQ(b.know.balloons[0].attempts, 0);
}

TEST(PopTask, ATeammatesPopEndsItClaimingNothing) {
  PopBench b;
  b.Activate(0);
  b.know.balloons[0].popped = true;
  const TaskOutput o = b.Step(1);
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kPoppedByTeam);
  EXPECT_FALSE(o.balloon);
}

// A balloon seen only once or twice is no balloon: nothing to pop.
TEST(PopTask, NothingToPopIsDoneAtOnce) {
  PopBench b;
  b.know.balloons[0].sightings = 2;
  b.Activate(0);
  const TaskOutput o = b.Step(0.02);
  EXPECT_TRUE(o.done);
  EXPECT_FALSE(o.event);
}

// The task keeps to its balloon when the records merge under it: it goes for B at (21, 0, 3) (the
// nearest), a later detection merges B into A at (20, 0, 3), erasing B, and C at (40, 0, 3) takes
// B's place in the list. The task flies on to the merged record, not to C.
TEST(PopTask, KeepsItsBalloonWhenRecordsMerge) {
  PopBench b;
  b.cfg.max_speed = 20;
  b.know.balloons.clear();
  for (const Vec3& p : {Vec3(20, 0, 3), Vec3(21, 0, 3), Vec3(40, 0, 3)}) {
    BalloonRecord r;
    r.id = b.know.next_balloon_id++;
    r.p_W = p;
    r.sightings = 25;
    b.know.balloons.push_back(r);
  }
  b.state.p_W = Vec3(21, -20, 3);
  b.Activate(0);
  const TaskOutput before = b.Update(0.02);
  AbsorbDetections(b.know, Detections{}, b.state.p_W, false);  // the merge pass
  ASSERT_EQ(b.know.balloons.size(), 2u);
  const TaskOutput after = b.Update(0.04);
  EXPECT_NEAR(after.v_W.x(), before.v_W.x(), 1.0);  // still to x of about 20.5, not to 40
  EXPECT_LT(after.v_W.x(), 2.0);
  EXPECT_EQ(BalloonIndex(b.know, 1), 0);
}

// Two frames of the servo, the balloon's bearing from 0.10 to 0.12 rad: Algorithm 2's yaw PD
// (kp 2, kd 0.1) over the 30 Hz frame interval gives 2 x 0.12 + 0.1 x 0.02 x 30 = 0.30 rad/s. A law
// made anew for each frame had no derivative: 0.24 rad/s.
TEST(PopTask, TheServosYawLawKeepsItsDerivative) {
  PopBench b;
  b.Activate(0);
  b.Step(0.02);  // the servo starts
  const auto bearing = [&](double a) -> Vec3 { return b.state.p_W + 5 * Vec3(std::cos(a), std::sin(a), 0); };
  const auto see = [&](double a) {
    b.know.balloons[0].p_W = bearing(a);
    testing::SeeInHand(b.hand, b.percepts, bearing(a), DetectionClass::kBalloon, 0, 20);
  };
  see(0.10);
  EXPECT_NEAR(b.Step(0.04).yaw_rate, 2 * 0.10, 1e-9);
  see(0.12);
  EXPECT_NEAR(b.Step(0.06).yaw_rate, 2 * 0.12 + 0.1 * 0.02 * 30, 1e-9);
}

// Two vehicles on one balloon kept each other from its approach point until both gave it up:
// a teammate's claim on it keeps this vehicle off it, and of two claims that crossed on the bus
// the earlier stays (at one time, the earlier name).
TEST(PopTask, LeavesAnEarlierTeammatesBalloon) {
  PopBench b;
  b.know.pop_claims = {{"uav2", Vec3(10.5, 0.5, 3), 0.0}};
  b.Activate(1.0);  // the only balloon is uav2's: nothing to fly at
  EXPECT_FALSE(b.task->Claim(b.know));
  PopBench crossed;
  crossed.Activate(1.0);
  ASSERT_TRUE(crossed.task->Claim(crossed.know));
  EXPECT_DOUBLE_EQ(crossed.task->Claim(crossed.know)->x(), 10);
  crossed.know.pop_claims = {{"uav2", Vec3(10.5, 0.5, 3), 1.0}};  // uav2's, at the same time
  EXPECT_FALSE(crossed.Step(1.02).event);                         // uav1 keeps it
  crossed.know.pop_claims = {{"uav0", Vec3(10.5, 0.5, 3), 1.0}};
  const TaskOutput o = crossed.Step(1.04);
  EXPECT_EQ(o.event, MissionEvent::kPopYielded);
  EXPECT_TRUE(o.done);
  EXPECT_FALSE(o.balloon);  // left, not given up: the record stays to be popped
}

TEST(IsThisBalloon, NearTheEstimateOrInItsDirection) {
  const Pose X_WC = ForwardCamera(Vec3::Zero());
  Detections h;
  h.X_WC = X_WC;
  const Vec3 b_W(10, 0, 0);
  EXPECT_TRUE(IsThisBalloon(h, SeenAt(X_WC, Vec3(11.5, 0, 0), DetectionClass::kBalloon), b_W));
  EXPECT_TRUE(IsThisBalloon(h, SeenAt(X_WC, Vec3(14, 0.5, 0), DetectionClass::kBalloon), b_W));  // along the ray
  EXPECT_FALSE(IsThisBalloon(h, SeenAt(X_WC, Vec3(10, 8, 0), DetectionClass::kBalloon), b_W));
  // From the look point, kApproach short of it: one standing behind it, in line, is another.
  const Vec3 near_W(PopTask::kApproach, 0, 0);
  EXPECT_TRUE(IsThisBalloon(h, SeenAt(X_WC, Vec3(7, 0.3, 0), DetectionClass::kBalloon), near_W));
  EXPECT_FALSE(IsThisBalloon(h, SeenAt(X_WC, Vec3(9.5, 0.3, 0), DetectionClass::kBalloon), near_W));
  EXPECT_FALSE(IsThisBalloon(h, SeenAt(X_WC, Vec3(10, 0, 0), DetectionClass::kBall), b_W));
}

}  // namespace
}  // namespace interceptor
