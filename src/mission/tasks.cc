#include "mission/tasks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "estimation/standoff.h"
#include "estimation/tethered_ball.h"
#include "guidance/los_laws.h"

namespace interceptor {

namespace {

constexpr double kSkid = 0.26;               // [m] CoM above the ground when landed
constexpr double kCruise = 3.0;              // [m/s] exploration speed
constexpr double kGoToGain = 0.9;            // [1/s]
constexpr double kYawGain = 1.5;             // [1/s]
constexpr double kArrived = 0.8;             // [m]
constexpr double kDetectHits = 3;            // consecutive frames to call a detection
constexpr double kTrackLostAfter = 3.0;      // [s]
constexpr double kGrabLostAfter = 1.5;       // [s]
constexpr double kStandoffLostMin = 20.0;    // [s] a stand-off waits at least this long unseen ...
constexpr double kStandoffLostLaps = 1.5;    // ... or this many laps of the fitted path
constexpr double kStandoffLostMax = 90.0;    // [s] ... but no longer (a speed estimate spoilt by a fall is low)
constexpr double kBallOnGroundFor = 1.5;     // [s] seen on the ground this long: it fell off its tether
constexpr double kEngageLead = 2.0;          // [s] start the head-on push this long before the ball arrives
constexpr double kEngageMinLead = 0.15;      // [s] the basket to where the ball will pass in the time to go, or this
constexpr double kEngageMaxSpeed = 4.0;      // [m/s] ... this fast at most
constexpr double kPassFixesFrom = 14.0;       // [m] the ball's fixes closer than this along the straight predict its pass
constexpr double kDroneAcrossSlack = 0.3;    // [m] a UAV seen within the tether's length and this of the ball ...
constexpr double kDroneRangeError = 0.15;    // ... and along the line of sight this fraction of the range more is its drone
constexpr double kFixOffLine = 3.0;          // [m] farther from the stand-off's line, a ball fix is not the ball
constexpr double kPassFixesFresh = 0.5;      // [s] the latest fix of the ball at most this old for a prediction
constexpr double kPassHorizon = 3.0;         // [s] the farthest a pass is predicted
constexpr double kPassStep = 0.02;           // [s]
constexpr double kPassFitWindow = 0.6;       // [s] of the latest fixes that the tethered ball's model is fitted to
constexpr double kPassSmoothing = 0.2;       // [s] time constant of the predicted pass's smoothing
constexpr double kTransitNear = 2.0;         // [m] closer to its stand-off point, a grabber waits for the ball there
constexpr double kTransitHorizon = 3.0;      // [s] on the way, the ball's way is kept clear this far ahead ...
constexpr double kTransitClearance = 3.0;    // [m] ... by this much
constexpr double kTransitStep = 0.1;         // [s]
constexpr double kAimAbove = 0.05;           // [m] the ball aimed this far above the basket's centre (the lip is low, the mouth tall)
constexpr double kEngageWindow = 3.5;        // [s] after which a missed pass is given up
constexpr int kMaxGrabAttempts = 10;
constexpr double kGrabConfirm = 0.5;         // [s] limit switches on this long
constexpr double kCarryAccel = 0.8;          // [m/s^2] speed changes while carrying the ball
constexpr double kCarrySpeed = 3.0;          // [m/s]
constexpr double kLocalFitWindow = 1.5;      // [m] of arc: measurements that tell where the ball passes a point
constexpr size_t kLocalFitSamples = 600;     // the latest measurements only (a minute at 10 Hz): the swing changes with the speed
constexpr size_t kLocalFitMinPoints = 5;
constexpr double kPursueBelow = 5.0;         // [m/s] slower targets are pursued (Algorithm 2), faster met head-on
constexpr double kReplanEvery = 1.0;         // [s]
constexpr double kPhaseSpeedAgrees = 0.5;    // the tracked speed round the path at least this fraction of the filter's
constexpr double kCarriedOnAtMost = 30.0;    // [s] without a track, the last estimate goes on along the path this long at most
constexpr double kStandbyClearance = 5.0;    // [m] a standby point this far (horizontally) from where the ball flew
constexpr double kStandbyReplan = 2.0;       // [s]
constexpr double kStandbyLookAhead = 4.0;    // [m] farther from its point, a vehicle faces where it flies
constexpr double kLandingAltitude = 4.0;     // [m] hover above the spot before descending
constexpr double kLandingAligned = 0.4;      // [m]
constexpr double kMaxPadCorrection = 1.5;    // [m] the most the zone's marking moves the landing spot
constexpr double kPopApproach = 5.0;         // [m] start the servo this far from the balloon
constexpr double kPopSpeed = 1.8;            // [m/s]
constexpr double kPopUnseenPass = 1.0;       // [s] the balloon out of view this long, and passed
constexpr double kPopLook = 1.5;             // [s] looking for the balloon back at the registered point
constexpr double kPopConfirmRadius = 2.0;    // [m] a balloon seen this close means it is still there
constexpr double kPopConfirmAngle = 0.35;    // [rad] ... or seen in its direction
constexpr double kPopConfirmRange = 15.0;    // [m] within this range
constexpr int kMaxPopAttempts = 2;
constexpr int kBalloonSightings = 3;         // sightings before a balloon is believed
constexpr int kTeamPopSightings = 20;  // a confirmed pop the team counts
constexpr double kPopTimeout = 60;     // [s] the longest one balloon's pop may take
constexpr double kPopApproachTimeout = 40.0; // [s] an unreachable balloon is abandoned

double Altitude(const VehicleState& s) { return s.p_W.z() - kSkid; }

Vec3 GoTo(const Vec3& goal, const VehicleState& s, double v_max) {
  Vec3 v = kGoToGain * (goal - s.p_W);
  if (v.norm() > v_max) v *= v_max / v.norm();
  return v;
}

double YawTo(double yaw_des, const VehicleState& s) { return std::clamp(kYawGain * WrapAngle(yaw_des - s.yaw), -1.2, 1.2); }
double YawOf(const Vec3& d) { return std::atan2(d.y(), d.x()); }

const Detection* Find(const Detections* d, DetectionClass cls, const Vec3* near_W = nullptr) {
  if (!d) return nullptr;
  const Detection* best = nullptr;
  double best_score = 1e18;
  for (const Detection& x : d->items) {
    if (x.cls != cls) continue;
    double score = -x.confidence;
    if (near_W && x.range > 0) score = (d->X_WC.apply(x.range * x.los_C) - *near_W).norm();
    if (score < best_score) {
      best_score = score;
      best = &x;
    }
  }
  return best;
}

// A balloon detection that is the balloon estimated at b_W: seen near the estimate, or in its
// direction (the estimate's error is mostly along the line of sight).
bool IsThisBalloon(const Detections& h, const Detection& d, const Vec3& b_W) {
  if (d.cls != DetectionClass::kBalloon) return false;
  const Vec3 seen = h.X_WC.apply(d.range * d.los_C);
  const Vec3 expected_C = h.X_WC.inverse().apply(b_W).normalized();
  return (seen - b_W).norm() < kPopConfirmRadius ||
         (d.los_C.dot(expected_C) > std::cos(kPopConfirmAngle) && d.range < kPopConfirmRange);
}

// ---------------------------------------------------------------------------------------------

class TakeoffTask final : public Task {
 public:
  TaskKind kind() const override { return TaskKind::kTakeoff; }
  void Activate(const TaskContext&) override {}
  TaskOutput Update(const TaskContext& c) override {
    TaskOutput o;
    o.mode = FlightMode::kTakeoff;
    o.takeoff_altitude = c.cfg.takeoff_altitude;
    if (c.state.airborne && Altitude(c.state) > c.cfg.takeoff_altitude - 0.3 && c.state.arm_extended) {
      o.done = true;
      o.event = "takeoff_done";
    }
    return o;
  }
};

// Hold in the air (kHold), or rest on the ground with the arm in after landing (kIdle): both
// only ask the autopilot to hold; a disarmed vehicle stays down.
class HoldTask final : public Task {
 public:
  explicit HoldTask(TaskKind kind) : kind_(kind) {}
  TaskKind kind() const override { return kind_; }
  void Activate(const TaskContext&) override {}
  TaskOutput Update(const TaskContext&) override {
    TaskOutput o;
    o.mode = FlightMode::kHold;
    o.extend_arm = kind_ != TaskKind::kIdle;
    return o;
  }

