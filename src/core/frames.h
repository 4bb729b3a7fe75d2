// Frames and rotations, in the monogram notation of docs/architecture.md ("Frames and units").
//
//   W  world, ENU (x east, y north, z up), origin on the ground at the arena centre
//   B  body, FLU (x forward, y left, z up)
//   C  camera optical frame (x right, y down, z forward along the optical axis)
//   N  a local NED frame (x north, y east, z down), as autopilots use
//   F  body FRD (x forward, y right, z down), as autopilots use
//
// R_AB maps a vector expressed in B into A: v_A = R_AB * v_B. Every conversion between
// conventions lives in exactly one named function below; nothing else in the code base
// re-derives a sign flip or a quaternion order.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace interceptor {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// A rigid transform X_AB: the pose of frame B in frame A (p_A = R_AB p_B + p_AB).
struct Pose {
  Mat3 R = Mat3::Identity();  // R_AB
  Vec3 p = Vec3::Zero();      // p_AB [m]

  Vec3 apply(const Vec3& p_B) const { return R * p_B + p; }
  Pose inverse() const { return {R.transpose(), -R.transpose() * p}; }
  Pose operator*(const Pose& X_BC) const { return {R * X_BC.R, R * X_BC.p + p}; }
};

// Euler angles of a body in W, ZYX intrinsic (yaw about z, then pitch about the new y, then
// roll about the new x) [rad]. In FLU/ENU a positive pitch points the nose DOWN (right-handed
// about body y, which points left) and a positive roll lowers the right side.
struct EulerZYX {
  double yaw = 0;    // [rad] about W z, counter-clockwise from east
  double pitch = 0;  // [rad] about body y (left)
  double roll = 0;   // [rad] about body x (forward)
};

// R_WB from ZYX Euler angles: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Mat3 RotationFromEulerZYX(const EulerZYX& e);
// The inverse of RotationFromEulerZYX; pitch in [-pi/2, pi/2].
EulerZYX EulerZYXFromRotation(const Mat3& R);

// Elementary rotations about a frame's own axes [rad].
Mat3 RotX(double angle);
Mat3 RotY(double angle);
Mat3 RotZ(double angle);

// --- ENU/FLU <-> NED/FRD: the autopilot boundary -------------------------------------------
// The fixed rotation between a world ENU frame and a NED frame at the same origin.
// R_NW maps ENU vectors to NED: (e, n, u) -> (n, e, -u). It is its own inverse.
Mat3 R_NedFromEnu();
// Body FLU to FRD: (f, l, u) -> (f, -l, -u). Its own inverse.
Mat3 R_FrdFromFlu();
// A vector (position or velocity) in W (ENU) expressed in N (NED), and back.
Vec3 EnuToNed(const Vec3& v_W);
Vec3 NedToEnu(const Vec3& v_N);
// A body attitude R_WB (ENU, FLU) as the autopilot's R_NF (NED, FRD), and back.
Mat3 AttitudeEnuFluToNedFrd(const Mat3& R_WB);
Mat3 AttitudeNedFrdToEnuFlu(const Mat3& R_NF);
// Heading: ENU yaw is counter-clockwise from east; NED yaw is clockwise from north.
double YawEnuToNed(double yaw_enu);
double YawNedToEnu(double yaw_ned);
// A yaw rate: about W z (up) counter-clockwise, about N z (down) clockwise: the sign flips.
double YawRateEnuToNed(double yaw_rate_enu);
double YawRateNedToEnu(double yaw_rate_ned);

// --- MuJoCo's quaternion order ---------------------------------------------------------------
// MuJoCo stores quaternions as (w, x, y, z); Eigen's coeffs() are (x, y, z, w). These two
// functions are the only place where that order is converted.
Quat QuatFromMujoco(const double wxyz[4]);
void QuatToMujoco(const Quat& q, double wxyz[4]);
std::array<double, 4> QuatToMujocoArray(const Quat& q);

// --- Cameras ---------------------------------------------------------------------------------
// R_BC of a camera whose optical axis (C z) points along body x, with image x to the vehicle's
// right (-B y) and image y down (-B z). Other mountings compose this with a body rotation.
Mat3 R_BodyFromOpticalForward();
// R_BC for a camera mounted with the given pan (about B z) and tilt (positive down) [rad],
// starting from the forward-looking mount.
Mat3 R_BodyFromOptical(double pan, double tilt_down);

// MuJoCo cameras look along their own -z with y up (OpenGL convention); C looks along +z with
// y down. R_GC maps optical-frame vectors into MuJoCo camera-frame ("G" for GL) vectors.
Mat3 R_GlFromOptical();

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle);

}  // namespace interceptor
