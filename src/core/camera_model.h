// The pinhole camera model shared by the simulator's renderer, its oracle and the perception
// code: one definition of intrinsics and projection, so a pixel means the same thing everywhere.
//
// Image frame I: u to the right, v down, in pixels, with pixel (i, j) covering [i, i+1) x [j, j+1);
// the optical axis pierces the image at (cx, cy). Camera frame C: x right, y down, z forward.
#pragma once

#include <optional>

#include "core/frames.h"

namespace interceptor {

struct CameraIntrinsics {
  int width = 640;   // [px]
  int height = 480;  // [px]
  double fx = 500;   // [px]
  double fy = 500;   // [px]
  double cx = 320;   // [px]
  double cy = 240;   // [px]

  // Square pixels, principal point at the image centre, from the horizontal field of view [rad].
  static CameraIntrinsics FromHorizontalFov(int width, int height, double hfov);
  // The same camera read out with factor x factor pixels binned into one (the same field of view).
  CameraIntrinsics Binned(int factor) const;
  double VerticalFov() const;    // [rad]
  double HorizontalFov() const;  // [rad]
};

// Pixel of a point in C; empty when the point is behind the camera (z <= 0).
std::optional<Vec2> ProjectToPixel(const CameraIntrinsics& K, const Vec3& p_C);
// Unit ray in C through a pixel.
Vec3 PixelRay(const CameraIntrinsics& K, const Vec2& uv);
// True when a pixel lies inside the image (with a margin in pixels).
bool InImage(const CameraIntrinsics& K, const Vec2& uv, double margin_px = 0);
// Apparent radius [px] of a sphere of radius r [m] at distance d [m] on the optical axis.
double SphereRadiusPx(const CameraIntrinsics& K, double radius, double distance);
// Range [m] to a sphere of radius r [m] that appears with radius_px (inverse of SphereRadiusPx).
double RangeFromSphereRadius(const CameraIntrinsics& K, double radius, double radius_px);

}  // namespace interceptor
