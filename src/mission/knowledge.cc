#include "mission/knowledge.h"

#include <algorithm>
#include <cmath>

namespace interceptor {

namespace {
constexpr double kPixelSigma = 1.0;         // [px]
constexpr double kRangeSigma = 0.08;        // relative
constexpr double kBalloonMerge = 2.5;       // [m] detections this close are the same balloon
constexpr double kBalloonSame = 1.5;        // [m] records this close are merged (balloons stand farther apart)
constexpr double kBalloonSameGrowth = 0.1;  // per metre of the nearest sighting's range
constexpr double kBalloonSameMax = 3.5;     // [m] balloons are drawn at least 4 m apart
constexpr double kTrackSampleEvery = 0.1;   // [s]
constexpr double kFitEvery = 4.0;           // [s]
constexpr size_t kNewPointsToRefit = 20;
constexpr size_t kFitWindow = 1200;         // 120 s of estimates at 10 Hz
constexpr double kMaxBallRange = 35.0;      // [m] farther detections are too uncertain to use
constexpr double kMaxBalloonRange = 40.0;   // [m]
constexpr double kFitMaxRange = 20.0;       // [m]
constexpr double kReacquireAfter = 2.0;     // [s] unseen this long: start the EKF afresh
constexpr double kBallLow = 0.4;            // [m] a ball this low is off its tether
constexpr int kRestartAfterRejected = 3;    // ball measurements in a row gated out: the EKF starts again
constexpr double kDefaultSpeedGuess = 3.0;  // [m/s] a new filter's speed, with no estimate
constexpr double kOnPath = 3.0;             // [m] a ball this near the fitted path is on it ...
constexpr double kPathHeadingSigma = 0.5;   // [rad] ... heading the path's way (the nearest leg may be the other)
// [m] a ball this far from the vehicle's centre is clear of its basket (the ball in the basket:
// 0.5 m): tests/mission/knowledge_test.cc, DroneEstimate.IsTheBallsLastStateClearOfTheBasket
constexpr double kClearOfVehicle = 1.5;
}  // namespace

void IntruderTrack::Absorb(const Detections& d, const std::vector<Vec3>& teammates_W) {
  constexpr double kVelocityGain = 0.3;  // per detection: the box centre is noisy
  constexpr double kRestartAfter = 2.0;  // [s] unseen this long: the velocity starts afresh
  // The nearest detection that is not a teammate.
  double best_range = kMaxRange;
  Vec3 best_p = Vec3::Constant(NAN);
  for (const Detection& det : d.items) {
    if (det.cls != DetectionClass::kUav || !(det.range > 0) || det.range >= best_range) continue;
    const Vec3 p = d.X_WC.apply(det.range * det.los_C);
    const auto teammate = [&](const Vec3& q) { return (q - p).norm() < kTeammateRadius; };
    if (!p.allFinite() || std::any_of(teammates_W.begin(), teammates_W.end(), teammate)) continue;
    best_range = det.range, best_p = p;
  }
  if (!best_p.allFinite()) return;
  const double dt = d.t_capture - stamp_;
  if (valid_ && dt > 1e-3 && dt < kRestartAfter)
    v_W_ += kVelocityGain * ((best_p - p_W_) / dt - v_W_);
  else
    v_W_.setZero();
  p_W_ = best_p;
  stamp_ = d.t_capture;
  valid_ = true;
}

// A fresh ball filter from one measurement. On a known path, going a known way round, the
// ball's heading is the path's there and its speed the estimate's.
void StartBallEkf(Knowledge& k, const PositionMeasurement& z) {
  k.ball_ekf = TargetEkf();
  double speed = k.ball_speed_estimate > 0 ? k.ball_speed_estimate : kDefaultSpeedGuess, s = 0;
  if (k.path && k.ball_phase.direction() != 0 && k.path->DistanceTo(z.p_W, &s) < kOnPath) {
    const Vec3 t = k.ball_phase.direction() * k.path->Tangent(s);
    k.ball_ekf.Initialise(z.p_W, z.cov, speed, std::atan2(t.y(), t.x()), kPathHeadingSigma);
  } else {
    k.ball_ekf.Initialise(z.p_W, z.cov, speed);
  }
}

namespace {

// One ball detection into the EKF (out-of-sequence frames left out, a filter that keeps gating
// the ball out restarted), the phase round the fitted path, the low-ball watch and the fit's
// track. True when it was fused.
bool AbsorbBall(Knowledge& k, const Detections& d, const Detection& det, const Vec3& p_uav) {
  const PositionMeasurement z = PositionFromPixel(det.center_px, det.range, d.K, d.X_WC, kPixelSigma, kRangeSigma);
  if (k.ball_ekf.initialised() && (!k.last_ball_seen || d.t_capture - *k.last_ball_seen > kReacquireAfter))
    k.ball_ekf = TargetEkf();
  // The cameras' frames arrive out of order (the gimbal's pipeline is slower than the hand
  // camera's): an older measurement fused as if it were now pulls the state back along the
  // path, and the speed estimate down (a 3.9 m/s ball was estimated at 2.2 m/s). It is not
  // fused; the newer ones carry the information.
  if (k.ball_ekf.initialised() && d.t_capture < k.ball_ekf_t) {
    ++k.ball_out_of_sequence;
    return false;
  }
  // Predict from where the state is, which a gated-out measurement also moved it to.
  if (k.ball_ekf.initialised()) k.ball_ekf.Predict(d.t_capture - k.ball_ekf_t);
  k.ball_ekf_t = d.t_capture;
  // A filter that gates out the ball frame after frame has lost it (started from one fix
  // with a poor range, it went the wrong way and refused the ball for good): it starts again.
  bool fused = k.ball_ekf.initialised() && k.ball_ekf.Update(z);
  if (!fused && (!k.ball_ekf.initialised() || k.ball_rejected_in_row + 1 >= kRestartAfterRejected)) {
    StartBallEkf(k, z);
    fused = true;
  }
  k.ball_rejected_in_row = fused ? 0 : k.ball_rejected_in_row + 1;
  if (!fused) return false;
  k.last_ball_seen = d.t_capture;
  if ((k.ball_ekf.position() - p_uav).norm() > kClearOfVehicle)
    k.ball_clear = BallFix{k.ball_ekf.state(), k.ball_ekf_t, k.ball_speed_estimate};
  if (k.path) {
    const Vec3 v = k.ball_ekf.velocity();
    k.ball_phase.Update(*k.path, z.p_W, v, k.ball_speed_estimate > 0 ? k.ball_speed_estimate : v.norm(), d.t_capture);
  }
  if (z.p_W.z() >= kBallLow)
    k.ball_low_since.reset();
  else if (!k.ball_low_since)
    k.ball_low_since = d.t_capture;
  // The fit takes the measurements themselves (unbiased on the curves, unlike the filter's
  // output), from near enough for the range to be good.
  if (det.range < kFitMaxRange && (!k.last_track_sample || d.t_capture - *k.last_track_sample >= kTrackSampleEvery)) {
    k.ball_track_W.push_back(z.p_W);
    k.last_track_sample = d.t_capture;
  }
  return true;
}

// One balloon detection into the registry: averaged into the record it falls near, weighted by
// the inverse variance of its range, or a new record registered from p_uav_W.
void AbsorbBalloon(Knowledge& k, const Detections& d, const Detection& det, const Vec3& p_uav_W,
                   const BalloonPrior& prior) {
  const Vec3 p = d.X_WC.apply(det.range * det.los_C);
  if (p.z() < prior.z_min || p.z() > prior.z_max) return;
  BalloonRecord* match = nullptr;
  for (BalloonRecord& b : k.balloons)
    if ((b.p_W - p).norm() < kBalloonMerge + 0.05 * det.range) match = &b;
  // The range error grows with the range: weight each sighting by its inverse variance.
  const double w = 1.0 / std::max(1.0, det.range * det.range);
  if (match) {
    match->p_W = (match->p_W * match->weight + p * w) / (match->weight + w);
    match->weight += w;
    match->nearest_range = std::min(match->nearest_range, det.range);
    ++match->sightings;
    return;
  }
  BalloonRecord b;
  b.id = k.next_balloon_id++;
  b.p_W = p;
  b.weight = w;
  b.nearest_range = det.range;
  b.registered_W = p_uav_W;
  b.sightings = 1;
  k.balloons.push_back(b);
}

// Records that converged onto the same balloon become one (keeping what either knew).
void MergeBalloonRecords(Knowledge& k) {
  for (size_t i = 0; i < k.balloons.size(); ++i)
    for (size_t j = k.balloons.size(); j-- > i + 1;) {
      BalloonRecord& a = k.balloons[i];
      const BalloonRecord& b = k.balloons[j];
      // Far sightings are uncertain along their line of sight: the merge radius grows with them.
      const double radius = kBalloonSame + kBalloonSameGrowth * std::max(a.nearest_range, b.nearest_range) *
                                               (std::min(a.nearest_range, b.nearest_range) < 1e8 ? 1.0 : 0.0);
      if ((a.p_W - b.p_W).norm() > std::min(radius, kBalloonSameMax)) continue;
      a.p_W = (a.p_W * a.weight + b.p_W * b.weight) / (a.weight + b.weight);
      a.weight += b.weight;
      a.nearest_range = std::min(a.nearest_range, b.nearest_range);
      a.sightings += b.sightings;
      a.attempts = std::max(a.attempts, b.attempts);
      a.popped = a.popped || b.popped;
      a.popped_here = a.popped_here || b.popped_here;
      a.abandoned = a.abandoned && b.abandoned;
      a.merged_ids.push_back(b.id);
      a.merged_ids.insert(a.merged_ids.end(), b.merged_ids.begin(), b.merged_ids.end());
      k.balloons.erase(k.balloons.begin() + static_cast<long>(j));
    }
}

}  // namespace

void AbsorbDetections(Knowledge& k, const Detections& d, const Vec3& p_uav, bool counts_hits,
                      const BalloonPrior& prior) {
  bool ball = false;  // the frame's first ball that was fused
  for (const Detection& det : d.items) {
    if (det.cls == DetectionClass::kBall && det.range > 0 && det.range < kMaxBallRange && !ball)
      ball = AbsorbBall(k, d, det, p_uav);
    if (det.cls == DetectionClass::kBalloon && det.range > 0 && det.range < kMaxBalloonRange)
      AbsorbBalloon(k, d, det, p_uav, prior);
  }
  MergeBalloonRecords(k);
  if (counts_hits) k.ball_hits = ball ? k.ball_hits + 1 : 0;
  if (ball) k.ball_speed_estimate = 0.97 * k.ball_speed_estimate + 0.03 * std::abs(k.ball_ekf.state()(3));
}

int BalloonIndex(const Knowledge& k, int id) {
  if (id < 0) return -1;
  for (size_t i = 0; i < k.balloons.size(); ++i) {
    const BalloonRecord& b = k.balloons[i];
    if (b.id == id || std::find(b.merged_ids.begin(), b.merged_ids.end(), id) != b.merged_ids.end())
      return static_cast<int>(i);
  }
  return -1;
}

const PopClaim* ClaimOn(const Knowledge& k, const Vec3& p_W) {
  for (const PopClaim& c : k.pop_claims)
    if ((c.p_W - p_W).norm() < BalloonTally::kSameBalloon) return &c;
  return nullptr;
}

void SetClaim(Knowledge& k, const std::string& uav, const std::optional<Vec3>& p_W, double t) {
  std::erase_if(k.pop_claims, [&](const PopClaim& c) { return c.uav == uav; });
  if (p_W) k.pop_claims.push_back({uav, *p_W, t});
}

bool MarkPoppedByTeam(Knowledge& k, const Vec3& p_W) {
  BalloonRecord* best = nullptr;
  double best_d = 1e18;
  for (BalloonRecord& b : k.balloons) {
    if (b.popped) continue;
    const double radius = std::min(kBalloonSame + kBalloonSameGrowth * std::min(b.nearest_range, 1e3), kBalloonSameMax);
    const double d = (b.p_W - p_W).norm();
    if (d < radius && d < best_d) best = &b, best_d = d;
  }
  if (!best) return false;
  best->popped = true;
  return true;
}

namespace {

// The way round the fitted path at arc length s of a ball moving at v_W: BallDirectionOnPath's.
double DirectionOnPath(const Knowledge& k, double s, const Vec3& v_W) {
  if (k.ball_phase.direction() != 0) return k.ball_phase.direction();
  return k.path && k.path->Tangent(s).dot(v_W) < 0 ? -1.0 : 1.0;
}

// PredictBall from the filter as it was at `fix`.
bool PredictFrom(const Knowledge& k, const BallFix& fix, double t, Vec3& p_W, Vec3& v_W, double model_horizon) {
  const double dt = std::max(0.0, t - fix.t);
  if (dt <= model_horizon) {
    const TargetEkf::State x = TargetEkf::Propagate(fix.x, dt);
    p_W = x.head<3>();
    v_W = TargetEkf::VelocityOf(x);
    return true;
  }
  if (!k.path || !k.fit.good) return false;
  // From the estimate, by the path's displacement over the arc flown since (the estimate itself,
  // not its nearest point on the path: a ball in a basket is nowhere near the path).
  const Vec3 p_fix = fix.x.head<3>(), v_fix = TargetEkf::VelocityOf(fix.x);
  double s = 0;
  k.path->DistanceTo(p_fix, &s);
  const double direction = DirectionOnPath(k, s, v_fix);
  const double speed = fix.speed > 0 ? fix.speed : v_fix.norm();
  const double s_t = s + direction * speed * dt;
  p_W = p_fix + k.path->Position(s_t) - k.path->Position(s);
  v_W = direction * speed * k.path->Tangent(s_t);
  return true;
}

}  // namespace

bool PredictBall(const Knowledge& k, double t, Vec3& p_W, Vec3& v_W, double model_horizon) {
  if (!k.ball_ekf.initialised()) return false;
  return PredictFrom(k, BallFix{k.ball_ekf.state(), k.ball_ekf_t, k.ball_speed_estimate}, t, p_W, v_W, model_horizon);
}

bool PredictDrone(const Knowledge& k, double t, Vec3& p_W, Vec3& v_W, double model_horizon) {
  return k.ball_clear && PredictFrom(k, *k.ball_clear, t, p_W, v_W, model_horizon);
}

double BallDirectionOnPath(const Knowledge& k, double s) { return DirectionOnPath(k, s, k.ball_ekf.velocity()); }

bool MaybeFitPath(Knowledge& k, double t) {
  if ((k.last_fit && t - *k.last_fit < kFitEvery) || k.ball_track_W.size() < 60 ||
      k.ball_track_W.size() < k.fitted_points + kNewPointsToRefit)
    return false;
  if (k.fit.good && k.path) return false;  // a good fit stays: the eight does not change
  k.last_fit = t;
  k.fitted_points = k.ball_track_W.size();
  // The latest estimates only: two laps of the slow target are plenty.
  const size_t n = k.ball_track_W.size();
  const std::vector<Vec3> recent(k.ball_track_W.begin() + static_cast<long>(n > kFitWindow ? n - kFitWindow : 0),
                                 k.ball_track_W.end());
  const PathFit fit = FitFigureEight(recent);
  if (!fit.summary.usable()) return false;
  const bool was_good = k.fit.good;
  AdoptPathFit(k, fit, recent);
  return fit.good && !was_good;
}

void AdoptPathFit(Knowledge& k, const PathFit& fit, const std::vector<Vec3>& track_W) {
  k.fit = fit;
  if (!fit.good) return;
  k.path.emplace(fit.params);
  k.ball_phase.Reset();
  k.ball_phase.set_direction(PathDirection(*k.path, track_W));
}

}  // namespace interceptor
