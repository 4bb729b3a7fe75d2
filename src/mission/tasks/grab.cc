#include "mission/tasks/grab.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "guidance/head_on.h"
#include "mission/tasks/task_util.h"

namespace interceptor {

using namespace tasks;

namespace {
constexpr double kStandoffLostMin = 20.0;  // [s] a stand-off waits at least this long unseen ...
constexpr double kStandoffLostLaps = 1.5;  // ... or this many laps of the fitted path
constexpr double kStandoffLostMax = 90.0;  // [s] ... but no longer (a speed estimate spoilt by a fall is low)
constexpr double kEngageLead = 2.0;        // [s] start the head-on push this long before the ball arrives
constexpr double kEngageMinLead = 0.15;    // [s] the basket to where the ball will pass in the time to go, or this
constexpr double kEngageMaxSpeed = 4.0;    // [m/s] ... this fast at most
constexpr double kEngageWindow = 3.5;      // [s] after which a missed pass is given up
constexpr double kEngageNear = 1.0;        // [m] the engage starts only this close to its goal
constexpr double kJudgeAt = 1.0;           // [s] before the ball arrives, the pass is judged (JudgePass)
constexpr double kDodgeSpeed = 3.0;        // [m/s] a pass given up is dodged this fast ...
constexpr double kDodgeFor = 1.5;          // [s] ... this long
constexpr double kTransitNear = 2.0;       // [m] closer to its stand-off point, a grabber waits for the ball there
// [m] the ball aimed this far above the basket's centre (the lip is low, the mouth tall)
constexpr double kAimAbove = 0.05;
constexpr double kReplanEvery = 1.0;       // [s]
constexpr double kPhaseSpeedAgrees = 0.5;  // the tracked speed round the path at least this fraction of the filter's
// [s] without a track, the last estimate goes on along the path this long at most
constexpr double kCarriedOnAtMost = 30.0;
constexpr double kMinSpeed = 0.5;  // [m/s] the ball's speed round the path, at least

// The ball's tracked phase round the path, when there is one and it is not far slower than the
// filter says: a track that has put a pass on the wrong leg fits a speed that is none (0.3 m/s of
// a 7 m/s ball). (Faster is no sign: the filter reads low after the ball hits something.)
bool PhaseUsable(const Knowledge& k, double t) {
  return k.path && k.ball_phase.valid(t) && std::abs(k.ball_phase.rate()) > kPhaseSpeedAgrees * k.ball_speed_estimate;
}
}  // namespace

GrabTask::GrabTask() : selector_(kReplanEvery), pass_(0) {}

void GrabTask::Activate(const TaskContext& c, const VehicleCommand& last_setpoint) {
  pursuit_.Reset();
  last_ = ContinueSetpoint(last_setpoint);  // pursuit: until the law's first command
  phase_ = Phase::kApproach;
  attempts_ = 0;
  selector_.ReplanNow();
  places_known_ = false;
  dodge_until_.reset();
  activated_ = c.t;
  BallPassOptions o;
  o.fit_window_s = kPassFitWindow;
  pass_ = BallPassPredictor(c.cfg.tether + c.cfg.ball_radius, o);
}

TaskOutput GrabTask::Update(const TaskContext& c) {
  TaskOutput o;
  o.priority = 3;
  // The switches must stay on: a ball that hits them and bounces out is no grab.
  if (c.basket_since) {
    // Hold the velocity: braking now would throw a bouncing ball forward, out of the mouth (the
    // landing that follows changes speed gently).
    o.v_W = c.state.v_W;
    o.yaw_rate = 0;
    if (c.state.limit_switch && c.t - *c.basket_since > kGrabConfirm) {
      o.event = MissionEvent::kGrabbed;
      o.done = true;
    }
    return o;
  }
  // Our strategy meets the ball head-on from stand-off points on the fitted path, where the
  // path has any; where it has none (no straight run-in clear of its other legs), the paper's
  // pursuit catches it from behind. Pursued below 5 m/s, the slow phase lost one ball in 16 to a
  // basket's side wall (the ball swinging 0.4-0.7 m across); waiting for a point that a path
  // never offers, a grabber hovered from 46 s to the end (seed 30157).
  const bool standoff = c.cfg.strategy == GrabStrategy::kStandoff && c.know.path.has_value() && HasStandoffPlaces(c);
  if (BallOnGround(c)) {
    o.event = MissionEvent::kBallOnGround;
    o.failed = true;
    return o;
  }
  return standoff ? Standoff(c, o) : Pursuit(c, o);
}

TaskOutput GrabTask::Pursuit(const TaskContext& c, TaskOutput& o) {
  const Detection* ball = Find(c.percepts.hand, DetectionClass::kBall);
  if (ball) {
    last_ = pursuit_.Update(ball->center_px, ball->radius_px, c.know.ball_speed_estimate, c.percepts.hand->K,
                            c.percepts.hand->X_WC.R, c.state.yaw, c.cfg.hand_frame_dt);
  }
  if (BallLostFor(c, kLostAfter, o)) return o;
  FollowLaw(last_, c.state, o);
  return o;
}

bool GrabTask::HasStandoffPlaces(const TaskContext& c) {
  if (!places_known_ || places_for_fit_ != c.know.last_fit) {
    places_known_ = true;
    places_for_fit_ = c.know.last_fit;
    // Whether a place exists does not depend on the ball's speed or where it is.
    has_places_ = !PlanStandoffs(*c.know.path, 0, 1.0, c.state.p_W, StandoffPlan(c)).empty();
  }
  return has_places_;
}

PathMotion GrabTask::BallOnPath(const TaskContext& c) const {
  const FigureEightPath& path = *c.know.path;
  PathMotion b;
  b.speed = std::max(kMinSpeed, c.know.ball_speed_estimate);
  if (PhaseUsable(c.know, c.t)) {
    b.s = c.know.ball_phase.ArcAt(path, c.t);
    b.dir = c.know.ball_phase.rate() >= 0 ? 1.0 : -1.0;
    b.speed = std::max(kMinSpeed, std::abs(c.know.ball_phase.rate()));
    return b;
  }
  // Without a track, the estimate's nearest point, carried on along the path since the ball was
  // last seen (taken as standing, a grabber waited while the ball came round and hit it from behind).
  path.DistanceTo(c.know.ball_ekf.position(), &b.s);
  b.dir = BallDirectionOnPath(c.know, b.s);
  if (c.know.ball_ekf.initialised() && c.know.last_ball_seen) {
    b.s = std::fmod(b.s + b.dir * b.speed * std::clamp(c.t - *c.know.last_ball_seen, 0.0, kCarriedOnAtMost),
                    path.length());
    if (b.s < 0) b.s += path.length();
  }
  return b;
}

StandoffParams GrabTask::StandoffPlan(const TaskContext& c) {
  StandoffParams prm;
  prm.ball_drop = 0;  // the path is the ball's own
  prm.interceptor_speed = 0.7 * c.cfg.max_speed;
  return prm;
}

void GrabTask::PlanPoint(const TaskContext& c, const PathMotion& ball) {
  if (!selector_.Update(c.t, *c.know.path, ball, c.state.p_W, StandoffPlan(c))) return;
  point_offset_W_ = LocalOffset(*c.know.path, c.know.ball_track_W, selector_.point().s);
  pass_.Reset();
}

// The hand camera's fix of the ball, and of its drone when a UAV above it is seen tethered to it.
void GrabTask::CollectFix(const TaskContext& c) {
  const Detection* b = Find(c.percepts.hand, DetectionClass::kBall);
  if (!b || b->range <= 0) return;
  TetherFix fix;
  fix.t = c.percepts.hand->t_capture;
  fix.ball_W = c.percepts.hand->X_WC.apply(b->range * b->los_C);
  fix.has_camera = true;
  fix.camera_W = c.percepts.hand->X_WC.p;
  const Vec3 above = fix.ball_W + Vec3(0, 0, c.cfg.tether);
  if (const Detection* drone = Find(c.percepts.hand, DetectionClass::kUav, &above); drone && drone->range > 0) {
    fix.drone_W = c.percepts.hand->X_WC.apply(drone->range * drone->los_C);
    fix.has_drone = TetheredAbove(fix.drone_W, fix.ball_W, c.percepts.hand->X_WC.p, c.cfg.tether + c.cfg.ball_radius);
  }
  pass_.AddFix(selector_.point(), fix);
}

// Where the basket should meet the ball: the predicted pass, else the point where the ball passed
// on earlier laps.
Vec3 GrabTask::AimPoint(const TaskContext& c, const PathMotion& ball) {
  const StandoffPoint& point = selector_.point();
  Vec3 target = pass_.Pass(c.t, *c.know.path, ball, point).value_or(Vec3(point.p_W + point_offset_W_));
  target.z() -= kAimAbove;
  return target;
}

TaskOutput GrabTask::Standoff(const TaskContext& c, TaskOutput& o) {
  const FigureEightPath& path = *c.know.path;
  // Waiting on the path is waiting for the ball to come by: unseen for more than a lap and a
  // half (counted from the start of the task at the earliest), it is not coming.
  const double lap = path.length() / std::max(kMinSpeed, c.know.ball_speed_estimate);
  const double unseen = c.t - std::max(c.know.last_ball_seen.value_or(activated_), activated_);
  if (unseen > std::clamp(kStandoffLostLaps * lap, kStandoffLostMin, kStandoffLostMax)) {
    o.event = MissionEvent::kBallLost;
    o.failed = true;
    return o;
  }
  if (dodge_until_ && c.t < *dodge_until_) {
    o.v_W = dodge_v_W_;
    o.yaw_rate = 0;
    return o;
  }
  const PathMotion ball = BallOnPath(c);
  if (phase_ == Phase::kApproach) {
    PlanPoint(c, ball);
    if (!selector_.has_point()) {
      // None to be reached in time now: wait out of the ball's way, watching where it is, until
      // the next lap offers one (chasing a ball this fast from behind loses it).
      o.v_W = GoTo(ClearOfTargetPath(c.state.p_W, c.know), c.state, c.cfg.max_speed);
      o.yaw_rate = YawTo(YawOf(c.know.ball_ekf.position() - c.state.p_W), c.state);
      return o;
    }
  }
  const double ttg = ball.AheadTo(selector_.point().s, path.length()) / ball.speed;
  CollectFix(c);
  const Vec3 target = AimPoint(c, ball);
  // The vehicle's centre from the basket's, level and facing the ball.
  const Vec3 goal = target - c.cfg.arm_reach * selector_.point().facing_W - Vec3(0, 0, -c.cfg.arm_drop);
  if (phase_ == Phase::kApproach)
    Approach(c, ball, goal, ttg, o);
  else
    Engage(c, goal, ttg, o);
  return o;
}

void GrabTask::Approach(const TaskContext& c, const PathMotion& ball, const Vec3& goal, double ttg, TaskOutput& o) {
  o.v_W = GoTo(goal, c.state, c.cfg.max_speed);
  // On the way there, out of the ball's way: where the ball will be in the next seconds (on its
  // path at its speed) and where this vehicle will be (at its command) must not meet.
  if ((goal - c.state.p_W).norm() > kTransitNear) {
    BallWayClearance clear;
    clear.speed = kCruise;
    if (const auto aside = StepAsideFromBall(*c.know.path, ball, c.state.p_W, o.v_W, clear)) o.v_W = *aside;
  }
  o.yaw_rate = YawTo(YawOf(selector_.point().facing_W), c.state);
  if (ttg >= kEngageLead) return;
  if ((goal - c.state.p_W).norm() < kEngageNear) {
    phase_ = Phase::kEngage;
    engage_start_ = c.t;
    judged_ = false;
    pursuit_.Reset();
  } else {
    selector_.Drop();  // not there in time: the next one
  }
}

// The basket held where the ball will pass, moved there quickly as the fit of the swing sharpens;
// the ball brings the closing speed.
void GrabTask::Engage(const TaskContext& c, const Vec3& goal, double ttg, TaskOutput& o) {
  o.v_W = LagCompensatedVelocity(goal - c.state.p_W, c.state.v_W, c.cfg.velocity_rise, ttg, kEngageMinLead,
                                 kEngageMaxSpeed);
  o.yaw_rate = YawTo(YawOf(selector_.point().facing_W), c.state);
  // A second out, the pass is judged once: a ball swinging across, or a basket that cannot reach
  // the aim, is dodged rather than touched, and the next point is chosen after the dodge.
  if (!judged_ && ttg <= kJudgeAt) {
    judged_ = true;
    const PassVerdict verdict = JudgePass(selector_.point().facing_W, c.know.ball_ekf.velocity(), goal - c.state.p_W);
    if (verdict != PassVerdict::kStay) {
      dodge_v_W_ =
          DodgeBall(c.know.ball_ekf.position() - c.state.p_W, c.know.ball_ekf.velocity() - c.state.v_W, kDodgeSpeed);
      dodge_until_ = c.t + kDodgeFor;
      o.v_W = dodge_v_W_;
      EndPass(MissionEvent::kPassGivenUp, o);
      return;
    }
  }
  if (c.t - engage_start_ > kEngageWindow) EndPass(MissionEvent::kPassMissed, o);
}

// A pass over, given up or missed, counts toward kMaxAttempts; the next point is chosen afresh.
void GrabTask::EndPass(MissionEvent why, TaskOutput& o) {
  phase_ = Phase::kApproach;
  selector_.Drop();
  if (++attempts_ >= kMaxAttempts) {
    o.event = MissionEvent::kGrabMissed;
    o.failed = true;
  } else {
    o.event = why;
  }
}

}  // namespace interceptor
