#include "mission/tasks/explore_pop.h"

#include <gtest/gtest.h>

#include "mission/tasks/task_util.h"
#include "task_fixture.h"

namespace interceptor {
namespace {

using testing::TaskBench;

BalloonRecord Balloon(const Vec3& p_W, int sightings, bool popped = false) {
  BalloonRecord b;
  b.p_W = p_W;
  b.sightings = sightings;
  b.popped = popped;
  return b;
}

// From (9, -9, 4) the nearest waypoint is (10, -10, 4): 1.41 m, so 0.9/s x 1.41 m = 1.27 m/s.
TEST(ExplorePopTask, ResumesFromTheNearestWaypoint) {
  TaskBench b(TaskKind::kExplorePop);
  b.state.p_W = Vec3(9, -9, 4);
  b.Activate(0);
  const TaskOutput o = b.Update(0.02);
  EXPECT_NEAR(o.v_W.x(), 0.9, 1e-9);
  EXPECT_NEAR(o.v_W.y(), -0.9, 1e-9);
}

// Held 3.5 m short of its waypoint (by a teammate's avoidance at that waypoint, seed 30121), it
// flies on to the next once it has come no nearer for 10 s; while it still nears it, it keeps it.
TEST(ExplorePopTask, AWaypointItCannotNearIsPassedOver) {
  TaskBench b(TaskKind::kExplorePop);
  const Vec3 w0 = b.cfg.lawnmower_W[0], w1 = b.cfg.lawnmower_W[1];
  b.state.p_W = w0 + Vec3(3.5, 0, 0);
  b.Activate(0);
  const auto heading_to = [&](const TaskOutput& o, const Vec3& w) {
    return o.v_W.normalized().dot((w - b.state.p_W).normalized()) > 0.999;
  };
  EXPECT_TRUE(heading_to(b.Update(0.02), w0));
  EXPECT_TRUE(heading_to(b.Update(9.9), w0));
  b.state.p_W = w0 + Vec3(2.9, 0, 0);  // 0.6 m nearer at 9.9 s: progress
  EXPECT_TRUE(heading_to(b.Update(10.0), w0));
  EXPECT_TRUE(heading_to(b.Update(19.9), w0));
  b.Update(20.1);  // 10.2 s without coming nearer: passed over
  EXPECT_TRUE(heading_to(b.Update(20.12), w1));
}

TEST(ExplorePopTask, DoneOnABalloonSeenThreeTimes) {
  TaskBench b(TaskKind::kExplorePop);
  b.Activate(0);
  b.know.balloons = {Balloon(Vec3(5, 5, 3), 2)};
  EXPECT_FALSE(b.Update(1).done);
  b.know.balloons[0].sightings = 3;
  const TaskOutput o = b.Update(2);
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kBalloonDetected);
}

// A balloon a teammate flies at is its to pop: the search goes on.
TEST(ExplorePopTask, LeavesATeammatesBalloonToIt) {
  TaskBench b(TaskKind::kExplorePop);
  b.Activate(0);
  b.know.balloons = {Balloon(Vec3(5, 5, 3), 10)};
  b.know.pop_claims = {{"uav2", Vec3(5.5, 5, 3), 0.5}};
  EXPECT_FALSE(b.Update(1).done);
  b.know.pop_claims.clear();
  EXPECT_EQ(b.Update(2).event, MissionEvent::kBalloonDetected);
}

// Two distinct balloons confirmed gone, each seen 20 times (the scenario has two): done. A second
// record of one of them, 1 m off, is the same balloon.
TEST(ExplorePopTask, BalloonsDoneWhenAsManyDistinctBalloonsAreGoneAsThereAre) {
  TaskBench b(TaskKind::kExplorePop);
  b.Activate(0);
  b.know.balloons = {Balloon(Vec3(5, 5, 3), 25, true), Balloon(Vec3(6, 5, 3), 25, true)};
  EXPECT_FALSE(b.Update(1).done);
  b.know.balloons.push_back(Balloon(Vec3(-20, 5, 3), 20, true));
  const TaskOutput o = b.Update(2);
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kBalloonsDone);
}

// Two whole rounds of the three waypoints without a new believed record end the search; stray
// records (seen once or twice, far away) that each round adds are nothing new.
TEST(ExplorePopTask, BalloonsDoneAfterTwoEmptyRounds) {
  TaskBench b(TaskKind::kExplorePop);
  b.state.p_W = b.cfg.lawnmower_W[0];
  b.Activate(0);
  double t = 0;
  TaskOutput o;
  for (int round = 0; round < 2 && !o.done; ++round)
    for (size_t i = 0; i < b.cfg.lawnmower_W.size() && !o.done; ++i) {
      b.state.p_W = b.cfg.lawnmower_W[i];
      b.know.balloons.push_back(Balloon(Vec3(40, 10.0 * static_cast<double>(i), 3), 1));
      o = b.Update(t += 1);
    }
  EXPECT_TRUE(o.done);
  EXPECT_EQ(o.event, MissionEvent::kBalloonsDone);
}

}  // namespace
}  // namespace interceptor