 private:
  TaskKind kind_;
};

// Grabbers: a horizontal scan between two points, camera facing into the arena.
class ExploreGrabTask final : public Task {
 public:
  TaskKind kind() const override { return TaskKind::kExploreGrab; }
  void Activate(const TaskContext& c) override {
    // Start toward the nearer end.
    next_ = (c.state.p_W - c.cfg.scan_W[0]).norm() < (c.state.p_W - c.cfg.scan_W[1]).norm() ? 0 : 1;
  }
  TaskOutput Update(const TaskContext& c) override {
    TaskOutput o;
    const Vec3& goal = c.cfg.scan_W[static_cast<size_t>(next_)];
    if ((goal - c.state.p_W).norm() < kArrived) next_ = 1 - next_;
    o.v_W = GoTo(goal, c.state, kCruise);
    o.yaw_rate = YawTo(YawOf(c.cfg.scan_facing_W), c.state);
    if (c.know.ball_hits >= kDetectHits) {
      o.event = "ball_detected";
      o.done = true;
    }
    return o;
  }

 private:
  int next_ = 0;
};

// Algorithm 1 on the ball in the hand camera, until the path is estimated.
// The ball, seen just now, lies on the ground: the link broke or it fell out of a basket. There
// is nothing left to catch.
bool BallOnGround(const TaskContext& c) {
  return c.know.ball_low_since >= 0 && c.t - c.know.last_ball_seen < 0.5 && c.t - c.know.ball_low_since > kBallOnGroundFor;
}

class TrackTask final : public Task {
 public:
  TaskKind kind() const override { return TaskKind::kTrack; }
  void Activate(const TaskContext& c) override {
    TrackingParams p;
    p.camera_tilt_down = c.cfg.hand_tilt_down;  // for the view keeper
    law_ = TrackingLaw(p);
    law_.Reset(c.state.v_W);  // the keeper's limit starts from the vehicle's velocity
  }
  TaskOutput Update(const TaskContext& c) override {
    TaskOutput o;
    o.priority = 2;
    const Detection* ball = Find(c.percepts.hand, DetectionClass::kBall);
    if (ball) last_ = law_.Update(ball->center_px, ball->range, c.percepts.hand->K, c.percepts.hand->X_WC.R, c.state.yaw, 1.0 / 30);
    if (BallOnGround(c)) {
      o.event = "ball_on_ground";
      o.failed = true;
      return o;
    }
    if (c.t - c.know.last_ball_seen > kTrackLostAfter) {
      o.event = "ball_lost";
      o.failed = true;
      return o;
    }
    if (last_.valid) {
      o.v_W = last_.v_W;
      o.yaw_rate = last_.yaw_rate;
    }
    // Stay out of the ground and the net's top.
    if (Altitude(c.state) < 2.0) o.v_W.z() = std::max(o.v_W.z(), 0.5);
    if (c.know.fit.good) {
      o.event = "path_estimated";
      o.done = true;
    }
    return o;
  }

