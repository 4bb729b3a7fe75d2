#include "mission/tasks/grab.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "mission/tasks/task_util.h"

namespace interceptor {

using namespace tasks;

namespace {
constexpr double kStandoffLostMin = 20.0;    // [s] a stand-off waits at least this long unseen ...
constexpr double kStandoffLostLaps = 1.5;    // ... or this many laps of the fitted path
constexpr double kStandoffLostMax = 90.0;    // [s] ... but no longer (a speed estimate spoilt by a fall is low)
constexpr double kEngageLead = 2.0;          // [s] start the head-on push this long before the ball arrives
constexpr double kEngageMinLead = 0.15;      // [s] the basket to where the ball will pass in the time to go, or this
constexpr double kEngageMaxSpeed = 4.0;      // [m/s] ... this fast at most
constexpr double kEngageWindow = 3.5;        // [s] after which a missed pass is given up
constexpr double kEngageNear = 1.0;          // [m] the engage starts only this close to its goal
constexpr double kPassFixesFrom = 14.0;      // [m] the ball's fixes closer than this along the straight predict its pass
constexpr double kDroneAcrossSlack = 0.3;    // [m] a UAV seen within the tether's length and this of the ball ...
constexpr double kDroneRangeError = 0.15;    // ... and along the line of sight this fraction of the range more is its drone
constexpr double kFixOffLine = 3.0;          // [m] farther from the stand-off's line, a ball fix is not the ball
constexpr double kPassFixesFresh = 0.5;      // [s] the latest fix of the ball at most this old for a prediction
constexpr double kPassHorizon = 3.0;         // [s] the farthest a pass is predicted
constexpr double kPassStep = 0.02;           // [s]
constexpr double kPassSmoothing = 0.2;       // [s] time constant of the predicted pass's smoothing
constexpr double kTransitNear = 2.0;         // [m] closer to its stand-off point, a grabber waits for the ball there
constexpr double kTransitHorizon = 3.0;      // [s] on the way, the ball's way is kept clear this far ahead ...
constexpr double kTransitClearance = 3.0;    // [m] ... by this much
constexpr double kTransitStep = 0.1;         // [s]
constexpr double kAimAbove = 0.05;           // [m] the ball aimed this far above the basket's centre (the lip is low, the mouth tall)
constexpr double kLocalFitWindow = 1.5;      // [m] of arc: measurements that tell where the ball passes a point
constexpr size_t kLocalFitSamples = 600;     // the latest measurements only (a minute at 10 Hz): the swing changes with the speed
constexpr size_t kLocalFitMinPoints = 5;
constexpr double kReplanEvery = 1.0;         // [s]
constexpr double kPhaseSpeedAgrees = 0.5;    // the tracked speed round the path at least this fraction of the filter's
constexpr double kCarriedOnAtMost = 30.0;    // [s] without a track, the last estimate goes on along the path this long at most
constexpr double kMinSpeed = 0.5;            // [m/s] the ball's speed round the path, at least

// The ball's tracked phase round the path, when there is one and it is not far slower than the
// filter says: a track that has put a pass on the wrong leg fits a speed that is none (0.3 m/s of
// a 7 m/s ball). (Faster is no sign: the filter reads low after the ball hits something.)
bool PhaseUsable(const Knowledge& k, double t) {
  return k.path && k.ball_phase.valid(t) && std::abs(k.ball_phase.rate()) > kPhaseSpeedAgrees * k.ball_speed_estimate;
}
}  // namespace

// The fitted eight is planar; the ball is not: it swings out and up in the turns, and on the
// straights that follow it swings across as a pendulum, the same way at every lap.
Vec3 LocalOffset(const FigureEightPath& path, const std::vector<Vec3>& track_W, double s) {
  std::array<std::vector<double>, 3> d;
  const size_t first = track_W.size() > kLocalFitSamples ? track_W.size() - kLocalFitSamples : 0;
  for (size_t i = first; i < track_W.size(); ++i) {
    double sp = 0;
    path.DistanceTo(track_W[i], &sp);
    double ds = std::abs(sp - s);
    ds = std::min(ds, path.length() - ds);
    if (ds > kLocalFitWindow) continue;
    const Vec3 off = track_W[i] - path.Position(sp);
    for (int k = 0; k < 3; ++k) d[static_cast<size_t>(k)].push_back(off[k]);
  }
  if (d[0].size() < kLocalFitMinPoints) return Vec3::Zero();
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    auto& v = d[static_cast<size_t>(k)];
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    out[k] = v[v.size() / 2];
  }
  return out;
}

