#include "core/frames.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace interceptor {

Mat3 RotX(double a) {
  Mat3 R;
  R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return R;
}
Mat3 RotY(double a) {
  Mat3 R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return R;
}
Mat3 RotZ(double a) {
  Mat3 R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

Mat3 RotationFromEulerZYX(const EulerZYX& e) { return RotZ(e.yaw) * RotY(e.pitch) * RotX(e.roll); }

EulerZYX EulerZYXFromRotation(const Mat3& R) {
  EulerZYX e;
  // R(2,0) = -sin(pitch); clamp against rounding just outside [-1, 1].
  e.pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  e.yaw = std::atan2(R(1, 0), R(0, 0));
  e.roll = std::atan2(R(2, 1), R(2, 2));
  return e;
}

Mat3 R_NedFromEnu() {
  Mat3 R;
  R << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return R;
}
Mat3 R_FrdFromFlu() { return Eigen::Vector3d(1, -1, -1).asDiagonal(); }

Vec3 EnuToNed(const Vec3& v_W) { return R_NedFromEnu() * v_W; }
Vec3 NedToEnu(const Vec3& v_N) { return R_NedFromEnu().transpose() * v_N; }

// R_NF = R_NW * R_WB * R_BF, with R_BF = R_FB^T = R_FrdFromFlu (self-inverse).
Mat3 AttitudeEnuFluToNedFrd(const Mat3& R_WB) { return R_NedFromEnu() * R_WB * R_FrdFromFlu(); }
Mat3 AttitudeNedFrdToEnuFlu(const Mat3& R_NF) { return R_NedFromEnu() * R_NF * R_FrdFromFlu(); }

double YawEnuToNed(double yaw_enu) { return WrapAngle(std::numbers::pi / 2 - yaw_enu); }
double YawNedToEnu(double yaw_ned) { return WrapAngle(std::numbers::pi / 2 - yaw_ned); }
double YawRateEnuToNed(double yaw_rate_enu) { return -yaw_rate_enu; }
double YawRateNedToEnu(double yaw_rate_ned) { return -yaw_rate_ned; }

Quat QuatFromMujoco(const double wxyz[4]) { return Quat(wxyz[0], wxyz[1], wxyz[2], wxyz[3]); }
void QuatToMujoco(const Quat& q, double wxyz[4]) {
  wxyz[0] = q.w();
  wxyz[1] = q.x();
  wxyz[2] = q.y();
  wxyz[3] = q.z();
}
std::array<double, 4> QuatToMujocoArray(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }

Mat3 R_BodyFromOpticalForward() {
  Mat3 R;
  // Columns are the optical axes expressed in B: C x = -B y, C y = -B z, C z = B x.
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R;
}

Mat3 R_BodyFromOptical(double pan, double tilt_down) {
  // Tilting down is a positive rotation about body y (left) in FLU.
  return RotZ(pan) * RotY(tilt_down) * R_BodyFromOpticalForward();
}

Mat3 R_GlFromOptical() { return Eigen::Vector3d(1, -1, -1).asDiagonal(); }

double WrapAngle(double a) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a <= 0) a += kTwoPi;
  return a - std::numbers::pi;
}

}  // namespace interceptor