 private:
  TrackingLaw law_;
  GuidanceCommand last_;
};

// A standby point moved out of the target's way: horizontally at least kStandbyClearance from
// every place the ball was measured and from the fitted path (the drone flies right above its
// ball). A grabber that stood by on the path after the ball fell was hit by the drone at every
// lap: its cameras watched the ball on the ground and never saw the drone coming.
Vec3 ClearOfTargetPath(const Vec3& p_W, const Knowledge& k) {
  std::vector<Vec2> where;
  for (const Vec3& q : k.ball_track_W) where.push_back(q.head<2>());
  if (k.path)
    for (double s = 0; s < k.path->length(); s += 1.0) where.push_back(k.path->Position(s).head<2>());
  Vec2 p = p_W.head<2>();
  for (int iter = 0; iter < 20 && !where.empty(); ++iter) {
    const Vec2* nearest = nullptr;
    double best = 1e18;
    for (const Vec2& q : where)
      if ((q - p).norm() < best) best = (q - p).norm(), nearest = &q;
    if (best >= kStandbyClearance) break;
    const Vec2 away = best > 1e-3 ? Vec2((p - *nearest) / best) : Vec2(1, 0);
    p = *nearest + (kStandbyClearance + 0.1) * away;
  }
  return Vec3(p.x(), p.y(), p_W.z());
}

class GrabStandbyTask final : public Task {
 public:
  TaskKind kind() const override { return TaskKind::kGrabStandby; }
  void Activate(const TaskContext&) override { planned_ = -1e9; }
  TaskOutput Update(const TaskContext& c) override {
    TaskOutput o;
    const Vec3 base = c.point_W.isZero() ? c.cfg.standby_W : c.point_W;
    if (c.t - planned_ > kStandbyReplan || (base - base_).norm() > 1e-6) {
      base_ = base;
      point_ = ClearOfTargetPath(base, c.know);
      planned_ = c.t;
    }
    o.v_W = GoTo(point_, c.state, c.cfg.max_speed);
    // On the way, look where it flies: the cameras then see the drone in its way, which the
    // collision cone avoids (seed 1147: flying to its point while watching the ball on the
    // ground, a grabber met the drone). There, watch the ball if it can be seen, else the
    // arena's centre.
    const Vec3 to_point(point_.x() - c.state.p_W.x(), point_.y() - c.state.p_W.y(), 0);
    const Vec3 look = to_point.norm() > kStandbyLookAhead ? point_
                      : c.know.ball_ekf.initialised()     ? c.know.ball_ekf.position()
                                                          : c.cfg.zone_center_W;
    o.yaw_rate = YawTo(YawOf(look - c.state.p_W), c.state);
    return o;
  }

