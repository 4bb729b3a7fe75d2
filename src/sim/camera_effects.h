// What a real camera adds to a picture, on request (the scenario's cameras.stress), so that the
// perception pipeline is tested under it:
//  - motion blur along the image motion of the camera's rotation during the exposure;
//  - sun glare: a low sun at a fixed bearing; when it is in view (or just outside), a veiling
//    glow, a bright disc and lens-flare ghosts on the line through the image centre;
//  - Gaussian sensor noise per pixel and channel, from a seeded generator.
// The image is 8-bit RGB, rows top to bottom.
#pragma once

#include <cstdint>

#include "core/camera_model.h"
#include "core/frames.h"
#include "core/scenario.h"

namespace interceptor::sim {

struct Image;

struct SunGlare {
  double elevation = 0.2;    // [rad] a low sun: into the cameras that look along the arena
  double azimuth = 0.4;      // [rad] from W's x, counter-clockwise
  Vec3 direction_W() const;  // unit vector toward the sun
};

class CameraEffects {
 public:
  CameraEffects(const StressConfig& config, std::uint64_t seed) : c_(config), seed_(seed) {}
  bool active() const { return c_.noise_sigma > 0 || c_.motion_blur || c_.glare; }

  // w_WC_C: the camera's angular velocity in C [rad/s] (for the blur).
  void Apply(Image& image, const CameraIntrinsics& K, const Pose& X_WC, const Vec3& w_WC_C);

 private:
  StressConfig c_;
  SunGlare sun_;
  std::uint64_t seed_;
  std::uint64_t frame_ = 0;
};

}  // namespace interceptor::sim
