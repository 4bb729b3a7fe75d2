// Headless rendering of the vehicles' cameras with MuJoCo's OpenGL renderer. Shadows and MSAA
// are off; each call renders one camera, posed from World::CameraPose, so the picture and the
// perception's camera model agree to the pixel.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/gl_context.h"
#include "sim/world.h"

struct mjvScene_;

namespace interceptor::sim {

// An 8-bit RGB image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

struct RenderedFrame {
  std::string uav;
  CameraKind kind = CameraKind::kHand;
  double t_capture = 0;  // [s]
  CameraIntrinsics K;
  Pose X_WC;
  Image image;
};

class Renderer {
 public:
  // Creates the GL context and MuJoCo's render context for the world's model; nullptr + *error
  // when no headless GL is available.
  static std::unique_ptr<Renderer> Create(World& world, GlBackend backend, std::string* error);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders one camera now into `out` (reusing its buffer), with `binning` x `binning` pixels
  // read out as one (the same view at a fraction of the resolution).
  void Render(const std::string& uav, CameraKind kind, RenderedFrame& out, int binning = 1);
  const GlContext& gl() const { return *gl_; }

 private:
  struct Impl;
  explicit Renderer(World& world);
  void DropGoneGeoms(mjvScene_& scene) const;
  World& world_;
  std::unique_ptr<GlContext> gl_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace interceptor::sim
