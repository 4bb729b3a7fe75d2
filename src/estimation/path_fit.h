// Path fitting for Algorithm 3 (step 5): first the plane of the eight, by total least squares
// (the errors-in-variables fit: the normal is the direction of least spread), then the
// figure-eight in that plane, by Levenberg-Marquardt on the distances of the points to the
// curve, for both families (lemniscate and racetrack). The better family wins.
//
//   inputs  estimated target positions in W (tens to thousands)
//   outputs the fitted FigureEightParams (in W), the RMS residual, the coverage of the curve by
//           the data, and whether the fit is good enough to plan an interception on.
#pragma once

#include <string>
#include <vector>

#include "core/figure_eight.h"
#include "estimation/solver_summary.h"

namespace interceptor {

struct PlaneFit {
  Vec3 centroid = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();   // unit, pointing up (z >= 0)
  Mat3 R_WP = Mat3::Identity();  // plane frame: x along the major axis, z the normal
  double rms = 0;                // [m] out-of-plane residual
  bool ok = false;
};

PlaneFit FitPlane(const std::vector<Vec3>& points_W);

// The fit's options; Validate() says what is wrong, empty when nothing is.
struct PathFitParams {
  double good_rms = 1.2;       // [m] residual below which the fit is usable (it includes the
                               //     measurement noise; the curve itself is far better)
  double good_coverage = 0.8;  // share of the curve that has data near it
  // [m] an eight narrower than this is the curve folded along a straight stretch of data (both
  // legs on it, so it is covered and close), not a path the target flies: seed 70016 fitted a
  // racetrack 1.7 m wide at rms 0.22 m, coverage 0.95, to 6 s of a 19 m wide one
  double good_min_width = 5.0;
  int min_points = 60;
  int max_iterations = 60;
  int max_damping_raises = 8;    // raisings of the damping within one iteration
  double cost_tolerance = 1e-9;  // converged: a relative decrease of the cost below this ...
  double step_tolerance = 1e-7;  // ... or a step shorter than this
  std::string Validate() const;
};

struct PathFit {
  SolverSummary summary;     // why the solver stopped; usable() when params hold a fit
  FigureEightParams params;  // in W: centre, size and the plane's orientation
  double rms = 0;            // [m] distance of the points to the fitted curve
  double coverage = 0;       // [0, 1]
  int points = 0;
  bool good = false;  // rms, coverage and width good enough to use
};

PathFit FitFigureEight(const std::vector<Vec3>& points_W, const PathFitParams& params = {});
// Fits one family only.
PathFit FitFigureEightShape(const std::vector<Vec3>& points_W, PathShape shape, const PathFitParams& params = {});

}  // namespace interceptor
