// Where a ball on a tether will be, from its state now and the path of the drone it hangs from.
// After the eight's turns the ball swings far (on the lemniscate at 7 m/s, up to 1.5 m across
// and 1.2 m up) and, on the lemniscate, differently at every lap: neither the fitted path nor
// where the ball passed before tells where it passes next. The swing itself is plain mechanics:
// gravity, a little drag, and a taut tether of known length to an anchor that flies the path.
//
//   inputs  the ball's position and velocity (W) at t0, the anchor's position as a function of
//           time (the drone seen above the ball, moved on along the fitted path), the tether
//   output  the ball's position at t1, by semi-implicit Euler steps with the tether as a
//           one-sided distance constraint (projection of position and velocity)
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/frames.h"
#include "estimation/solver_summary.h"

namespace interceptor {

struct TetheredBallParams {
  double length = 1.5;      // [m] anchor to the ball's centre
  double drag_rate = 0.07;  // [1/s] linear drag over mass
  double step = 0.005;      // [s]
};

struct BallState {
  Vec3 p_W = Vec3::Zero(), v_W = Vec3::Zero();
};

BallState PredictTetheredBall(const BallState& now, double t0, double t1, const std::function<Vec3(double)>& anchor_W,
                              const TetheredBallParams& params = {});

// One frame's sighting of the ball, with the drone above it when the same frame saw it.
struct TetherFix {
  double t = 0;
  Vec3 ball_W = Vec3::Zero();
  bool has_drone = false;
  Vec3 drone_W = Vec3::Zero();
  // Where the camera was: the fix's range error lies along the ray from it (without it, along
  // the line of approach).
  bool has_camera = false;
  Vec3 camera_W = Vec3::Zero();
};

struct TetheredBallEstimate {
  double t = 0;    // [s] the time of the state
  BallState ball;  // W
  Vec3 anchor_W = Vec3::Zero();
  double t_start = 0;  // [s] the fitted window's start, and the state there (a next fit starts from it)
  BallState start;
  double cost = 0;  // the weighted residuals' sum of squares, per fix
};

// How the tethered ball is fitted; Validate() says what is wrong, empty when nothing is.
struct TetheredBallFitOptions {
  double window_s = 0.6;         // [s] of the latest fixes fitted
  size_t min_fixes = 8;          // in the window, or no fit
  int max_iterations = 12;       // Levenberg-Marquardt iterations per start
  int max_damping_raises = 6;    // raisings of the damping within one iteration
  double sigma_across_m = 0.03;  // a fix's error across its ray and up
  double sigma_along_m = 0.5;    // ... along the line of approach, when its ray is unknown
  double range_error = 0.05;     // ... along its ray, over its range, when the ray is known
  double step_tolerance = 1e-5;  // converged: a step shorter than this (radians, rad/s) ...
  double cost_tolerance = 1e-6;  // ... or a relative decrease of the cost below this
  std::string Validate() const;
};

// The ball's state and its anchor from the fixes of a head-on approach, by fitting the model to
// the fixes of the last `window_s` seconds. A fix's range error (a few per cent) lies along its
// camera's ray, when the fix says where the camera was, or else along the line of approach
// `along_W`; across the ray it is good to centimetres. The unknowns are the tether's swing angles
// (fore-aft and sideways) and their rates at the window's start, found by Levenberg-Marquardt
// (a step is taken only when it lowers the cost); the trajectory comes from PredictTetheredBall;
// the residuals are weighted by the fixes' errors. The anchor is the drone's sightings, each moved
// to a common time by `anchor_shift_W` (the anchor's displacement along its path as a function of
// time) and averaged; with none in the window, the last fit's anchor carried along (close in, the
// drone leaves the camera's view).
// With `previous` (the last frame's estimate), the fit also starts from its trajectory and the
// better of the two fits is kept: from the fixes' first guess alone, successive frames' fits fell
// into different minima, and their predicted passes jumped by a metre.
// A fitter keeps its buffers from one fit to the next (a grab task fits every frame); summary()
// says why the last fit stopped (tests/estimation/tethered_ball_test.cc).
class TetheredBallFitter {
 public:
  explicit TetheredBallFitter(const TetheredBallFitOptions& options = {});
  // The state at the latest fix; empty with too few fixes in the window, no drone sighting in it
  // and no last fit, a degenerate line of approach, or invalid options.
  std::optional<TetheredBallEstimate> Fit(const std::vector<TetherFix>& fixes, const Vec3& along_W,
                                          const std::function<Vec3(double)>& anchor_shift_W,
                                          const TetheredBallParams& params,
                                          const TetheredBallEstimate* previous = nullptr);
  const SolverSummary& summary() const { return summary_; }
  const TetheredBallFitOptions& options() const { return options_; }

 private:
  struct ErrorAxes {
    Vec3 along, across, up;
    double sigma_along;
  };
  struct Problem;  // one fit's window, axes, anchor and model (tethered_ball.cc)
  struct Start {
    Eigen::Vector4d x;
    double cost = 0, initial_cost = 0;
    int iterations = 0;
    SolverTermination termination = SolverTermination::kMaxIterations;
  };
  void Residuals(const Problem& p, const Eigen::Vector4d& x, Eigen::VectorXd& r) const;
  std::optional<Start> Solve(const Problem& p, Eigen::Vector4d x);
  std::optional<TetheredBallEstimate> Fail(SolverTermination why, const std::string& message);

  TetheredBallFitOptions options_;
  SolverSummary summary_;
  std::vector<ErrorAxes> axes_;
  Eigen::VectorXd r_, r_trial_, r_probe_;
  Eigen::MatrixXd J_;
};

// One fit with a fitter of its own (window_s from `window`).
std::optional<TetheredBallEstimate> FitTetheredBall(const std::vector<TetherFix>& fixes, const Vec3& along_W,
                                                    const std::function<Vec3(double)>& anchor_shift_W,
                                                    const TetheredBallParams& params, double window = 0.6,
                                                    const TetheredBallEstimate* previous = nullptr);

}  // namespace interceptor
