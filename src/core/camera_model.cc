#include "core/camera_model.h"

#include <cmath>

namespace interceptor {

CameraIntrinsics CameraIntrinsics::FromHorizontalFov(int width, int height, double hfov) {
  CameraIntrinsics K;
  K.width = width;
  K.height = height;
  K.fx = K.fy = (width / 2.0) / std::tan(hfov / 2);
  K.cx = width / 2.0;
  K.cy = height / 2.0;
  return K;
}

CameraIntrinsics CameraIntrinsics::Binned(int factor) const {
  if (factor <= 1) return *this;
  CameraIntrinsics K = *this;
  K.width = width / factor;
  K.height = height / factor;
  K.fx = fx / factor;
  K.fy = fy / factor;
  K.cx = cx / factor;
  K.cy = cy / factor;
  return K;
}

double CameraIntrinsics::VerticalFov() const { return 2 * std::atan((height / 2.0) / fy); }
double CameraIntrinsics::HorizontalFov() const { return 2 * std::atan((width / 2.0) / fx); }

std::optional<Vec2> ProjectToPixel(const CameraIntrinsics& K, const Vec3& p_C) {
  if (!(p_C.z() > 1e-9)) return std::nullopt;
  return Vec2(K.cx + K.fx * p_C.x() / p_C.z(), K.cy + K.fy * p_C.y() / p_C.z());
}

Vec3 PixelRay(const CameraIntrinsics& K, const Vec2& uv) {
  return Vec3((uv.x() - K.cx) / K.fx, (uv.y() - K.cy) / K.fy, 1.0).normalized();
}

bool InImage(const CameraIntrinsics& K, const Vec2& uv, double m) {
  return uv.x() >= m && uv.y() >= m && uv.x() < K.width - m && uv.y() < K.height - m;
}

double SphereRadiusPx(const CameraIntrinsics& K, double radius, double distance) {
  // The silhouette of a sphere subtends asin(r/d); on the axis its image radius is f tan(asin(r/d)).
  if (distance <= radius) return K.fx * 1e3;
  return K.fx * radius / std::sqrt(distance * distance - radius * radius);
}

double RangeFromSphereRadius(const CameraIntrinsics& K, double radius, double radius_px) {
  if (!(radius_px > 0)) return -1;
  const double t = radius_px / K.fx;  // tan of the half-angle
  return radius * std::sqrt(1 + 1 / (t * t));
}

}  // namespace interceptor