 private:
  Vec3 base_ = Vec3::Zero(), point_ = Vec3::Zero();
  double planned_ = -1e9;
};

// The fitted eight is planar; the ball is not: it swings out and up in the turns, and on the
// straights that follow it swings across as a pendulum (2.4 s on its 1.45 m tether, 17 m of path
// at 7 m/s), the same way at every lap. Where the ball passed near arc length s, relative to the
// fit: the median offset of the latest measurements there (zero without enough of them).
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

// A UAV seen at drone_W can be the drone that the ball seen at ball_W hangs from: above it and,
// across the line of sight (where both sightings are good to centimetres), within the tether's
// length of it; along the line of sight within the length and the two ranges' errors. (Tested as
// a drone straight above the ball, it was rejected whenever the ball swung out.)
bool TetheredAbove(const Vec3& drone_W, const Vec3& ball_W, const Vec3& camera_W, double length) {
  const Vec3 rel = drone_W - ball_W, los = (ball_W - camera_W).normalized();
  const double along = rel.dot(los), range = (ball_W - camera_W).norm();
  return rel.z() > 0 && (rel - along * los).norm() < length + kDroneAcrossSlack &&
         std::abs(along) < length + kDroneRangeError * range;
}

// The ball's tracked phase round the path, when there is one and it is not far slower than the
// filter says: a track that has put a pass on the wrong leg fits a speed that is none (0.3 m/s of
// a 7 m/s ball). (Faster is no sign: the filter reads low after the ball hits something.)
bool PhaseUsable(const Knowledge& k, double t) {
  return k.path && k.ball_phase.valid(t) && std::abs(k.ball_phase.rate()) > kPhaseSpeedAgrees * k.ball_speed_estimate;
}

// Grabbing: Algorithm 2 (pursuit), or head-on from stand-off points on the fitted path (ours).
class GrabTask final : public Task {
 public:
  TaskKind kind() const override { return TaskKind::kGrab; }
  void Activate(const TaskContext& c) override {
    pursuit_.Reset();
    phase_ = Phase::kApproach;
    attempts_ = 0;
    last_plan_ = -1e9;
    activated_ = c.t;
    fixes_.clear();
    last_fit_.reset();
    pass_t_ = -1;
  }
  TaskOutput Update(const TaskContext& c) override {
    TaskOutput o;
    o.priority = 3;
    // The switches must stay on: a ball that hits them and bounces out is no grab.
    if (c.basket_since >= 0) {
      // Hold the velocity: braking now would throw a bouncing ball forward, out of the mouth
      // (the landing that follows changes speed gently).
      o.v_W = c.state.v_W;
      o.yaw_rate = 0;
      if (c.state.limit_switch && c.t - c.basket_since > kGrabConfirm) {
        o.event = "grabbed";
        o.done = true;
      }
      return o;
    }
    // Our strategy picks the law by the target's speed: the paper's pursuit catches a slow
    // target from behind (it did 92 % of the 3 m/s phase in a 200-mission campaign, the stand-off
    // 68 %); a fast one it cannot catch up with, and is met head-on from the fitted path.
    // (The speed round the fitted path where it is tracked: the filter's speed swings with the
    // ball, and a 7 m/s ball estimated below the threshold was chased from behind and lost.)
    // (And the filter's, when it says more: a track restarted on a pass or two can say 4.9 m/s
    // of a 7 m/s ball, and the pursuit that follows loses it.)
    const double target_speed = c.know.path && c.know.ball_phase.valid(c.t)
                                    ? std::max(std::abs(c.know.ball_phase.rate()), c.know.ball_speed_estimate)
                                    : c.know.ball_speed_estimate;
    const bool standoff =
        c.cfg.strategy == GrabStrategy::kStandoff && c.know.path.has_value() && target_speed > kPursueBelow;
    if (BallOnGround(c)) {
      o.event = "ball_on_ground";
      o.failed = true;
      return o;
    }
    return standoff ? Standoff(c, o) : Pursuit(c, o);
  }

 private:
  enum class Phase { kApproach, kEngage };

  TaskOutput Pursuit(const TaskContext& c, TaskOutput& o) {
    const Detection* ball = Find(c.percepts.hand, DetectionClass::kBall);
    if (ball) {
      last_ = pursuit_.Update(ball->center_px, ball->radius_px, c.know.ball_speed_estimate, c.percepts.hand->K,
                              c.percepts.hand->X_WC.R, c.state.yaw, 1.0 / 30);
    }
    if (c.t - c.know.last_ball_seen > kGrabLostAfter) {
      o.event = "ball_lost";
      o.failed = true;
      return o;
    }
    if (last_.valid) {
      o.v_W = last_.v_W;
      o.yaw_rate = last_.yaw_rate;
    }
    if (Altitude(c.state) < 2.0) o.v_W.z() = std::max(o.v_W.z(), 0.5);
    return o;
  }

