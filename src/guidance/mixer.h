// Command mixing: the safety layers are always active. The one active mission command goes
// through collision avoidance, then the geo-fence, then the vehicle's limits. A non-finite input
// is rejected and counted, and the vehicle holds (zero velocity).
//
//   inputs  the mission's velocity and yaw rate, own state, the neighbours' shared states (W)
//   outputs the velocity and yaw rate for the adaptive controller / autopilot
#pragma once

#include <vector>

#include "guidance/avoidance.h"
#include "guidance/geofence.h"

namespace interceptor {

struct MixerLimits {
  double max_speed = 30 / 3.6;  // [m/s] horizontal
  double max_climb = 3.0;       // [m/s]
  double max_descent = 2.0;     // [m/s]
  double max_yaw_rate = 1.5;    // [rad/s]
};

struct MixedCommand {
  Vec3 v_W = Vec3::Zero();
  double yaw_rate = 0;
  bool held = false;    // an input was rejected: hold
  int avoiding = 0;     // neighbours this vehicle is yielding to
  bool fenced = false;  // the fence changed the command
};

class CommandMixer {
 public:
  CommandMixer(Geofence fence, CollisionAvoidance avoidance, MixerLimits limits)
      : fence_(std::move(fence)), avoidance_(avoidance), limits_(limits) {}
  MixedCommand Mix(const Vec3& v_mission_W, double yaw_rate, const Vec3& p_W, const Vec3& v_W, int priority,
                   const std::vector<Neighbour>& neighbours);
  int rejected() const { return rejected_; }
  const Geofence& fence() const { return fence_; }

 private:
  Geofence fence_;
  CollisionAvoidance avoidance_;
  MixerLimits limits_;
  int rejected_ = 0;
};

}  // namespace interceptor
