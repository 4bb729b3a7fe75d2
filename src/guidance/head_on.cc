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

}  // namespace interceptor
