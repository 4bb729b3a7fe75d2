#include "mission/tasks/task_util.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace interceptor::tasks {

double Altitude(const VehicleState& s) { return s.p_W.z() - kSkid; }

Vec3 GoTo(const Vec3& goal, const VehicleState& s, double v_max) {
  Vec3 v = kGoToGain * (goal - s.p_W);
  if (v.norm() > v_max) v *= v_max / v.norm();
  return v;
}

double YawTo(double yaw_des, const VehicleState& s) {
  return std::clamp(kYawGain * WrapAngle(yaw_des - s.yaw), -kYawRateMax, kYawRateMax);
}

double YawOf(const Vec3& d) { return std::atan2(d.y(), d.x()); }

const Detection* Find(const Detections* d, DetectionClass cls, const Vec3* near_W) {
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

void FollowLaw(const GuidanceCommand& last, const VehicleState& s, TaskOutput& o) {
  if (last.valid) {
    o.v_W = last.v_W;
    o.yaw_rate = last.yaw_rate;
  }
  if (Altitude(s) < kKeepAbove) o.v_W.z() = std::max(o.v_W.z(), kKeepAboveClimb);
}

GuidanceCommand ContinueSetpoint(const VehicleCommand& sp) {
  GuidanceCommand g;
  g.valid = sp.stamp >= 0 && sp.mode == FlightMode::kVelocity;
  if (g.valid) g.v_W = sp.v_W, g.yaw_rate = sp.yaw_rate;
  return g;
}

bool BallLostFor(const TaskContext& c, double lost_after, TaskOutput& o) {
  if (c.know.last_ball_seen && c.t - *c.know.last_ball_seen <= lost_after) return false;
  o.event = MissionEvent::kBallLost;
  o.failed = true;
  return true;
}

bool BallOnGround(const TaskContext& c) {
  return c.know.ball_low_since && c.know.last_ball_seen && c.t - *c.know.last_ball_seen < 0.5 &&
         c.t - *c.know.ball_low_since > kBallOnGroundFor;
}

Vec3 ClearOfTargetPath(const Vec3& p_W, const Knowledge& k) {
  std::vector<Vec2> where;
  for (const Vec3& q : k.ball_track_W) where.push_back(q.head<2>());
  if (const FigureEightPath* path = k.path ? &*k.path : k.team_path ? &*k.team_path : nullptr)
    for (double s = 0; s < path->length(); s += 1.0) where.push_back(path->Position(s).head<2>());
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

}  // namespace interceptor::tasks
