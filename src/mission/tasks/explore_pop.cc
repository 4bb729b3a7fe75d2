#include "mission/tasks/explore_pop.h"

#include "mission/tasks/task_util.h"

namespace interceptor {

using namespace tasks;

namespace {
// Records seen often enough to be believed: far, poor sightings add stray records every round,
// which once kept a search that had found everything going until the mission's time.
int Believed(const Knowledge& k) {
  int n = 0;
  for (const BalloonRecord& b : k.balloons) n += b.sightings >= ExplorePopTask::kBalloonSightings;
  return n;
}
}  // namespace

void ExplorePopTask::Activate(const TaskContext& c, const VehicleCommand& /*last_setpoint*/) {
  double best = 1e18;
  for (size_t i = 0; i < c.cfg.lawnmower_W.size(); ++i) {
    const double d = (c.cfg.lawnmower_W[i] - c.state.p_W).norm();
    if (d < best) best = d, next_ = i;
  }
  known_at_start_ = Believed(c.know);
  closest_ = 1e18;
  closest_t_ = c.t;
}

TaskOutput ExplorePopTask::Update(const TaskContext& c) {
  TaskOutput o;
  for (const BalloonRecord& b : c.know.balloons)
    if (!b.popped && !b.abandoned && b.sightings >= kBalloonSightings && !ClaimOn(c.know, b.p_W)) {
      o.event = MissionEvent::kBalloonDetected;
      o.done = true;
      return o;
    }
  // Done when as many distinct balloons are confirmed gone as there are (two records of one
  // balloon, both found gone, are one; and only records seen well enough count).
  BalloonTally gone;
  for (const BalloonRecord& b : c.know.balloons)
    if (b.popped && b.sightings >= kTeamPopSightings) gone.Add(b.p_W);
  if (gone.count() >= c.cfg.balloon_count) {
    o.event = MissionEvent::kBalloonsDone;
    o.done = true;
    return o;
  }
  const Vec3& goal = c.cfg.lawnmower_W[next_];
  const double to_goal = (goal - c.state.p_W).norm();
  if (to_goal < closest_ - kProgress) closest_ = to_goal, closest_t_ = c.t;
  // Not nearer for kStalled: the waypoint is someone else's now (two vehicles resuming one
  // lawn-mower at one waypoint kept each other 3.5 m from it for 530 s, the avoidance's equal
  // shares balanced: seed 30121 of the randomized campaign). On to the next one.
  const bool stalled = c.t - closest_t_ > kStalled;
  if (to_goal < kArrived || stalled) {
    next_ = (next_ + 1) % c.cfg.lawnmower_W.size();
    closest_ = 1e18;
    closest_t_ = c.t;
    if (next_ == 0) {
      // A round is over: rounds without anything new end the popping.
      const int known = Believed(c.know);
      empty_rounds_ = known == known_at_start_ ? empty_rounds_ + 1 : 0;
      known_at_start_ = known;
      if (empty_rounds_ >= kEmptyRounds) {
        o.event = MissionEvent::kBalloonsDone;
        o.done = true;
        return o;
      }
    }
  }
  o.v_W = GoTo(goal, c.state, kCruise);
  o.yaw_rate = YawTo(YawOf(goal - c.state.p_W), c.state);
  return o;
}

}  // namespace interceptor