bool TetheredAbove(const Vec3& drone_W, const Vec3& ball_W, const Vec3& camera_W, double length) {
  const Vec3 rel = drone_W - ball_W, los = (ball_W - camera_W).normalized();
  const double along = rel.dot(los), range = (ball_W - camera_W).norm();
  return rel.z() > 0 && (rel - along * los).norm() < length + kDroneAcrossSlack &&
         std::abs(along) < length + kDroneRangeError * range;
}

GrabTask::GrabTask() : fitter_([] {
  TetheredBallFitOptions o;
  o.window_s = kPassFitWindow;
  return o;
}()) {}

void GrabTask::Activate(const TaskContext& c) {
  pursuit_.Reset();
  phase_ = Phase::kApproach;
  attempts_ = 0;
  last_plan_.reset();
  activated_ = c.t;
  fixes_.clear();
  last_fit_.reset();
  pass_t_.reset();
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
  // Our strategy picks the law by the target's speed: the paper's pursuit catches a slow target
  // from behind; a fast one it cannot catch up with, and is met head-on from the fitted path. The
  // speed is the faster of the one round the fitted path, where it is tracked (the filter's
  // swings with the ball), and the filter's (a track restarted on a pass or two reads low).
  const double target_speed = c.know.path && c.know.ball_phase.valid(c.t)
                                  ? std::max(std::abs(c.know.ball_phase.rate()), c.know.ball_speed_estimate)
                                  : c.know.ball_speed_estimate;
  const bool standoff =
      c.cfg.strategy == GrabStrategy::kStandoff && c.know.path.has_value() && target_speed > kPursueBelow;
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

GrabTask::OnPath GrabTask::BallOnPath(const TaskContext& c) const {
  const FigureEightPath& path = *c.know.path;
  OnPath b;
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
  if (c.know.ball_ekf.initialised() && c.know.last_ball_seen > -1e8) {
    b.s = std::fmod(b.s + b.dir * b.speed * std::clamp(c.t - c.know.last_ball_seen, 0.0, kCarriedOnAtMost), path.length());
    if (b.s < 0) b.s += path.length();
  }
  return b;
}

void GrabTask::PlanPoint(const TaskContext& c, const OnPath& ball) {
  if (have_point_ && last_plan_ && c.t - *last_plan_ <= kReplanEvery) return;
  StandoffParams prm;
  prm.ball_drop = 0;  // the path is the ball's own
  prm.interceptor_speed = 0.7 * c.cfg.max_speed;
  const auto pts = PlanStandoffs(*c.know.path, ball.s, ball.speed, c.state.p_W, prm, ball.dir);
  // Keep the current point while it stays feasible: switching costs the wait. (Once there, the
  // chosen point is no longer "feasible" by the planner's margin: keep it.)
  bool keep = false;
  if (have_point_)
    for (const auto& p : pts)
      if (std::abs(p.s - point_.s) < 1e-6) keep = true, point_ = p;
  if (!keep && !pts.empty() && pts.front().feasible) {
    point_ = pts.front();
    have_point_ = true;
    point_offset_W_ = LocalOffset(*c.know.path, c.know.ball_track_W, point_.s);
    fixes_.clear();
    last_fit_.reset();
    pass_t_.reset();
  }
  last_plan_ = c.t;
}

void GrabTask::CollectFix(const TaskContext& c) {
  const Detection* b = Find(c.percepts.hand, DetectionClass::kBall);
  if (!b || b->range <= 0) return;
  const Vec3& f = point_.facing_W;
  TetherFix fix;
  fix.t = c.percepts.hand->t_capture;
  fix.ball_W = c.percepts.hand->X_WC.apply(b->range * b->los_C);
  fix.has_camera = true;
  fix.camera_W = c.percepts.hand->X_WC.p;
  const double along = (fix.ball_W - point_.p_W).dot(f);
  const Vec3 above = fix.ball_W + Vec3(0, 0, c.cfg.tether);
  if (const Detection* drone = Find(c.percepts.hand, DetectionClass::kUav, &above); drone && drone->range > 0) {
    fix.drone_W = c.percepts.hand->X_WC.apply(drone->range * drone->los_C);
    fix.has_drone = TetheredAbove(fix.drone_W, fix.ball_W, c.percepts.hand->X_WC.p, c.cfg.tether + c.cfg.ball_radius);
  }
  // A false detection lies anywhere along its ray: not near the line the ball comes down.
  const Vec3 off = fix.ball_W - point_.p_W - along * f;
  if (along > 0 && along < kPassFixesFrom && off.norm() < kFixOffLine && (fixes_.empty() || fix.t > fixes_.back().t))
    fixes_.push_back(fix);
}

Vec3 GrabTask::AimPoint(const TaskContext& c, const OnPath& ball) {
  Vec3 target = point_.p_W + point_offset_W_;
  if (const auto pass = PredictPass(c, ball)) {
    // Each frame's prediction is noisy by a decimetre or two: smoothed over a few frames.
    const double a = !pass_t_ ? 1.0 : std::min(1.0, (c.t - *pass_t_) / kPassSmoothing);
    pass_W_ = !pass_t_ ? *pass : Vec3(pass_W_ + a * (*pass - pass_W_));
    pass_t_ = c.t;
    target = pass_W_;
  } else if (pass_t_ && c.t - *pass_t_ < kPassFixesFresh) {
    target = pass_W_;
  }
  target.z() -= kAimAbove;
  return target;
}

TaskOutput GrabTask::Standoff(const TaskContext& c, TaskOutput& o) {
  const FigureEightPath& path = *c.know.path;
  // Waiting on the path is waiting for the ball to come by: unseen for more than a lap and a
  // half (counted from the start of the task at the earliest), it is not coming.
  const double lap = path.length() / std::max(kMinSpeed, c.know.ball_speed_estimate);
  const double unseen = c.t - std::max(c.know.last_ball_seen, activated_);
  if (unseen > std::clamp(kStandoffLostLaps * lap, kStandoffLostMin, kStandoffLostMax)) {
    o.event = MissionEvent::kBallLost;
    o.failed = true;
    return o;
  }
  const OnPath ball = BallOnPath(c);
  if (phase_ == Phase::kApproach) {
    PlanPoint(c, ball);
    if (!have_point_) {
      // None to be reached in time now: wait out of the ball's way, watching where it is, until
      // the next lap offers one (chasing a ball this fast from behind loses it).
      o.v_W = GoTo(ClearOfTargetPath(c.state.p_W, c.know), c.state, c.cfg.max_speed);
      o.yaw_rate = YawTo(YawOf(c.know.ball_ekf.position() - c.state.p_W), c.state);
      return o;
    }
  }
  double ahead = std::fmod(ball.dir * (point_.s - ball.s), path.length());
  if (ahead < 0) ahead += path.length();
  const double ttg = ahead / ball.speed;
  CollectFix(c);
  const Vec3 target = AimPoint(c, ball);
  // The vehicle's centre from the basket's, level and facing the ball.
  const Vec3 goal = target - c.cfg.arm_reach * point_.facing_W - Vec3(0, 0, -c.cfg.arm_drop);
  if (phase_ == Phase::kApproach)
    Approach(c, ball, goal, ttg, o);
  else
    Engage(c, goal, ttg, o);
  return o;
}

void GrabTask::Approach(const TaskContext& c, const OnPath& ball, const Vec3& goal, double ttg, TaskOutput& o) {
  const FigureEightPath& path = *c.know.path;
  o.v_W = GoTo(goal, c.state, c.cfg.max_speed);
  // On the way there, out of the ball's way: where the ball will be in the next seconds (on its
  // path at its speed) and where this vehicle will be (at its command) must not meet.
  if ((goal - c.state.p_W).norm() > kTransitNear) {
    for (double tau = 0; tau <= kTransitHorizon; tau += kTransitStep) {
      const Vec3 ball_then = path.Position(ball.s + ball.dir * ball.speed * tau);
      const Vec3 me_then = c.state.p_W + tau * o.v_W;
      Vec3 away = me_then - ball_then;
      away.z() = 0;
      if (away.norm() < kTransitClearance) {
        // Off sideways from the ball's way there, at cruise speed, until it has passed.
        Vec3 side = Vec3::UnitZ().cross(path.Tangent(ball.s + ball.dir * ball.speed * tau));
        side.z() = 0;
        if (side.dot(c.state.p_W - ball_then) < 0) side = -side;
        o.v_W = kCruise * side.normalized();
        break;
      }
    }
  }
  o.yaw_rate = YawTo(YawOf(point_.facing_W), c.state);
  if (ttg >= kEngageLead) return;
  if ((goal - c.state.p_W).norm() < kEngageNear) {
    phase_ = Phase::kEngage;
    engage_start_ = c.t;
    pursuit_.Reset();
  } else {
    have_point_ = false;  // not there in time: the next one
  }
}

void GrabTask::Engage(const TaskContext& c, const Vec3& goal, double ttg, TaskOutput& o) {
  // The basket held where the ball will pass, moved there quickly as the fit of the swing
  // sharpens; the ball brings the closing speed. The velocity that, through the autopilot's
  // first-order lag, carries the vehicle there when the ball arrives (a proportional law on the
  // error overshoots behind the lag).
  const Vec3 err = goal - c.state.p_W;
  const double tau = c.cfg.velocity_rise / std::log(10.0), T = std::max(ttg, kEngageMinLead);
  const double k = tau * (1 - std::exp(-T / tau));
  o.v_W = (err - k * c.state.v_W) / (T - k);
  if (o.v_W.norm() > kEngageMaxSpeed) o.v_W *= kEngageMaxSpeed / o.v_W.norm();
  o.yaw_rate = YawTo(YawOf(point_.facing_W), c.state);
  if (c.t - engage_start_ <= kEngageWindow) return;
  phase_ = Phase::kApproach;
  have_point_ = false;
  if (++attempts_ >= kMaxAttempts) {
    o.event = MissionEvent::kGrabMissed;
    o.failed = true;
  } else {
    o.event = MissionEvent::kPassMissed;
  }
}

// Where the ball will cross the plane of the stand-off point (facing the ball), from the latest
// fixes: the anchor flies on along the path at the tracked speed.
std::optional<Vec3> GrabTask::PredictPass(const TaskContext& c, const OnPath& ball) {
  if (fixes_.empty() || c.t - fixes_.back().t > kPassFixesFresh) return std::nullopt;
  const FigureEightPath& path = *c.know.path;
  const Vec3& f = point_.facing_W;
  const double t0 = fixes_.back().t;
  // The anchor's displacement along the path from t0 (its arc length moves like the ball's).
  const double s0 = ball.s - ball.dir * ball.speed * (c.t - t0);
  const auto shift = [&](double t) {
    return Vec3(path.Position(s0 + ball.dir * ball.speed * (t - t0)) - path.Position(s0));
  };
  TetheredBallParams prm;
  prm.length = c.cfg.tether + c.cfg.ball_radius;
  const auto est = fitter_.Fit(fixes_, f, shift, prm, last_fit_ ? &*last_fit_ : nullptr);
  if (!est) return std::nullopt;
  last_fit_ = est;
  const Vec3 shift_est = shift(est->t);
  const auto anchor = [&](double t) { return Vec3(est->anchor_W + shift(t) - shift_est); };
  BallState x = est->ball;
  for (double t = t0; t < t0 + kPassHorizon; t += kPassStep) {
    const BallState next = PredictTetheredBall(x, t, t + kPassStep, anchor, prm);
    const double a = (x.p_W - point_.p_W).dot(f), b = (next.p_W - point_.p_W).dot(f);
    if (a > 0 && b <= 0) return Vec3(x.p_W + (a / (a - b)) * (next.p_W - x.p_W));
    x = next;
  }
  return std::nullopt;
}

}  // namespace interceptor
