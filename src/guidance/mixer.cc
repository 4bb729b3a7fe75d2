#include "guidance/mixer.h"

#include <algorithm>
#include <cmath>

namespace interceptor {

MixedCommand CommandMixer::Mix(const Vec3& v_mission, double yaw_rate, const Vec3& p, const Vec3& v, int priority,
                               const std::vector<Neighbour>& neighbours) {
  MixedCommand out;
  bool finite = v_mission.allFinite() && std::isfinite(yaw_rate) && p.allFinite() && v.allFinite();
  for (const Neighbour& n : neighbours) finite = finite && n.p_W.allFinite() && n.v_W.allFinite();
  if (!finite) {
    ++rejected_;
    out.held = true;
    return out;  // zero velocity: hold
  }
  // The mission command first capped, so the safety layers see what the vehicle could fly.
  Vec3 cmd = v_mission;
  const double h = cmd.head<2>().norm();
  if (h > limits_.max_speed) cmd.head<2>() *= limits_.max_speed / h;
  const AvoidanceResult a = avoidance_.Filter(p, v, priority, cmd, neighbours);
  out.avoiding = a.conflicts;
  const Vec3 fenced = fence_.Filter(p, a.v_W);
  out.fenced = (fenced - a.v_W).norm() > 1e-9;
  out.v_W = fenced;
  const double hh = out.v_W.head<2>().norm();
  if (hh > limits_.max_speed) out.v_W.head<2>() *= limits_.max_speed / hh;
  out.v_W.z() = std::clamp(out.v_W.z(), -limits_.max_descent, limits_.max_climb);
  out.yaw_rate = std::clamp(yaw_rate, -limits_.max_yaw_rate, limits_.max_yaw_rate);
  return out;
}

}  // namespace interceptor
