#include "estimation/ball_pass.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace interceptor {

namespace {
constexpr double kDroneAcrossSlack = 0.3;  // [m] a UAV seen within the tether's length and this of the ball ...
// ... and along the line of sight this fraction of the range more is its drone
constexpr double kDroneRangeError = 0.15;
constexpr double kLocalFitWindow = 1.5;  // [m] of arc: measurements that tell where the ball passes a point
// the latest measurements only (a minute at 10 Hz): the swing changes with the speed
constexpr size_t kLocalFitSamples = 600;
constexpr size_t kLocalFitMinPoints = 5;
}  // namespace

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

BallPassPredictor::BallPassPredictor(double length_m, const BallPassOptions& options)
    : options_(options), fitter_([&] {
        TetheredBallFitOptions o;
        o.window_s = options.fit_window_s;
        return o;
      }()) {
  model_.length = length_m;
}

void BallPassPredictor::Reset() {
  fixes_.clear();
  last_fit_.reset();
  pass_t_.reset();
}

void BallPassPredictor::AddFix(const StandoffPoint& point, const TetherFix& fix) {
  const Vec3& f = point.facing_W;
  const double along = (fix.ball_W - point.p_W).dot(f);
  // A false detection lies anywhere along its ray: not near the line the ball comes down.
  const Vec3 off = fix.ball_W - point.p_W - along * f;
  if (along > 0 && along < options_.fixes_from_m && off.norm() < options_.fix_off_line_m &&
      (fixes_.empty() || fix.t > fixes_.back().t))
    fixes_.push_back(fix);
}

std::optional<Vec3> BallPassPredictor::Pass(double t, const FigureEightPath& path, const PathMotion& ball,
                                            const StandoffPoint& point) {
  if (const auto pass = Predict(t, path, ball, point)) {
    // Each frame's prediction is noisy by a decimetre or two: smoothed over a few frames.
    const double a = !pass_t_ ? 1.0 : std::min(1.0, (t - *pass_t_) / options_.smoothing_s);
    pass_W_ = !pass_t_ ? *pass : Vec3(pass_W_ + a * (*pass - pass_W_));
    pass_t_ = t;
    return pass_W_;
  }
  if (pass_t_ && t - *pass_t_ < options_.fresh_s) return pass_W_;
  return std::nullopt;
}

// Where the ball will cross the plane of the stand-off point (facing the ball), from the latest
// fixes: the anchor flies on along the path at the tracked speed.
std::optional<Vec3> BallPassPredictor::Predict(double t, const FigureEightPath& path, const PathMotion& ball,
                                               const StandoffPoint& point) {
  if (fixes_.empty() || t - fixes_.back().t > options_.fresh_s) return std::nullopt;
  const Vec3& f = point.facing_W;
  const double t0 = fixes_.back().t;
  // The anchor's displacement along the path from t0 (its arc length moves like the ball's).
  const double s0 = ball.s - ball.dir * ball.speed * (t - t0);
  const auto shift = [&](double tt) {
    return Vec3(path.Position(s0 + ball.dir * ball.speed * (tt - t0)) - path.Position(s0));
  };
  const auto est = fitter_.Fit(fixes_, f, shift, model_, last_fit_ ? &*last_fit_ : nullptr);
  if (!est) return std::nullopt;
  last_fit_ = est;
  const Vec3 shift_est = shift(est->t);
  const auto anchor = [&](double tt) { return Vec3(est->anchor_W + shift(tt) - shift_est); };
  BallState x = est->ball;
  for (double tt = t0; tt < t0 + options_.horizon_s; tt += options_.step_s) {
    const BallState next = PredictTetheredBall(x, tt, tt + options_.step_s, anchor, model_);
    const double a = (x.p_W - point.p_W).dot(f), b = (next.p_W - point.p_W).dot(f);
    if (a > 0 && b <= 0) return Vec3(x.p_W + (a / (a - b)) * (next.p_W - x.p_W));
    x = next;
  }
  return std::nullopt;
}

}  // namespace interceptor
