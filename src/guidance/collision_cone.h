// The collision cone of Chakravarthy and Ghose, as the paper uses it twice: to size the grabber's
// and popper's end effectors (Section 4.2, eq. virtualrad) and to detect inter-UAV conflicts
// (Section 4.5).
//
// For an object at relative position p_rel = p_other - p_self and relative velocity
// v_rel = v_other - v_self, split v_rel in the line-of-sight frame:
//   V_r      = v_rel . e_r                      (negative while closing)
//   V_theta  = v_rel . e_theta,  e_theta = horizontal, normal to the LOS (azimuth direction)
//   V_phi    = v_rel . e_phi,    e_phi   = e_r x e_theta completes the frame (elevation)
// A sphere of radius R around the other object will be entered (on straight-line motion) iff
//   r0^2 (V_theta^2 + V_phi^2) <= R^2 (V_theta^2 + V_phi^2 + V_r^2)   and   V_r < 0,
// and the least R for which that holds is the miss distance r0 |V_perp| / |v_rel|.
#pragma once

#include "core/frames.h"

namespace interceptor {

struct LosVelocity {
  double v_r = 0;      // [m/s] along the LOS, negative when closing
  double v_theta = 0;  // [m/s] normal to the LOS, horizontal
  double v_phi = 0;    // [m/s] normal to the LOS, completing the frame
  double range = 0;    // [m] r0
};

// Components of v_rel in the LOS frame of p_rel (both in one frame, W usually).
// A zero p_rel gives a zero range and v_r = -|v_rel| (already in contact).
LosVelocity DecomposeLosVelocity(const Vec3& p_rel, const Vec3& v_rel);

// True when the pair is closing and will pass within safe_radius on straight-line motion.
bool InCollisionCone(const LosVelocity& los, double safe_radius);

// The least radius of a virtual sphere that the point target will enter (eq. virtualrad): the
// miss distance on straight-line motion. Returns +infinity when the pair is not closing.
double MinimumEquivalentRadius(const LosVelocity& los);

// Time to the closest approach on straight-line motion [s]; 0 when not closing.
double TimeToClosestApproach(const Vec3& p_rel, const Vec3& v_rel);

}  // namespace interceptor