  TaskOutput Standoff(const TaskContext& c, TaskOutput& o) {
    const FigureEightPath& path = *c.know.path;
    // Waiting on the path is waiting for the ball to come by: unseen for more than a lap and a
    // half, it is not coming (it fell, or the estimate is wrong).
    const double lap = path.length() / std::max(0.5, c.know.ball_speed_estimate);
    // (Counted from the start of the task at the earliest: it begins where the ball is not.)
    const double unseen = c.t - std::max(c.know.last_ball_seen, activated_);
    if (unseen > std::clamp(kStandoffLostLaps * lap, kStandoffLostMin, kStandoffLostMax)) {
      o.event = "ball_lost";
      o.failed = true;
      return o;
    }
    // Where the ball is now (the grabber faces the stand-off's way and sees it only as it comes
    // by): its tracked arc length on the path; without a track, the estimate's nearest point.
    double s_now = 0, dir = 1, speed = std::max(0.5, c.know.ball_speed_estimate);
    if (PhaseUsable(c.know, c.t)) {
      s_now = c.know.ball_phase.ArcAt(path, c.t);
      dir = c.know.ball_phase.rate() >= 0 ? 1.0 : -1.0;
      speed = std::max(0.5, std::abs(c.know.ball_phase.rate()));
    } else {
      // (The estimate stands where the ball was last seen; the ball went on along the path. A
      // grabber that took it as standing waited while it came round and hit it from behind.)
      path.DistanceTo(c.know.ball_ekf.position(), &s_now);
      dir = BallDirectionOnPath(c.know, s_now);
      if (c.know.ball_ekf.initialised() && c.know.last_ball_seen > -1e8) {
        s_now = std::fmod(s_now + dir * speed * std::clamp(c.t - c.know.last_ball_seen, 0.0, kCarriedOnAtMost),
                          path.length());
        if (s_now < 0) s_now += path.length();
      }
    }
    const Detection* b = Find(c.percepts.hand, DetectionClass::kBall);
    if (phase_ == Phase::kApproach) {
      if (c.t - last_plan_ > kReplanEvery || !have_point_) {
        StandoffParams prm;
        prm.ball_drop = 0;  // the path is the ball's own
        prm.interceptor_speed = 0.7 * c.cfg.max_speed;
        const auto pts = PlanStandoffs(path, s_now, speed, c.state.p_W, prm, dir);
        // Keep the current point while it stays feasible: switching costs the wait.
        // (Once there, the chosen point is no longer "feasible" by the planner's margin: keep it.)
        bool keep = false;
        if (have_point_)
          for (const auto& p : pts)
            if (std::abs(p.s - point_.s) < 1e-6) keep = true, point_ = p;
        if (!keep && !pts.empty() && pts.front().feasible) {
          point_ = pts.front();
          have_point_ = true;
          point_offset_W_ = LocalOffset(path, c.know.ball_track_W, point_.s);
          fixes_.clear();
          last_fit_.reset();
          pass_t_ = -1;
        }
        last_plan_ = c.t;
      }
      if (!have_point_) {
        // None to be reached in time now: wait out of the ball's way, watching where it is,
        // until the next lap offers one (chasing a ball this fast from behind loses it; waiting
        // where the vehicle happened to be, on the path, it was hit from behind).
        o.v_W = GoTo(ClearOfTargetPath(c.state.p_W, c.know), c.state, c.cfg.max_speed);
        o.yaw_rate = YawTo(YawOf(c.know.ball_ekf.position() - c.state.p_W), c.state);
        return o;
      }
    }
    double ahead = std::fmod(dir * (point_.s - s_now), path.length());
    if (ahead < 0) ahead += path.length();
    const double ttg = ahead / speed;
    // The ball as it comes down the straight to the point, with the drone above it: where the
    // tethered ball will cross the basket's plane, by the pendulum's mechanics.
    const Vec3& f = point_.facing_W;
    if (b && b->range > 0) {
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
      // (A false detection lies anywhere along its ray: not near the line the ball comes down.)
      const Vec3 off = fix.ball_W - point_.p_W - along * f;
      if (along > 0 && along < kPassFixesFrom && off.norm() < kFixOffLine && (fixes_.empty() || fix.t > fixes_.back().t))
        fixes_.push_back(fix);
    }
    Vec3 target = point_.p_W + point_offset_W_;
    if (const auto pass = PredictPass(c, path, s_now, dir, speed)) {
      // Each frame's prediction is noisy by a decimetre or two: smoothed over a few frames.
      const double a = pass_t_ < 0 ? 1.0 : std::min(1.0, (c.t - pass_t_) / kPassSmoothing);
      pass_W_ = pass_t_ < 0 ? *pass : Vec3(pass_W_ + a * (*pass - pass_W_));
      pass_t_ = c.t;
      target = pass_W_;
    } else if (pass_t_ >= 0 && c.t - pass_t_ < kPassFixesFresh) {
      target = pass_W_;
    }
    target.z() -= kAimAbove;
    // The vehicle's centre from the basket's, level and facing the ball (by the arm as it is
    // now, the attitude the manoeuvre takes would feed back into the goal).
    const Vec3 goal = target - c.cfg.arm_reach * f - Vec3(0, 0, -c.cfg.arm_drop);
    if (phase_ == Phase::kApproach) {
      o.v_W = GoTo(goal, c.state, c.cfg.max_speed);
      // On the way there, out of the ball's way: where the ball will be in the next seconds (on
      // its path at its speed) and where this vehicle will be (at its command) must not meet.
      // (Flying to their points across the path, grabbers met the ball at full speed.)
      if ((goal - c.state.p_W).norm() > kTransitNear) {
        for (double tau = 0; tau <= kTransitHorizon; tau += kTransitStep) {
          const Vec3 ball_then = path.Position(s_now + dir * speed * tau);
          const Vec3 me_then = c.state.p_W + tau * o.v_W;
          Vec3 away = me_then - ball_then;
          away.z() = 0;
          if (away.norm() < kTransitClearance) {
            // Off sideways from the ball's way there, at cruise speed, until it has passed.
            Vec3 side = Vec3::UnitZ().cross(path.Tangent(s_now + dir * speed * tau));
            side.z() = 0;
            if (side.dot(c.state.p_W - ball_then) < 0) side = -side;
            o.v_W = kCruise * side.normalized();
            break;
          }
        }
      }
      o.yaw_rate = YawTo(YawOf(f), c.state);
      if (ttg < kEngageLead) {
        if ((goal - c.state.p_W).norm() < 1.0) {
          phase_ = Phase::kEngage;
          engage_start_ = c.t;
          pursuit_.Reset();
        } else {
          have_point_ = false;  // not there in time: the next one
        }
      }
      return o;
    }
    // Engage: the basket held where the ball will pass, moved there quickly as the fit of the
    // swing sharpens; the ball brings the closing speed (a 7 m/s ball stopped by the net pulls
    // its magnetic link far past its release force).
    // The velocity that, through the autopilot's first-order lag, carries the vehicle there
    // when the ball arrives (a proportional law on the error overshoots behind the lag).
    const Vec3 err = goal - c.state.p_W;
    const double tau = c.cfg.velocity_rise / std::log(10.0), T = std::max(ttg, kEngageMinLead);
    const double k = tau * (1 - std::exp(-T / tau));
    o.v_W = (err - k * c.state.v_W) / (T - k);
    if (o.v_W.norm() > kEngageMaxSpeed) o.v_W *= kEngageMaxSpeed / o.v_W.norm();
    o.yaw_rate = YawTo(YawOf(f), c.state);
    if (c.t - engage_start_ > kEngageWindow) {
      phase_ = Phase::kApproach;
      have_point_ = false;
      if (++attempts_ >= kMaxGrabAttempts) {
        o.event = "grab_missed";
        o.failed = true;
      } else {
        o.event = "pass_missed";
      }
    }
    return o;
  }

