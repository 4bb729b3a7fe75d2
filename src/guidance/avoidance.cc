#include "guidance/avoidance.h"

#include <algorithm>
#include <cmath>

#include "guidance/collision_cone.h"

namespace interceptor {

AvoidanceResult CollisionAvoidance::Filter(const Vec3& p, const Vec3& v, int priority, const Vec3& v_cmd,
                                           const std::vector<Neighbour>& others) const {
  AvoidanceResult out;
  out.v_W = v_cmd;
  for (const Neighbour& o : others) {
    const Vec3 p_rel = o.p_W - p;
    const double r = p_rel.norm();
    if (r > params_.horizon || r < 1e-6) continue;
    const Vec3 e_r = p_rel / r;
    const LosVelocity los = DecomposeLosVelocity(p_rel, o.v_W - v);
    const bool conflict = InCollisionCone(los, params_.safe_radius) || r < params_.safe_radius;
    if (!conflict) continue;
    if (o.priority > priority) {
      // The other has priority: this one takes all of it.
    } else if (o.priority < priority) {
      continue;  // the other yields
    }
    const double share = o.priority == priority ? 0.5 : 1.0;
    ++out.conflicts;
    // Closing speed this vehicle may contribute along the LOS, from a braking curve over the
    // room left before the safe radius (its share of the room when both yield).
    const double room = std::max(0.0, share * (r - params_.safe_radius));
    const double a = params_.brake_accel, tau = params_.response_lag;
    const double v_allowed = -a * tau + std::sqrt(a * a * tau * tau + 2 * a * room);
    // The other's own motion along the LOS (toward us is negative), counted as this one's burden
    // in the share it does not take.
    const double other_toward = std::max(0.0, -o.v_W.dot(e_r));
    const double mine_allowed = v_allowed - (o.priority > priority ? other_toward : 0.5 * other_toward);
    const double mine = out.v_W.dot(e_r);
    if (mine > mine_allowed) out.v_W -= (mine - mine_allowed) * e_r;
    // Repulsive acceleration along the LOS, as a velocity, stronger the nearer it is.
    if (r < params_.safe_radius + params_.min_separation)
      out.v_W -= params_.repulsion_gain * (params_.safe_radius + params_.min_separation - r) * e_r;
  }
  return out;
}

}  // namespace interceptor
