// Vision-based guidance laws on the line of sight (LOS) to a target in a camera image.
//
//   TrackingLaw  the paper's Algorithm 1: an attractive-repulsive potential around the tracking
//                distance gives a speed along the LOS (toward the target when farther, away when
//                nearer); the LOS in C is rotated to W; the desired yaw follows the LOS with a PD
//                yaw-rate law. Ours on top: a view keeper that limits how fast the command's
//                forward part changes, so that the body-fixed camera's pitch keeps the target
//                in view.
//   PursuitLaw   Algorithm 2: pure pursuit along the LOS at V_t + V_excess, the same yaw law, and
//                the terminal push when the target fills the view, to break the magnetic link.
//
// Inputs per update (at the camera's rate): the target's pixel centre and (for tracking) its
// range, the camera intrinsics, R_WC at capture, the vehicle's yaw, dt. Outputs: a velocity in W
// [m/s] and a yaw rate [rad/s]. Non-finite inputs give a zero command and valid = false.
#pragma once

#include "core/camera_model.h"
#include "core/frames.h"

#include <vector>

namespace interceptor {

struct GuidanceCommand {
  Vec3 v_W = Vec3::Zero();  // [m/s]
  double yaw_rate = 0;      // [rad/s]
  bool valid = false;
};

// O^c of Algorithms 1 and 2: the unit LOS in C through a pixel (p = t - (w/2, h/2), (p, f) / |.|).
Vec3 LosOptical(const CameraIntrinsics& K, const Vec2& pixel);

// r_des = kp e + kd de/dt on the wrapped yaw error (Algorithm 1, steps 10-12).
class YawRateLaw {
 public:
  YawRateLaw(double kp, double kd, double max_rate) : kp_(kp), kd_(kd), max_rate_(max_rate) {}
  double Update(double yaw_des, double yaw, double dt);
  void Reset() { has_prev_ = false; }

 private:
  double kp_, kd_, max_rate_;
  double prev_error_ = 0;
  bool has_prev_ = false;
};

struct TrackingParams {
  double tracking_distance = 8.0;      // [m] D_track, the potential's equilibrium
  double attract_gain = 0.6;           // [1/s] speed per metre beyond D_track
  double repulse_gain = 1.0;           // [1/s] speed per metre inside D_track
  double max_speed = 30 / 3.6;         // [m/s]
  double kp_yaw = 1.8, kd_yaw = 0.15;  // yaw PD
  double max_yaw_rate = 1.5;           // [rad/s]
  bool horizontal_yaw_only = true;     // the yaw follows the horizontal projection of the LOS
  // Keeping the target in view (ours). The camera is fixed to the body, so the vehicle's pitch
  // moves the target up or down the image: a multirotor pitches nose-down atan(a/g) to speed up
  // along its heading at a. The command's forward part changes at most as fast as the pitch that
  // leaves the target view_margin inside the top (speeding up) or bottom (slowing down) of the
  // view, given the target's elevation. From the hover, the step to a 4 m/s target's speed had
  // pitched the vehicle 29 degrees and lost the target off the top of a 43-degree view for 0.7 s.
  bool keep_in_view = true;
  double view_margin = 0.06;    // [rad] inside the image's top and bottom edges
  double camera_tilt_down = 0;  // [rad] the camera's mounting below body x
  double min_view_accel = 1.0;  // [m/s^2] the forward change allowed however high the target
};

class TrackingLaw {
 public:
  explicit TrackingLaw(const TrackingParams& p = {}) : p_(p), yaw_(p.kp_yaw, p.kd_yaw, p.max_yaw_rate) {}
  // The potential's speed for a distance: positive toward the target.
  double PotentialSpeed(double distance) const;
  // target_speed: an estimate of the target's speed [m/s] added along the LOS while the target is
  // beyond the tracking distance (a feed-forward beyond the paper's law; 0 gives Algorithm 1 as
  // published, which trails a moving target by the distance its gain needs to match its speed).
  GuidanceCommand Update(const Vec2& pixel, double range, const CameraIntrinsics& K, const Mat3& R_WC, double yaw,
                         double dt, double target_speed = 0.0);
  // The view keeper's limit starts from the last command; Reset(v) starts it from the vehicle's
  // velocity as the law takes over (plain Reset: the first command is not limited).
  void Reset() {
    yaw_.Reset();
    has_last_ = false;
  }
  void Reset(const Vec3& v_now_W) {
    yaw_.Reset();
    last_v_W_ = v_now_W;
    has_last_ = v_now_W.allFinite();
  }
  const TrackingParams& params() const { return p_; }
  // The most the forward speed may rise (accel) and fall (brake) per second [m/s^2] with the
  // target at `elevation` [rad] above the horizon, seen by a camera of vertical half-view `half_view`.
  struct ViewAccel {
    double accel, brake;
  };
  ViewAccel ViewLimits(double elevation, double half_view) const;

 private:
  TrackingParams p_;
  YawRateLaw yaw_;
  Vec3 last_v_W_ = Vec3::Zero();
  bool has_last_ = false;
};

struct PursuitParams {
  double v_excess = 1.5;        // [m/s] above the target's speed
  double max_speed = 30 / 3.6;  // [m/s]
  double push_speed = 1.0;      // [m/s] extra forward speed in the terminal push
  double fill_fraction = 0.35;  // push when the target's radius exceeds this share of the half-height
  double kp_yaw = 2.0, kd_yaw = 0.1;
  double max_yaw_rate = 1.5;  // [rad/s]
};

class PursuitLaw {
 public:
  explicit PursuitLaw(const PursuitParams& p = {}) : p_(p), yaw_(p.kp_yaw, p.kd_yaw, p.max_yaw_rate) {}
  // target_speed: V_t [m/s] (0 for a balloon); radius_px: apparent radius for the terminal push.
  GuidanceCommand Update(const Vec2& pixel, double radius_px, double target_speed, const CameraIntrinsics& K,
                         const Mat3& R_WC, double yaw, double dt);
  bool pushing() const { return pushing_; }
  void Reset() {
    yaw_.Reset();
    pushing_ = false;
  }

 private:
  PursuitParams p_;
  YawRateLaw yaw_;
  bool pushing_ = false;
};

// The balloon pass test of the paper's Section 5: from the current position, the vector to the
// position registered at detection and the vector to the balloon's estimated position point in
// opposite directions while the balloon is ahead, and the same way once it is behind.
class BalloonPassTest {
 public:
  BalloonPassTest(const Vec3& registered_W, const Vec3& balloon_W) : registered_(registered_W), balloon_(balloon_W) {}
  // True once the dot product has changed sign from negative to positive.
  bool Update(const Vec3& p_W);
  double last_dot() const { return last_dot_; }

 private:
  Vec3 registered_, balloon_;
  bool seen_negative_ = false;
  double last_dot_ = 0;
};

// Index of the nearest balloon to p_W among candidates (-1 if none): the paper pops nearest first.
int NearestFirst(const Vec3& p_W, const std::vector<Vec3>& balloons_W, const std::vector<bool>& done);

}  // namespace interceptor
