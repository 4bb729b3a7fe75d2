#include "estimation/target_ekf.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

namespace interceptor {

namespace {
constexpr double kMinTurn = 1e-6;  // [rad/s] below this the model is a straight line
constexpr double kJacobianStep = 1e-6;
}  // namespace

PositionMeasurement PositionFromPixel(const Vec2& pixel, double range, const CameraIntrinsics& K, const Pose& X_WC,
                                      double sigma_px, double sigma_range_rel) {
  PositionMeasurement z;
  const Vec3 ray_C = PixelRay(K, pixel);
  z.p_W = X_WC.apply(range * ray_C);
  // Across the ray: the pixel error seen at this range; along it: the range error.
  const double s_across = range * sigma_px / K.fx;
  const double s_along = range * sigma_range_rel;
  const Vec3 e = X_WC.R * ray_C;
  z.cov = s_across * s_across * (Mat3::Identity() - e * e.transpose()) + s_along * s_along * e * e.transpose();
  return z;
}

void TargetEkf::Initialise(const Vec3& p, const Mat3& cov, double speed_guess, double heading_guess,
                           double heading_sigma) {
  x_.setZero();
  x_.head<3>() = p;
  x_(3) = speed_guess;
  x_(4) = WrapAngle(heading_guess);
  P_.setZero();
  P_.topLeftCorner<3, 3>() = cov;
  P_(3, 3) = 4.0;
  P_(4, 4) = heading_sigma * heading_sigma;
  P_(5, 5) = 0.25;
  P_(6, 6) = 1.0;
  initialised_ = true;
}

TargetEkf::State TargetEkf::Propagate(const State& x, double dt) {
  State y = x;
  const double v = x(3), psi = x(4), w = x(5);
  if (std::abs(w) > kMinTurn) {
    y(0) += v / w * (std::sin(psi + w * dt) - std::sin(psi));
    y(1) += v / w * (-std::cos(psi + w * dt) + std::cos(psi));
  } else {
    y(0) += v * std::cos(psi) * dt;
    y(1) += v * std::sin(psi) * dt;
  }
  y(2) += x(6) * dt;
  y(4) = WrapAngle(psi + w * dt);
  return y;
}

void TargetEkf::Predict(double dt) {
  if (!initialised_ || !(dt > 0)) return;
  // Numerical Jacobian of the motion model (7 states: cheap and exact enough).
  Cov F;
  const State f0 = Propagate(x_, dt);
  for (int i = 0; i < 7; ++i) {
    State xp = x_;
    xp(i) += kJacobianStep;
    State d = Propagate(xp, dt) - f0;
    d(4) = WrapAngle(d(4));
    F.col(i) = d / kJacobianStep;
  }
  Cov Q = Cov::Zero();
  const double qa = p_.accel_noise * p_.accel_noise, qw = p_.turn_noise * p_.turn_noise,
               qz = p_.vertical_noise * p_.vertical_noise;
  Q(3, 3) = qa * dt;
  Q(5, 5) = qw * dt;
  Q(6, 6) = qz * dt;
  // Position picks up the integrated velocity noise.
  Q(0, 0) = Q(1, 1) = qa * dt * dt * dt / 3;
  Q(2, 2) = qz * dt * dt * dt / 3;
  x_ = f0;
  P_ = F * P_ * F.transpose() + Q;
}

bool TargetEkf::Update(const PositionMeasurement& z) {
  if (!z.p_W.allFinite() || !z.cov.allFinite()) return false;
  if (!initialised_) {
    Initialise(z.p_W, z.cov);
    return true;
  }
  Eigen::Matrix<double, 3, 7> H = Eigen::Matrix<double, 3, 7>::Zero();
  H.leftCols<3>().setIdentity();
  const Vec3 y = z.p_W - x_.head<3>();
  const Mat3 S = H * P_ * H.transpose() + z.cov;
  const Mat3 S_inv = S.inverse();
  const double d2 = y.dot(S_inv * y);
  if (d2 > p_.gate_sigma * p_.gate_sigma * 3) {
    ++rejected_;
    return false;
  }
  const Eigen::Matrix<double, 7, 3> K = P_ * H.transpose() * S_inv;
  x_ += K * y;
  x_(4) = WrapAngle(x_(4));
  P_ = (Cov::Identity() - K * H) * P_;
  P_ = 0.5 * (P_ + P_.transpose());
  return true;
}

Vec3 TargetEkf::VelocityOf(const State& x) { return Vec3(x(3) * std::cos(x(4)), x(3) * std::sin(x(4)), x(6)); }

Vec3 TargetEkf::velocity() const { return VelocityOf(x_); }

Vec3 TargetEkf::PredictPosition(int m, double dt) const {
  State x = x_;
  for (int i = 0; i < m; ++i) x = Propagate(x, dt);
  return x.head<3>();
}

}  // namespace interceptor
