// Inter-UAV collision avoidance by the collision cone (the paper's Section 4.5), on positions and
// velocities the vehicles share.
//
//   inputs  own position and velocity, own priority, the other vehicles' positions, velocities
//           and priorities (W), the mission's commanded velocity (20-50 Hz)
//   outputs a velocity to add to the command: for every vehicle that is in the collision cone
//           (safe radius R, closing) and nearer than the horizon, a repulsion along the line of
//           sight, sized so that the closing speed this vehicle is responsible for can be braked
//           away before the safe radius. Only the lower-priority vehicle yields; equals share.
#pragma once

#include <string>
#include <vector>

#include "core/frames.h"

namespace interceptor {

struct Neighbour {
  std::string id;
  Vec3 p_W = Vec3::Zero();
  Vec3 v_W = Vec3::Zero();
  int priority = 0;  // higher = more important (grabbing beats everything else)
};

struct AvoidanceParams {
  double safe_radius = 3.0;     // [m] R of the collision cone
  double horizon = 30.0;        // [m] conflicts farther than this are ignored
  double brake_accel = 1.2;     // [m/s^2] deceleration assumed for the own share
  double response_lag = 0.8;    // [s] autopilot velocity time constant
  double min_separation = 1.5;  // [m] hard repulsion inside this (in or out of the cone)
  double repulsion_gain = 1.5;  // [1/s]
};

struct AvoidanceResult {
  Vec3 v_W = Vec3::Zero();  // [m/s] the command after avoidance
  int conflicts = 0;        // vehicles that made this one yield
};

class CollisionAvoidance {
 public:
  explicit CollisionAvoidance(const AvoidanceParams& params = {}) : params_(params) {}
  AvoidanceResult Filter(const Vec3& p_W, const Vec3& v_W, int priority, const Vec3& v_cmd_W,
                         const std::vector<Neighbour>& others) const;
  const AvoidanceParams& params() const { return params_; }

 private:
  AvoidanceParams params_;
};

}  // namespace interceptor
