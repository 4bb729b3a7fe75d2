#include "mission/tasks/pop.h"

#include <cmath>
#include <vector>

#include "mission/tasks/explore_pop.h"
#include "mission/tasks/task_util.h"

namespace interceptor {

using namespace tasks;

namespace {
// Algorithm 2 on a balloon: at kSpeed, without the terminal push.
PursuitParams BalloonPursuit() {
  PursuitParams pp;
  pp.v_excess = PopTask::kSpeed;
  pp.fill_fraction = 10;  // no push for balloons
  return pp;
}
}  // namespace

PopTask::PopTask() : law_(BalloonPursuit()) {}

bool IsThisBalloon(const Detections& h, const Detection& d, const Vec3& b_W) {
  if (d.cls != DetectionClass::kBalloon) return false;
  const Vec3 seen = h.X_WC.apply(d.range * d.los_C);
  const Vec3 b_C = h.X_WC.inverse().apply(b_W);
  const double expected_range = b_C.norm();
  // Along the ray, the range may be off by a share of itself; a balloon farther behind is another.
  const bool in_range =
      d.range < PopTask::kConfirmRange &&
      std::abs(d.range - expected_range) < PopTask::kConfirmRadius + PopTask::kConfirmRangeShare * expected_range;
  return (seen - b_W).norm() < PopTask::kConfirmRadius ||
         (d.los_C.dot(b_C / expected_range) > std::cos(PopTask::kConfirmAngle) && in_range);
}

void PopTask::Activate(const TaskContext& c, const VehicleCommand& /*last_setpoint*/) {
  std::vector<Vec3> ps;
  std::vector<bool> done;
  for (const BalloonRecord& b : c.know.balloons) {
    ps.push_back(b.p_W);
    // A lone sighting is no balloon.
    done.push_back(b.popped || b.abandoned || b.sightings < ExplorePopTask::kBalloonSightings ||
                   ClaimOn(c.know, b.p_W));
  }
  const int nearest = NearestFirst(c.state.p_W, ps, done);
  target_id_ = nearest < 0 ? -1 : c.know.balloons[static_cast<size_t>(nearest)].id;
  phase_ = Phase::kApproach;
  phase_start_ = started_ = c.t;
  seen_ = false;
  law_.Reset();
}

TaskOutput PopTask::Update(const TaskContext& c) {
  TaskOutput o;
  o.priority = 1;
  // The balloon by its id: records merge and move while it flies (by index, it once went on with
  // another balloon's record, or past the end of the list).
  const int index = BalloonIndex(c.know, target_id_);
  if (index < 0) {
    o.done = true;
    return o;
  }
  const auto i = static_cast<size_t>(index);
  const BalloonRecord& b = c.know.balloons[i];
  // A teammate popped it meanwhile: on to the next, claiming nothing.
  if (b.popped) {
    o.event = MissionEvent::kPoppedByTeam;
    o.done = true;
    return o;
  }
  // Two vehicles went for one balloon (claims cross on the bus): the later claim, or at one
  // time the later name, leaves it.
  if (const PopClaim* other = ClaimOn(c.know, b.p_W);
      other && (other->since < started_ || (other->since == started_ && other->uav < c.cfg.uav))) {
    o.event = MissionEvent::kPopYielded;
    o.done = true;
    return o;
  }
  // However it goes, a pop ends: this balloon is given up and the search goes on.
  if (c.t - started_ > kTimeout) {
    GiveUp(i, o);
    return o;
  }
  switch (phase_) {
    case Phase::kApproach: Approach(c, b, i, o); break;
    case Phase::kServo: Servo(c, b, o); break;
    case Phase::kReturn: Return(c, b, i, o); break;
  }
  return o;
}

std::optional<Vec3> PopTask::Claim(const Knowledge& know) const {
  const int index = BalloonIndex(know, target_id_);
  if (index < 0) return std::nullopt;
  return know.balloons[static_cast<size_t>(index)].p_W;
}

void PopTask::GiveUp(size_t index, TaskOutput& o) const {
  o.event = MissionEvent::kPopFailed;
  o.failed = true;
  o.balloon = BalloonVerdict{.index = index, .abandoned = true};
}

void PopTask::Approach(const TaskContext& c, const BalloonRecord& b, size_t index, TaskOutput& o) {
  const Vec3 goal_dir = Vec3(b.p_W.x() - c.state.p_W.x(), b.p_W.y() - c.state.p_W.y(), 0);
  if (approach_.isZero() || (c.state.p_W - b.p_W).norm() > 2 * kApproach) {
    const Vec3 d = goal_dir.norm() > 1e-3 ? Vec3(goal_dir.normalized()) : Vec3::UnitX();
    approach_ = b.p_W - kApproach * d;
    approach_.z() = b.p_W.z() + c.cfg.arm_drop;
  }
  o.v_W = GoTo(approach_, c.state, c.cfg.max_speed);
  if (c.t - phase_start_ > kApproachTimeout) {
    GiveUp(index, o);
    return;
  }
  const double yaw_des = YawOf(b.p_W - approach_);
  o.yaw_rate = YawTo(yaw_des, c.state);
  if ((approach_ - c.state.p_W).norm() < 0.6 && std::abs(WrapAngle(yaw_des - c.state.yaw)) < 0.12) {
    phase_ = Phase::kServo;
    pass_ = BalloonPassTest(approach_, b.p_W);
    last_seen_ = c.t;
    law_.Reset();
  }
}

void PopTask::Servo(const TaskContext& c, const BalloonRecord& b, TaskOutput& o) {
  // Only this balloon steers the servo: another one in view kept the pop going after this one
  // burst (never unseen, never passed) and led the vehicle to it, past the timeout.
  const Detection* d = Find(c.percepts.hand, DetectionClass::kBalloon, &b.p_W);
  if (d && IsThisBalloon(*c.percepts.hand, *d, b.p_W)) {
    last_ = law_.Update(d->center_px, d->radius_px, 0.0, c.percepts.hand->K, c.percepts.hand->X_WC.R, c.state.yaw,
                        c.cfg.hand_frame_dt);
    last_seen_ = c.t;
    seen_ = true;
  }
  if (last_.valid) {
    o.v_W = last_.v_W;
    o.yaw_rate = last_.yaw_rate;
  } else {
    o.v_W = kSpeed * (b.p_W - c.state.p_W).normalized();
  }
  // Hold the balloon's height: the needles are just below the CoM.
  o.v_W.z() = 0.8 * (b.p_W.z() + c.cfg.arm_drop - c.state.p_W.z());
  const bool passed = pass_.Update(c.state.p_W);
  if ((passed && c.t - last_seen_ > kUnseenPass) || c.t - last_seen_ > kUnseenGiveUp) {
    phase_ = Phase::kReturn;
    look_start_.reset();
  }
}

void PopTask::Return(const TaskContext& c, const BalloonRecord& b, size_t index, TaskOutput& o) {
  o.v_W = GoTo(approach_, c.state, 4.0);
  o.yaw_rate = YawTo(YawOf(b.p_W - approach_), c.state);
  if ((approach_ - c.state.p_W).norm() >= 0.8) return;
  if (!look_start_) look_start_ = c.t, still_there_ = false;
  // Still there if a balloon is seen where this one should be.
  if (const Detections* h = c.percepts.hand)
    for (const Detection& d : h->items)
      if (IsThisBalloon(*h, d, b.p_W)) still_there_ = true;
  if (c.t - *look_start_ <= kLook) return;
  if (!still_there_ && !seen_) {
    // Gone before this vehicle came near: a teammate's pop, seen from here as a record whose
    // estimate can lie metres from the teammate's (uav2's, 4.2 m off, was counted as a sixth
    // balloon and the team landed with one standing: seed 30181 of the randomized campaign).
    // Closed, and told to nobody (tests/mission/pop_task_test.cc,
    // PopTask.ABalloonGoneBeforeTheServoSawItIsNoPop).
    o.event = MissionEvent::kPoppedByTeam;
    o.done = true;
    o.balloon = BalloonVerdict{.index = index, .found_gone = true};
  } else if (!still_there_) {
    o.event = MissionEvent::kPopped;
    o.done = true;
    o.balloon = BalloonVerdict{.index = index, .popped = true};
    // Told to the team only for a balloon seen often enough to be sure of where it was: a stray
    // record seen a few times (a far, poor estimate of a balloon already known elsewhere) is
    // found "gone" too, and would count one balloon twice.
    if (b.sightings >= ExplorePopTask::kTeamPopSightings) o.event_point_W = b.p_W;
  } else if (b.attempts + 1 >= kMaxAttempts) {
    o.event = MissionEvent::kPopFailed;
    o.failed = true;
    o.balloon = BalloonVerdict{.index = index, .attempt = true, .abandoned = true};
  } else {
    o.balloon = BalloonVerdict{.index = index, .attempt = true};  // and once more
    phase_ = Phase::kApproach;
    phase_start_ = c.t;
  }
}

}  // namespace interceptor
