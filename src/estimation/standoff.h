// Stand-off points of Algorithm 3 (step 6): places on the fitted path where a grabber waits for
// the ball, facing the oncoming target, so that the engagement is near head-on and within the
// interceptor's speed limit (the paper's Section 4.2 shows head-on needs the smallest gripper).
//
//   inputs  the fitted target path (W), the target's arc length and speed now, the ball's drop
//           below the target, the interceptor's position and speed limit
//   outputs candidate points sorted by the time the target takes to arrive, each with its
//           heading, the path's curvature there, and whether the interceptor can be there first.
//           Only points on a straight run-in and clear of the path's other legs are candidates.
#pragma once

#include <optional>
#include <vector>

#include "core/figure_eight.h"

namespace interceptor {

struct StandoffParams {
  double interceptor_speed = 5.0;  // [m/s] transit speed to the point
  double settle_time = 4.0;        // [s] to arrive, stop and face the target before it comes
  double max_curvature = 0.05;     // [1/m] only points on nearly straight stretches ...
  double run_in = 10.0;            // [m] ... that the target has flown straight for this long
  // The eight crosses itself: a grabber waiting near the crossing, facing one leg, is in the
  // way of the other (the ball and the drone come at it from the side or from behind). Points
  // are kept this far from every part of the path more than `clearance_arc` of arc away.
  double clearance = 5.0;       // [m]
  double clearance_arc = 15.0;  // [m]
  double ball_drop = 1.5;       // [m] the ball below the target (tether + radius)
  int samples = 96;             // candidates along one lap
};

struct StandoffPoint {
  Vec3 p_W = Vec3::Zero();        // where the basket should be when the ball arrives
  Vec3 facing_W = Vec3::UnitX();  // unit, horizontal: toward the oncoming target
  double s = 0;                   // [m] arc length on the target's path
  double time_to_go = 0;          // [s] until the target gets there
  double curvature = 0;           // [1/m]
  bool feasible = false;
};

// Curvature of the path at arc length s [1/m], from the turn of the tangent over +-ds.
double PathCurvature(const FigureEightPath& path, double s, double ds = 1.0);

// `direction` is +1 when the target travels with increasing arc length, -1 against it.
std::vector<StandoffPoint> PlanStandoffs(const FigureEightPath& path_W, double s_target, double target_speed,
                                         const Vec3& p_interceptor_W, const StandoffParams& params = {},
                                         double direction = 1.0);

// The stand-off point a grabber is headed for: replanned at most every replan_every_s, kept while
// it stays among the candidates (switching costs the wait; once there, the chosen point is no
// longer "feasible" by the planner's margin), else the first feasible candidate.
class StandoffSelector {
 public:
  explicit StandoffSelector(double replan_every_s = 1.0) : replan_every_s_(replan_every_s) {}
  // True when it chose a new point.
  bool Update(double t, const FigureEightPath& path, const PathMotion& ball, const Vec3& p_W,
              const StandoffParams& params);
  void Drop() { has_point_ = false; }  // given up (not reached in time, or passed): choose again
  void ReplanNow() { last_plan_.reset(); }
  bool has_point() const { return has_point_; }
  const StandoffPoint& point() const { return point_; }

 private:
  double replan_every_s_;
  StandoffPoint point_;
  bool has_point_ = false;
  std::optional<double> last_plan_;  // [s]
};

}  // namespace interceptor
