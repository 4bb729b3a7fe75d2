#include "guidance/los_laws.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace interceptor {

Vec3 LosOptical(const CameraIntrinsics& K, const Vec2& pixel) { return PixelRay(K, pixel); }

double YawRateLaw::Update(double yaw_des, double yaw, double dt) {
  const double e = WrapAngle(yaw_des - yaw);
  const double de = has_prev_ && dt > 0 ? WrapAngle(e - prev_error_) / dt : 0.0;
  prev_error_ = e;
  has_prev_ = true;
  return std::clamp(kp_ * e + kd_ * de, -max_rate_, max_rate_);
}

namespace {
bool Finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }
double YawOf(const Vec3& d) { return std::atan2(d.y(), d.x()); }
}  // namespace

double TrackingLaw::PotentialSpeed(double d) const {
  // U = 1/2 k (d - D)^2 on either side, with different stiffness; the speed is -dU/dd, capped.
  const double e = d - p_.tracking_distance;
  const double v = e >= 0 ? p_.attract_gain * e : p_.repulse_gain * e;
  return std::clamp(v, -p_.max_speed, p_.max_speed);
}

GuidanceCommand TrackingLaw::Update(const Vec2& pixel, double range, const CameraIntrinsics& K, const Mat3& R_WC,
                                    double yaw, double dt, double target_speed) {
  GuidanceCommand out;
  if (!Finite(pixel) || !std::isfinite(range) || range <= 0 || !std::isfinite(yaw)) return out;
  const Vec3 O_c = LosOptical(K, pixel);
  const Vec3 O_v = R_WC * O_c;
  // Steps 4 and 6: V_c = +-V_track O^c, the sign from the side of the equilibrium.
  const double ff = std::isfinite(target_speed) && target_speed > 0 ? target_speed : 0.0;
  out.v_W = std::clamp(PotentialSpeed(range) + ff, -p_.max_speed, p_.max_speed) * O_v;
  out.yaw_rate = yaw_.Update(YawOf(O_v), yaw, dt);
  out.valid = true;
  return out;
}

GuidanceCommand PursuitLaw::Update(const Vec2& pixel, double radius_px, double target_speed, const CameraIntrinsics& K,
                                   const Mat3& R_WC, double yaw, double dt) {
  GuidanceCommand out;
  if (!Finite(pixel) || !std::isfinite(target_speed) || !std::isfinite(yaw)) return out;
  const Vec3 O_v = R_WC * LosOptical(K, pixel);
  pushing_ = std::isfinite(radius_px) && radius_px > p_.fill_fraction * K.height / 2.0;
  const double v = std::min(p_.max_speed, target_speed + p_.v_excess + (pushing_ ? p_.push_speed : 0.0));
  out.v_W = v * O_v;
  out.yaw_rate = yaw_.Update(YawOf(O_v), yaw, dt);
  out.valid = true;
  return out;
}

Vec3 BasketServoLaw::Update(const Vec3& d_W, const Vec3& v_ball_W, const Vec3& facing_W, double dt) {
  if (!d_W.allFinite() || !v_ball_W.allFinite() || !facing_W.allFinite() || facing_W.norm() < 1e-6 ||
      !std::isfinite(dt) || dt <= 0) {
    aligned_ = false;
    return Vec3::Zero();
  }
  const Vec3 f = facing_W.normalized();
  const double along = d_W.dot(f);
  // The offset across the line, low-passed: a monocular range's noise (5 % at 1.5 m) would
  // otherwise be fed back at the gain's full strength.
  const Vec3 raw_perp = d_W - along * f;
  if (!has_perp_) perp_W_ = raw_perp, has_perp_ = true;
  perp_W_ += (dt / (p_.smoothing + dt)) * (raw_perp - perp_W_);
  const Vec3 d_perp = perp_W_;
  const double miss = d_perp.norm();
  aligned_ = miss < (aligned_ ? p_.align_release : p_.align_tolerance);
  double u;  // closing speed along f, relative to the ball
  if (along > p_.gate && !aligned_) {
    u = std::min(p_.catch_up_speed, p_.along_gain * (along - p_.gate));
  } else if (aligned_) {
    u = p_.close_speed + (along < p_.push_range ? p_.push_speed : 0.0);
    if (along > p_.gate) u = std::max(u, std::min(p_.catch_up_speed, p_.along_gain * (along - p_.gate)));
  } else {
    u = std::max(-p_.back_off_speed, p_.along_gain * (along - p_.gate));  // back to the gate
  }
  Vec3 corr = p_.perp_gain * d_perp;
  if (corr.norm() > p_.max_perp_speed) corr *= p_.max_perp_speed / corr.norm();
  const Vec3 v_ball_perp = v_ball_W - v_ball_W.dot(f) * f;
  // Committed (aligned, inside the gate), the forward speed is held where it was: following the
  // swinging ball's speed changes would pitch the vehicle, and the pitch moves the basket (0.6 m
  // out) up and down by more than its margin just before contact.
  const bool committed = aligned_ && along < p_.gate;
  if (!committed || !committed_) held_along_ = v_ball_W.dot(f);
  committed_ = committed;
  return (held_along_ + u) * f + v_ball_perp + corr;
}

bool BalloonPassTest::Update(const Vec3& p) {
  last_dot_ = (registered_ - p).dot(balloon_ - p);
  if (last_dot_ < 0) seen_negative_ = true;
  return seen_negative_ && last_dot_ > 0;
}

int NearestFirst(const Vec3& p, const std::vector<Vec3>& balloons, const std::vector<bool>& done) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < balloons.size(); ++i) {
    if (i < done.size() && done[i]) continue;
    const double d = (balloons[i] - p).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace interceptor
