// The head-on engagement's guidance (the grab task's stand-off strategy): the velocity that
// arrives through the autopilot's lag, and the way to a stand-off point kept clear of the ball's.
//
//   inputs  the vehicle's position and velocity (W), the goal and the time to go; the fitted path
//           and the ball's motion round it
//   outputs velocity set-points (W)
#pragma once

#include <optional>

#include "core/figure_eight.h"
#include "core/units.h"

namespace interceptor {

// The velocity that, through the autopilot's first-order lag (a velocity step reaching 90 % in
// velocity_rise_s), carries the vehicle over err_W in time_to_go_s (at least min_lead_s): with
// tau the lag's time constant and T the time to go, v = (err - k v_now) / (T - k) with
// k = tau (1 - exp(-T / tau)), the command whose lagged response integrates to err at T (a
// proportional law on the error overshoots behind the lag). At most max_speed.
Vec3 LagCompensatedVelocity(const Vec3& err_W, const Vec3& v_W, double velocity_rise_s, double time_to_go_s,
                            double min_lead_s, double max_speed);

struct BallWayClearance {
  double horizon_s = 3.0;    // the ball's way is kept clear this far ahead ...
  double clearance_m = 3.0;  // ... by this much, horizontally
  double step_s = 0.1;
  double speed = 3.0;  // [m/s] of the step aside
};

// Out of the ball's way in transit: when the vehicle at p_W flying v_cmd_W would come within the
// clearance of the ball (on its path at its speed) in the horizon, the velocity sideways off the
// ball's way there, away from it; none while the way is clear.
std::optional<Vec3> StepAsideFromBall(const FigureEightPath& path, const PathMotion& ball, const Vec3& p_W,
                                      const Vec3& v_cmd_W, const BallWayClearance& c = {});

// A head-on pass judged once, a second before the ball arrives: whether to stay on it, and why
// not. Over seeds 30000-30040 (oracle), every kept ball of the 34 crossed the grabber's axis at
// under 1.1 m/s, its basket within 0.36 m of the aim; the five knocked off crossed at 0.3-3.3 m/s
// (a swing, or a ball on another leg than the point's) or with the basket 0.67 m off the aim.
enum class PassVerdict { kStay, kSwingAcross, kBasketOffAim };
const char* ToString(PassVerdict v);
struct PassLimits {
  double max_across_mps = 1.2;  // the ball's speed across the basket's axis
  double max_off_aim_m = 0.45;  // the basket's distance across from where the ball will cross
};
// facing_W: the basket's axis (horizontal, toward the oncoming ball); ball_v_W: the ball's
// velocity; off_aim_W: the aim point less the basket's centre.
PassVerdict JudgePass(const Vec3& facing_W, const Vec3& ball_v_W, const Vec3& off_aim_W, const PassLimits& l = {});

// Out of the way of a ball given up on: horizontal, at `speed`, away from the line the ball
// flies relative to the vehicle (its closest approach). A ball coming dead on is dodged to the
// vehicle's left of it. ball_rel_W: the ball less the vehicle; v_rel_W: the ball's velocity less
// the vehicle's.
Vec3 DodgeBall(const Vec3& ball_rel_W, const Vec3& v_rel_W, double speed);

}  // namespace interceptor