  // Where the ball will cross the plane of the stand-off point (facing the ball), from the
  // latest fixes: the anchor flies on along the path at the tracked speed.
  std::optional<Vec3> PredictPass(const TaskContext& c, const FigureEightPath& path, double s_now, double dir,
                                  double speed) {
    if (fixes_.empty() || c.t - fixes_.back().t > kPassFixesFresh) return std::nullopt;
    const Vec3& f = point_.facing_W;
    const double t0 = fixes_.back().t;
    // The anchor's displacement along the path from t0 (its arc length moves like the ball's).
    const double s0 = s_now - dir * speed * (c.t - t0);
    const auto shift = [&](double t) { return Vec3(path.Position(s0 + dir * speed * (t - t0)) - path.Position(s0)); };
    TetheredBallParams prm;
    prm.length = c.cfg.tether + c.cfg.ball_radius;
    const auto est = FitTetheredBall(fixes_, f, shift, prm, kPassFitWindow, last_fit_ ? &*last_fit_ : nullptr);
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

  PursuitLaw pursuit_;
  GuidanceCommand last_;
  Phase phase_ = Phase::kApproach;
  StandoffPoint point_;
  bool have_point_ = false;
  double last_plan_ = -1e9, engage_start_ = 0, activated_ = 0;
  std::vector<TetherFix> fixes_;  // the ball (and the drone) on the straight before the point
  std::optional<TetheredBallEstimate> last_fit_;  // the swing's latest fit to them
  Vec3 pass_W_ = Vec3::Zero();    // where the ball will cross the point's plane, smoothed
  double pass_t_ = -1;
  Vec3 point_offset_W_ = Vec3::Zero();  // [m] where the ball passes the stand-off point, from the fitted path
  int attempts_ = 0;
};

// Popper: a lawn-mower grid, heading along the path.
class ExplorePopTask final : public Task {
 public:
  TaskKind kind() const override { return TaskKind::kExplorePop; }
  void Activate(const TaskContext& c) override {
    // Resume from the nearest waypoint.
    double best = 1e18;
    for (size_t i = 0; i < c.cfg.lawnmower_W.size(); ++i) {
      const double d = (c.cfg.lawnmower_W[i] - c.state.p_W).norm();
      if (d < best) best = d, next_ = i;
    }
    known_at_start_ = static_cast<int>(c.know.balloons.size());
  }
  TaskOutput Update(const TaskContext& c) override {
    TaskOutput o;
    for (const BalloonRecord& b : c.know.balloons)
      if (!b.popped && !b.abandoned && b.sightings >= kBalloonSightings) {
        o.event = "balloon_detected";
        o.done = true;
        return o;
      }
    // Done when as many distinct balloons are confirmed gone as there are (two records of one
    // balloon, both found gone, are one; and only records seen well enough count).
    BalloonTally gone;
    for (const BalloonRecord& b : c.know.balloons)
      if (b.popped && b.sightings >= kTeamPopSightings) gone.Add(b.p_W);
    if (gone.count() >= c.cfg.balloon_count) {
      o.event = "balloons_done";
      o.done = true;
      return o;
    }
    const Vec3& goal = c.cfg.lawnmower_W[next_];
    if ((goal - c.state.p_W).norm() < kArrived) {
      next_ = (next_ + 1) % c.cfg.lawnmower_W.size();
      if (next_ == 0) {
        // A round is over: two rounds without anything new and the popping is done.
        const int known = static_cast<int>(c.know.balloons.size());
        empty_rounds_ = known == known_at_start_ ? empty_rounds_ + 1 : 0;
        known_at_start_ = known;
        if (empty_rounds_ >= 2) {
          o.event = "balloons_done";
          o.done = true;
          return o;
        }
      }
    }
    o.v_W = GoTo(goal, c.state, kCruise);
    o.yaw_rate = YawTo(YawOf(goal - c.state.p_W), c.state);
    return o;
  }

