// The target EKF of the paper's Algorithm 3 (step 1): the target's position estimated from the
// ball's pixel centre and range, under a curvature (coordinated-turn) motion model: the target
// moves at speed v along heading psi, turning at rate omega (v times the path's curvature), with a
// vertical rate vz for tilted eights.
//
//   state   x = [p_x, p_y, p_z, v, psi, omega, v_z]  (W, SI)
//   predict at any rate with dt; update with a position measurement in W and its covariance
//   (PositionFromPixel makes one from a pixel, a range and the camera pose).
#pragma once

#include <Eigen/Core>

#include "core/camera_model.h"
#include "core/frames.h"

namespace interceptor {

struct PositionMeasurement {
  Vec3 p_W = Vec3::Zero();
  Mat3 cov = Mat3::Identity();  // [m^2]
};

// T = Z p / f of Algorithm 3 step 1c, in W: range along the pixel's ray, with the covariance of a
// pixel error (sigma_px) across the ray and a relative range error along it.
PositionMeasurement PositionFromPixel(const Vec2& pixel, double range, const CameraIntrinsics& K, const Pose& X_WC,
                                      double sigma_px, double sigma_range_rel);

struct TargetEkfParams {
  double accel_noise = 1.5;     // [m/s^2] along-track acceleration noise
  double turn_noise = 0.3;      // [rad/s^2] turn-rate noise
  double vertical_noise = 0.8;  // [m/s^2]
  double gate_sigma = 4.0;      // measurements farther than this many sigma are rejected
};

class TargetEkf {
 public:
  using State = Eigen::Matrix<double, 7, 1>;
  using Cov = Eigen::Matrix<double, 7, 7>;

  explicit TargetEkf(const TargetEkfParams& p = {}) : p_(p) {}
  bool initialised() const { return initialised_; }
  // From a first position, with a guess of the speed and heading (yaw of the velocity, W) and
  // the guess's standard deviation (the default: not known).
  void Initialise(const Vec3& p_W, const Mat3& cov, double speed_guess = 3.0, double heading_guess = 0,
                  double heading_sigma = 2.0);
  void Predict(double dt);
  // Returns false when the measurement was gated out (and counts it).
  bool Update(const PositionMeasurement& z);

  Vec3 position() const { return x_.head<3>(); }
  Vec3 velocity() const;
  const State& state() const { return x_; }
  const Cov& covariance() const { return P_; }
  int rejected() const { return rejected_; }
  // The state m steps of dt ahead under the motion model (Algorithm 3 steps 2-3).
  Vec3 PredictPosition(int m, double dt) const;

  static State Propagate(const State& x, double dt);
  static Vec3 VelocityOf(const State& x);

 private:
  TargetEkfParams p_;
  State x_ = State::Zero();
  Cov P_ = Cov::Identity();
  bool initialised_ = false;
  int rejected_ = 0;
};

}  // namespace interceptor
