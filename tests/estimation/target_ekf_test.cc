#include "estimation/target_ekf.h"

#include <gtest/gtest.h>

#include <random>

#include "core/figure_eight.h"

namespace interceptor {
namespace {

TEST(TargetEkf, TracksATargetOnAnEightBetterThanItsMeasurements) {
  const FigureEightPath path({PathShape::kLemniscate, Vec3(0, 0, 10), 50, 20, {}});
  TargetEkf ekf;
  std::mt19937_64 gen(3);
  std::normal_distribution<double> noise(0, 0.3);
  const double v = 7, dt = 0.05;
  double s = 0, sum_est = 0, sum_meas = 0, sum_pred = 0, sum_cv = 0;
  int n = 0, np = 0;
  for (double t = 0; t < 60; t += dt) {
    s += v * dt;
    const Vec3 truth = path.Position(s);
    PositionMeasurement z;
    z.p_W = truth + Vec3(noise(gen), noise(gen), noise(gen));
    z.cov = 0.09 * Mat3::Identity();
    ekf.Predict(dt);
    ekf.Update(z);
    if (t > 10) {
      sum_est += (ekf.position() - truth).squaredNorm();
      sum_meas += (z.p_W - truth).squaredNorm();
      // One second ahead (Algorithm 3, steps 2-3).
      sum_pred += (ekf.PredictPosition(20, dt) - path.Position(s + v * 1.0)).squaredNorm();
      // Against the straight line of a constant-velocity model from the same estimate.
      sum_cv += (ekf.position() + ekf.velocity() * 1.0 - path.Position(s + v * 1.0)).squaredNorm();
      ++n;
      ++np;
    }
  }
  const double est = std::sqrt(sum_est / n), meas = std::sqrt(sum_meas / n), pred = std::sqrt(sum_pred / np),
               cv = std::sqrt(sum_cv / np);
  std::printf("EKF: position RMS %.3f m (measurements %.3f m), 1 s prediction RMS %.3f m (straight line %.3f m)\n", est,
              meas, pred, cv);
  EXPECT_LT(est, 0.8 * meas);
  EXPECT_LT(pred, cv);  // the curvature model predicts the turns better than a straight line
  EXPECT_NEAR(ekf.state()(3), v, 0.7);
}

TEST(TargetEkf, PositionFromPixelPutsTheRangeAlongTheRay) {
  const CameraIntrinsics K = CameraIntrinsics::FromHorizontalFov(640, 480, 1.5);
  const Pose X_WC{R_BodyFromOpticalForward(), Vec3(1, 2, 3)};
  const PositionMeasurement z = PositionFromPixel(Vec2(K.cx, K.cy), 10, K, X_WC, 1.0, 0.05);
  EXPECT_NEAR((z.p_W - Vec3(11, 2, 3)).norm(), 0, 1e-9);
  EXPECT_NEAR(z.cov(0, 0), 0.25, 1e-9);  // (0.05 * 10)^2 along the ray (W x)
  EXPECT_NEAR(z.cov(1, 1), std::pow(10 / K.fx, 2), 1e-12);
}

TEST(TargetEkf, GatesOutliers) {
  TargetEkf ekf;
  PositionMeasurement z;
  z.cov = 0.01 * Mat3::Identity();
  for (int i = 0; i < 20; ++i) {
    z.p_W = Vec3(0.1 * i, 0, 10);
    ekf.Predict(0.1);
    ekf.Update(z);
  }
  z.p_W = Vec3(50, 50, 10);
  ekf.Predict(0.1);
  EXPECT_FALSE(ekf.Update(z));
  EXPECT_EQ(ekf.rejected(), 1);
}

}  // namespace
}  // namespace interceptor