 private:
  size_t next_ = 0;
  int empty_rounds_ = 0, known_at_start_ = 0;
};

// Popping, after the paper's flow chart: servo, pass test, return and confirm.
class PopTask final : public Task {
 public:
  TaskKind kind() const override { return TaskKind::kPop; }
  void Activate(const TaskContext& c) override {
    std::vector<Vec3> ps;
    std::vector<bool> done;
    for (const BalloonRecord& b : c.know.balloons) {
      ps.push_back(b.p_W);
      done.push_back(b.popped || b.abandoned || b.sightings < kBalloonSightings);  // a lone sighting is no balloon
    }
    const int nearest = NearestFirst(c.state.p_W, ps, done);
    target_id_ = nearest < 0 ? -1 : c.know.balloons[static_cast<size_t>(nearest)].id;
    phase_ = Phase::kApproach;
    phase_start_ = started_ = c.t;
    law_.Reset();
  }
  TaskOutput Update(const TaskContext& c) override {
    TaskOutput o;
    o.priority = 1;
    // The balloon by its id: records merge and move while it flies (by index, it once went on
    // with another balloon's record, or past the end of the list).
    const int target = BalloonIndex(c.know, target_id_);
    if (target < 0) {
      o.done = true;
      return o;
    }
    BalloonRecord& b = c.know.balloons[static_cast<size_t>(target)];
    // A teammate popped it meanwhile: on to the next, claiming nothing.
    if (b.popped) {
      o.event = "popped_by_team";
      o.done = true;
      return o;
    }
    // However it goes (two vehicles on one balloon keep each other from its approach point), a
    // pop ends: this balloon is given up and the search goes on.
    if (c.t - started_ > kPopTimeout) {
      b.abandoned = true;
      o.event = "pop_failed";
      o.failed = true;
      return o;
    }
    const Vec3 goal_dir = Vec3(b.p_W.x() - c.state.p_W.x(), b.p_W.y() - c.state.p_W.y(), 0);
    switch (phase_) {
      case Phase::kApproach: {
        if (approach_.isZero() || (c.state.p_W - b.p_W).norm() > 2 * kPopApproach) {
          const Vec3 d = goal_dir.norm() > 1e-3 ? Vec3(goal_dir.normalized()) : Vec3::UnitX();
          approach_ = b.p_W - kPopApproach * d;
          approach_.z() = b.p_W.z() + c.cfg.arm_drop;
        }
        o.v_W = GoTo(approach_, c.state, c.cfg.max_speed);
        if (c.t - phase_start_ > kPopApproachTimeout) {
          b.abandoned = true;
          o.event = "pop_failed";
          o.failed = true;
          return o;
        }
        const double yaw_des = YawOf(b.p_W - approach_);
        o.yaw_rate = YawTo(yaw_des, c.state);
        if ((approach_ - c.state.p_W).norm() < 0.6 && std::abs(WrapAngle(yaw_des - c.state.yaw)) < 0.12) {
          phase_ = Phase::kServo;
          pass_ = BalloonPassTest(approach_, b.p_W);
          last_seen_ = c.t;
          law_.Reset();
        }
        break;
      }
      case Phase::kServo: {
        // Only this balloon steers the servo: another one in view kept the pop going after this
        // one burst (never unseen, never passed) and led the vehicle to it, past the timeout.
        const Detection* d = Find(c.percepts.hand, DetectionClass::kBalloon, &b.p_W);
        if (d && IsThisBalloon(*c.percepts.hand, *d, b.p_W)) {
          PursuitParams pp;
          pp.v_excess = kPopSpeed;
          pp.fill_fraction = 10;  // no push for balloons
          law_ = PursuitLaw(pp);
          last_ = law_.Update(d->center_px, d->radius_px, 0.0, c.percepts.hand->K, c.percepts.hand->X_WC.R,
                              c.state.yaw, 1.0 / 30);
          last_seen_ = c.t;
        }
        if (last_.valid) {
          o.v_W = last_.v_W;
          o.yaw_rate = last_.yaw_rate;
        } else {
          o.v_W = kPopSpeed * (b.p_W - c.state.p_W).normalized();
        }
        // Hold the balloon's height: the needles are just below the CoM.
        o.v_W.z() = 0.8 * (b.p_W.z() + c.cfg.arm_drop - c.state.p_W.z());
        const bool passed = pass_.Update(c.state.p_W);
        if ((passed && c.t - last_seen_ > kPopUnseenPass) || c.t - last_seen_ > 4.0) {
          phase_ = Phase::kReturn;
          look_start_ = -1;
        }
        break;
      }
      case Phase::kReturn: {
        o.v_W = GoTo(approach_, c.state, 4.0);
        o.yaw_rate = YawTo(YawOf(b.p_W - approach_), c.state);
        if ((approach_ - c.state.p_W).norm() < 0.8) {
          if (look_start_ < 0) look_start_ = c.t, still_there_ = false;
          // Still there if a balloon is seen where this one should be: near its estimate, or in
          // its direction (the estimate's error is mostly along the line of sight).
          if (const Detections* h = c.percepts.hand)
            for (const Detection& d : h->items)
              if (IsThisBalloon(*h, d, b.p_W)) still_there_ = true;
          if (c.t - look_start_ > kPopLook) {
            if (!still_there_) {
              b.popped = true;
              ++c.know.popped;
              o.event = "popped";
              // Told to the team only for a balloon seen often enough to be sure of where it
              // was: a stray record seen a few times (a far, poor estimate of a balloon already
              // known elsewhere) is found "gone" too, and would count one balloon twice.
              if (b.sightings >= kTeamPopSightings) o.event_point_W = b.p_W;
              o.done = true;
            } else if (++b.attempts >= kMaxPopAttempts) {
              b.abandoned = true;
              o.event = "pop_failed";
              o.failed = true;
            } else {
              phase_ = Phase::kApproach;
              phase_start_ = c.t;
            }
          }
        }
        break;
      }
    }
    return o;
  }

