#include "guidance/los_laws.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/units.h"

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

TrackingLaw::ViewAccel TrackingLaw::ViewLimits(double elevation, double half_view) const {
  // Nose-down pitch th puts the target at elevation + th + tilt above the optical axis.
  const double room = half_view - p_.view_margin;
  const double down = room - elevation - p_.camera_tilt_down, up = room + elevation + p_.camera_tilt_down;
  const double floor = std::atan(p_.min_view_accel / kGravity), most = 1.2;  // [rad] about 70 degrees
  return {kGravity * std::tan(std::clamp(down, floor, most)), kGravity * std::tan(std::clamp(up, floor, most))};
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
  const Vec2 ahead_W = (R_WC * Vec3::UnitZ()).head<2>();  // the optical axis, horizontally
  if (p_.keep_in_view && has_last_ && dt > 0 && ahead_W.norm() > 1e-6) {
    const Vec2 f = ahead_W.normalized();
    const ViewAccel lim = ViewLimits(std::asin(std::clamp(O_v.z(), -1.0, 1.0)), K.VerticalFov() / 2);
    const Vec2 dv = out.v_W.head<2>() - last_v_W_.head<2>();
    const double along = dv.dot(f);
    out.v_W.head<2>() = last_v_W_.head<2>() + (dv - along * f) + std::clamp(along, -lim.brake * dt, lim.accel * dt) * f;
  }
  last_v_W_ = out.v_W;
  has_last_ = true;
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
