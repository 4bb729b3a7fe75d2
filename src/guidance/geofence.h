// The geo-fence (the paper's Section 4.4): the arena's convex hull, computed from its boundary
// points by qhull's quickhull (Barber et al. 1996), as a set of face planes.
//
//   inputs  the vehicle's position p_W and the mission's commanded velocity v_W (W, 20-50 Hz)
//   outputs the fence's velocity: a repulsion from the nearest point of every face inside the
//           margin, and the commanded velocity's outward component limited so that the vehicle,
//           braking at brake_accel after its autopilot's lag, stops before the hull's inner limit.
//
// Whatever the mission asks, the filtered command never carries the vehicle outside the hull
// (tested over 10,000 random episodes with the autopilot's response).
#pragma once

#include <string>
#include <vector>

#include "core/frames.h"

namespace interceptor {

struct HullFace {
  Vec3 normal;    // outward unit normal
  double offset;  // plane: normal . p + offset = 0; inside where normal . p + offset < 0
};

struct GeofenceParams {
  double margin = 5.0;          // [m] repulsion starts this far from a face
  double keep_out = 1.5;        // [m] the vehicle's centre stays at least this far inside
  double repulsion_gain = 0.8;  // [1/s] repulsive speed per metre inside the margin
  double brake_accel = 2.0;     // [m/s^2] deceleration the limit assumes (below the autopilot's)
  double response_lag = 0.8;    // [s] autopilot velocity time constant
  // The floor is where the balloons are and where the vehicles land: a thinner layer there.
  double floor_margin = 0.8;    // [m]
  double floor_keep_out = 0.9;  // [m] centre above the ground (the skids are 0.26 m below it)
};

class Geofence {
 public:
  // Builds the hull of `points` (at least 4, not coplanar). On failure ok() is false and
  // reason() says why (qhull's message).
  Geofence(const std::vector<Vec3>& points, const GeofenceParams& params = {});
  // The arena box of a scenario: size [m] and the pose of its frame A in W.
  static Geofence ForArena(const Vec3& size, const Pose& X_WA, const GeofenceParams& params = {});

  bool ok() const { return ok_; }
  const std::string& reason() const { return reason_; }
  const std::vector<HullFace>& faces() const { return faces_; }

  // Signed distance to a face plane: positive inside.
  double DistanceInside(const HullFace& f, const Vec3& p_W) const { return -(f.normal.dot(p_W) + f.offset); }
  // The smallest distance to any face (negative: outside).
  double Clearance(const Vec3& p_W) const;
  bool Contains(const Vec3& p_W) const { return Clearance(p_W) >= 0; }
  // The nearest point on a face's plane.
  Vec3 NearestPoint(const HullFace& f, const Vec3& p_W) const { return p_W + DistanceInside(f, p_W) * f.normal; }

  // The fenced command: v_cmd plus repulsion, with each outward component limited.
  Vec3 Filter(const Vec3& p_W, const Vec3& v_cmd_W) const;

 private:
  GeofenceParams params_;
  std::vector<HullFace> faces_;
  bool ok_ = false;
  std::string reason_;
};

}  // namespace interceptor