 private:
  enum class Phase { kApproach, kServo, kReturn };
  int target_id_ = -1;
  Phase phase_ = Phase::kApproach;
  Vec3 approach_ = Vec3::Zero();
  BalloonPassTest pass_{Vec3::Zero(), Vec3::Zero()};
  PursuitLaw law_;
  GuidanceCommand last_;
  double last_seen_ = 0, look_start_ = -1, phase_start_ = 0, started_ = 0;
  bool still_there_ = false;
};

// Landing in the take-off zone, assisted by the downward camera finding the zone's marking.
class LandTask final : public Task {
 public:
  TaskKind kind() const override { return TaskKind::kLand; }
  void Activate(const TaskContext& c) override {
    descending_ = false;
    last_cmd_ = c.state.v_W;
    spot_ = c.point_W.isZero() ? c.cfg.landing_spot_W : c.point_W;
    offset_.setZero();
  }
  TaskOutput Update(const TaskContext& c) override {
    TaskOutput o;
    // First among the yielding: a landing vehicle descends slowly, often with the ball aboard.
    o.priority = 4;
    o.extend_arm = false;
    if (!c.state.armed && !c.state.airborne) {
      o.mode = FlightMode::kHold;
      o.event = "landed";
      o.done = true;
      return o;
    }
    // The marking, seen from above, corrects the spot for any drift of the position estimate.
    // A marking that would move the spot farther than any drift is something else: seed 1005
    // with cameras saw a corner of the outline slantwise, its far part too thin to show, and
    // landed 1.2 m off, outside the zone.
    if (const Detection* pad = Find(c.percepts.down, DetectionClass::kLandingPad)) {
      const Vec3 seen = c.percepts.down->X_WC.apply(pad->range * pad->los_C);
      const Vec3 off(seen.x() - c.cfg.zone_center_W.x(), seen.y() - c.cfg.zone_center_W.y(), 0);
      if (off.norm() < kMaxPadCorrection) offset_ = 0.8 * offset_ + 0.2 * off;
    }
    const Vec3 spot = spot_ + offset_;
    if (!descending_) {
      const Vec3 above(spot.x(), spot.y(), kLandingAltitude + kSkid);
      if (c.state.limit_switch) {
        // Carrying the ball: gentle, so that it stays in the basket.
        const Vec3 want = GoTo(above, c.state, kCarrySpeed);
        const Vec3 dv = want - last_cmd_;
        const double step = kCarryAccel * std::max(c.dt, 1e-3);
        last_cmd_ += dv.norm() > step ? Vec3(dv * (step / dv.norm())) : dv;
        o.v_W = last_cmd_;
      } else {
        o.v_W = GoTo(above, c.state, c.cfg.max_speed);
        last_cmd_ = c.state.v_W;
      }
      const Vec3 e = above - c.state.p_W;
      if (e.head<2>().norm() < kLandingAligned && std::abs(e.z()) < 1.0 && c.state.v_W.norm() < 0.5) descending_ = true;
      return o;
    }
    o.mode = FlightMode::kLand;
    return o;
  }

 private:
  bool descending_ = false;
  Vec3 spot_ = Vec3::Zero(), offset_ = Vec3::Zero(), last_cmd_ = Vec3::Zero();
};

}  // namespace

std::unique_ptr<Task> MakeTask(TaskKind kind) {
  switch (kind) {
    case TaskKind::kTakeoff: return std::make_unique<TakeoffTask>();
    case TaskKind::kExploreGrab: return std::make_unique<ExploreGrabTask>();
    case TaskKind::kTrack: return std::make_unique<TrackTask>();
    case TaskKind::kGrabStandby: return std::make_unique<GrabStandbyTask>();
    case TaskKind::kGrab: return std::make_unique<GrabTask>();
    case TaskKind::kExplorePop: return std::make_unique<ExplorePopTask>();
    case TaskKind::kPop: return std::make_unique<PopTask>();
    case TaskKind::kLand: return std::make_unique<LandTask>();
    case TaskKind::kHold:
    case TaskKind::kIdle: return std::make_unique<HoldTask>(kind);
  }
  return std::make_unique<HoldTask>(TaskKind::kHold);
}

}  // namespace interceptor
