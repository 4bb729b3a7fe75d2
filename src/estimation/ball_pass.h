// The ball's pass through a stand-off point (the grab task's head-on engagement): where on the
// fitted path the ball is and how it moves round it, where it passed a point on earlier laps,
// which UAV seen above it is its drone, and where it will cross the point's plane this time.
//
//   inputs  the fitted eight (W), the ball's motion round it, the stand-off point and its facing,
//           the hand camera's fixes of the ball (and of the drone above it) on the straight before
//           the point, at the camera's rate
//   outputs the predicted crossing of the point's plane (W), smoothed over a few frames, or none
//           while there is no fresh fix or no fit
#pragma once

#include <optional>
#include <vector>

#include "core/figure_eight.h"
#include "estimation/standoff.h"
#include "estimation/tethered_ball.h"

namespace interceptor {

// Where the ball passed near arc length s of the fitted eight, relative to it: the median offset
// of the latest measurements there (zero without enough of them). The fitted eight is planar; the
// ball is not: it swings out and up in the turns, and on the straights that follow it swings
// across as a pendulum, the same way at every lap.
Vec3 LocalOffset(const FigureEightPath& path, const std::vector<Vec3>& track_W, double s);

// A UAV seen at drone_W can be the drone that the ball seen at ball_W hangs from: above it and,
// across the line of sight, within the tether's length of it; along the line of sight within the
// length and the two ranges' errors.
bool TetheredAbove(const Vec3& drone_W, const Vec3& ball_W, const Vec3& camera_W, double length);

struct BallPassOptions {
  double fit_window_s = 0.6;    // [s] of the latest fixes that the tethered ball's model is fitted to
  double fixes_from_m = 14.0;   // [m] fixes closer than this along the straight before the point
  double fix_off_line_m = 3.0;  // [m] farther from the point's line, a fix is not the ball
  double fresh_s = 0.5;         // [s] the latest fix at most this old for a prediction
  double horizon_s = 3.0;       // [s] the farthest a pass is predicted
  double step_s = 0.02;         // [s]
  double smoothing_s = 0.2;     // [s] time constant of the predicted pass's smoothing
};

class BallPassPredictor {
 public:
  // length_m: the tether and the ball's radius, hook to the ball's centre.
  BallPassPredictor(double length_m, const BallPassOptions& options = {});

  // A new stand-off point: the fixes, the fit and the smoothed pass start over.
  void Reset();
  // Keeps a fix on the point's run-in (ahead of the point, near its line, newer than the last).
  void AddFix(const StandoffPoint& point, const TetherFix& fix);
  // The pass through the point's plane predicted at time t with the ball moving as `ball`,
  // smoothed; or the last smoothed one while it is fresh; or none.
  std::optional<Vec3> Pass(double t, const FigureEightPath& path, const PathMotion& ball, const StandoffPoint& point);

  const std::vector<TetherFix>& fixes() const { return fixes_; }

 private:
  std::optional<Vec3> Predict(double t, const FigureEightPath& path, const PathMotion& ball,
                              const StandoffPoint& point);

  BallPassOptions options_;
  TetheredBallParams model_;
  TetheredBallFitter fitter_;  // its buffers kept
  std::vector<TetherFix> fixes_;
  std::optional<TetheredBallEstimate> last_fit_;
  Vec3 pass_W_ = Vec3::Zero();    // smoothed
  std::optional<double> pass_t_;  // [s] when pass_W_ was last predicted
};

}  // namespace interceptor
