#include "core/frames.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace interceptor {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-12;

void ExpectVecNear(const Vec3& a, const Vec3& b, double tol = kTol) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "got " << a.transpose() << " want " << b.transpose();
}

TEST(Frames, CameraLookingAlongBodyX) {
  // GIVEN a forward camera; WHEN a point is straight ahead, right, or below in the image
  const Mat3 R_BC = R_BodyFromOpticalForward();
  ExpectVecNear(R_BC * Vec3(0, 0, 1), Vec3(1, 0, 0));   // optical axis = forward
  ExpectVecNear(R_BC * Vec3(1, 0, 0), Vec3(0, -1, 0));  // image right = body right = -y (FLU)
  ExpectVecNear(R_BC * Vec3(0, 1, 0), Vec3(0, 0, -1));  // image down = body down
  EXPECT_NEAR(R_BC.determinant(), 1.0, kTol);
}

TEST(Frames, CameraTiltedDownAndPanned) {
  // A camera tilted 90 deg down looks along -z of the body; panned 90 deg left it looks along +y.
  ExpectVecNear(R_BodyFromOptical(0, kPi / 2) * Vec3(0, 0, 1), Vec3(0, 0, -1));
  ExpectVecNear(R_BodyFromOptical(kPi / 2, 0) * Vec3(0, 0, 1), Vec3(0, 1, 0));
}

TEST(Frames, YawedVehicle) {
  // A vehicle yawed 90 deg (ENU, counter-clockwise from east) points north.
  const Mat3 R_WB = RotationFromEulerZYX({kPi / 2, 0, 0});
  ExpectVecNear(R_WB * Vec3(1, 0, 0), Vec3(0, 1, 0));
  ExpectVecNear(R_WB * Vec3(0, 1, 0), Vec3(-1, 0, 0));
  // Its forward camera sees a point 10 m north of it on the optical axis.
  const Mat3 R_WC = R_WB * R_BodyFromOpticalForward();
  ExpectVecNear(R_WC.transpose() * Vec3(0, 10, 0), Vec3(0, 0, 10));
  // As the autopilot sees it: heading 0 (north) in NED.
  EXPECT_NEAR(YawEnuToNed(kPi / 2), 0.0, kTol);
  EXPECT_NEAR(YawEnuToNed(0), kPi / 2, kTol);  // east is 90 deg clockwise from north
  // Turning left (counter-clockwise seen from above) lowers the NED heading.
  const double dt = 0.01, rate_enu = 0.5;
  EXPECT_NEAR(YawEnuToNed(kPi / 4 + rate_enu * dt) - YawEnuToNed(kPi / 4), YawRateEnuToNed(rate_enu) * dt, kTol);
  EXPECT_NEAR(YawRateNedToEnu(YawRateEnuToNed(rate_enu)), rate_enu, kTol);
}

TEST(Frames, PitchedAndRolledVehicle) {
  // Positive pitch (about body y = left) points the nose down.
  const Mat3 R_pitch = RotationFromEulerZYX({0, kPi / 6, 0});
  ExpectVecNear(R_pitch * Vec3(1, 0, 0), Vec3(std::cos(kPi / 6), 0, -std::sin(kPi / 6)));
  // Positive roll (about body x) lifts the left side: body y tilts up.
  const Mat3 R_roll = RotationFromEulerZYX({0, 0, kPi / 6});
  ExpectVecNear(R_roll * Vec3(0, 1, 0), Vec3(0, std::cos(kPi / 6), std::sin(kPi / 6)));
  // Hand-worked composition: yaw 90, pitch 90 -> forward points straight down; left points west.
  const Mat3 R = RotationFromEulerZYX({kPi / 2, kPi / 2, 0});
  ExpectVecNear(R * Vec3(1, 0, 0), Vec3(0, 0, -1), 1e-12);
  ExpectVecNear(R * Vec3(0, 1, 0), Vec3(-1, 0, 0), 1e-12);
}

TEST(Frames, EnuNedRoundTrip) {
  ExpectVecNear(EnuToNed(Vec3(1, 2, 3)), Vec3(2, 1, -3));
  ExpectVecNear(NedToEnu(EnuToNed(Vec3(-4, 5, 6))), Vec3(-4, 5, 6));
  ExpectVecNear(R_FrdFromFlu() * Vec3(1, 1, 1), Vec3(1, -1, -1));
}

TEST(Frames, RoundTripThroughEveryConversion) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> ang(-kPi, kPi), half(-kPi / 2 + 0.01, kPi / 2 - 0.01);
  for (int i = 0; i < 1000; ++i) {
    const EulerZYX e{ang(gen), half(gen), ang(gen)};
    const Mat3 R_WB = RotationFromEulerZYX(e);
    // Euler round trip.
    const EulerZYX back = EulerZYXFromRotation(R_WB);
    EXPECT_NEAR(WrapAngle(back.yaw - e.yaw), 0, 1e-9);
    EXPECT_NEAR(back.pitch - e.pitch, 0, 1e-9);
    EXPECT_NEAR(WrapAngle(back.roll - e.roll), 0, 1e-9);
    // ENU/FLU -> NED/FRD -> ENU/FLU.
    const Mat3 R_NF = AttitudeEnuFluToNedFrd(R_WB);
    EXPECT_NEAR((AttitudeNedFrdToEnuFlu(R_NF) - R_WB).norm(), 0, 1e-12);
    EXPECT_NEAR(R_NF.determinant(), 1, 1e-12);
    // The NED heading of the body's forward axis agrees with the ENU yaw.
    const Vec3 fwd_N = R_NF * Vec3(1, 0, 0);
    if (std::abs(e.pitch) < 1.4) {
      EXPECT_NEAR(WrapAngle(std::atan2(fwd_N.y(), fwd_N.x()) - YawEnuToNed(e.yaw)), 0, 1e-9);
    }
    // MuJoCo quaternion order.
    const Quat q(R_WB);
    double wxyz[4];
    QuatToMujoco(q, wxyz);
    EXPECT_EQ(wxyz[0], q.w());
    EXPECT_NEAR((QuatFromMujoco(wxyz).toRotationMatrix() - R_WB).norm(), 0, 1e-12);
    // Pose inverse and composition.
    const Pose X_WB{R_WB, Vec3(ang(gen), ang(gen), ang(gen))};
    const Pose I = X_WB * X_WB.inverse();
    EXPECT_NEAR((I.R - Mat3::Identity()).norm() + I.p.norm(), 0, 1e-12);
  }
}

TEST(Frames, MujocoQuaternionOrderIsWFirst) {
  // 90 deg about z: (w, x, y, z) = (cos 45, 0, 0, sin 45).
  const Quat q(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));
  const auto a = QuatToMujocoArray(q);
  EXPECT_NEAR(a[0], std::sqrt(0.5), kTol);
  EXPECT_NEAR(a[3], std::sqrt(0.5), kTol);
  EXPECT_NEAR(a[1], 0, kTol);
}

TEST(Frames, GlCameraLooksAlongMinusZ) {
  ExpectVecNear(R_GlFromOptical() * Vec3(0, 0, 1), Vec3(0, 0, -1));
  ExpectVecNear(R_GlFromOptical() * Vec3(0, 1, 0), Vec3(0, -1, 0));
}

TEST(Frames, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi / 2 - 2 * kPi), -kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 1e-15);
}

}  // namespace
}  // namespace interceptor
