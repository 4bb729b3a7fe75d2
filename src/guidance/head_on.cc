#include "guidance/head_on.h"

#include <algorithm>
#include <cmath>

namespace interceptor {

Vec3 LagCompensatedVelocity(const Vec3& err_W, const Vec3& v_W, double velocity_rise_s, double time_to_go_s,
                            double min_lead_s, double max_speed) {
  const double tau = velocity_rise_s / std::log(10.0), T = std::max(time_to_go_s, min_lead_s);
  const double k = tau * (1 - std::exp(-T / tau));
  Vec3 v = (err_W - k * v_W) / (T - k);
  if (v.norm() > max_speed) v *= max_speed / v.norm();
  return v;
}

std::optional<Vec3> StepAsideFromBall(const FigureEightPath& path, const PathMotion& ball, const Vec3& p_W,
                                      const Vec3& v_cmd_W, const BallWayClearance& c) {
  for (double tau = 0; tau <= c.horizon_s; tau += c.step_s) {
    const Vec3 ball_then = path.Position(ball.ArcAfter(tau));
    Vec3 away = p_W + tau * v_cmd_W - ball_then;
    away.z() = 0;
    if (away.norm() >= c.clearance_m) continue;
    Vec3 side = Vec3::UnitZ().cross(path.Tangent(ball.ArcAfter(tau)));
    side.z() = 0;
    if (side.dot(p_W - ball_then) < 0) side = -side;
    return Vec3(c.speed * side.normalized());
  }
  return std::nullopt;
}

const char* ToString(PassVerdict v) {
  switch (v) {
    case PassVerdict::kStay: return "stay";
    case PassVerdict::kSwingAcross: return "swing_across";
    case PassVerdict::kBasketOffAim: return "basket_off_aim";
  }
  return "?";
}

PassVerdict JudgePass(const Vec3& facing_W, const Vec3& ball_v_W, const Vec3& off_aim_W, const PassLimits& l) {
  const Vec3 across(-facing_W.y(), facing_W.x(), 0);
  if (across.norm() < 1e-9) return PassVerdict::kStay;
  const Vec3 a = across.normalized();
  if (std::abs(ball_v_W.dot(a)) > l.max_across_mps) return PassVerdict::kSwingAcross;
  if (std::abs(off_aim_W.dot(a)) > l.max_off_aim_m) return PassVerdict::kBasketOffAim;
  return PassVerdict::kStay;
}

Vec3 DodgeBall(const Vec3& ball_rel_W, const Vec3& v_rel_W, double speed) {
  Vec3 r(ball_rel_W.x(), ball_rel_W.y(), 0), v(v_rel_W.x(), v_rel_W.y(), 0);
  // The ball's closest approach, relative to the vehicle: r less its part along the flight.
  Vec3 miss = v.norm() > 1e-6 ? Vec3(r - r.dot(v.normalized()) * v.normalized()) : r;
  if (miss.norm() < 0.05) {
    // Dead on: to the left of the ball's flight as seen from the ball.
    const Vec3 along = v.norm() > 1e-6 ? Vec3(v.normalized()) : Vec3(-r.normalized());
    return speed * Vec3(-along.y(), along.x(), 0);
  }
  return -speed * miss.normalized();
}

}  // namespace interceptor
