#include "sim/renderer.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstring>
#include <map>

#include "core/error.h"
#include "core/units.h"
#include "sim/camera_effects.h"
#include "sim/mjcf.h"

namespace interceptor::sim {

namespace {
constexpr int kMaxSceneGeoms = 4000;
constexpr double kNearClip = 0.03;  // [m]
constexpr double kFarClip = 300.0;  // [m]
}  // namespace

struct Renderer::Impl {
  mjvScene scene;
  mjvOption option;
  mjrContext context;
  std::vector<std::uint8_t> flipped;
  std::unique_ptr<CameraEffects> effects;
  std::map<std::string, std::pair<double, Mat3>> last_pose;  // per camera: when, and R_WC
};

Renderer::Renderer(World& world) : world_(world) {}

// The world's geoms that are gone (popped balloons, open gates) leave the scene, in order.
void Renderer::DropGoneGeoms(mjvScene_& scene) const {
  int kept = 0;
  for (int i = 0; i < scene.ngeom; ++i) {
    const mjvGeom& g = scene.geoms[i];
    if (g.objtype == mjOBJ_GEOM && world_.GeomGone(g.objid)) continue;
    scene.geoms[kept++] = g;
  }
  scene.ngeom = kept;
}

std::unique_ptr<Renderer> Renderer::Create(World& world, GlBackend backend, std::string* error) {
  int w = 0, h = 0;
  for (CameraKind k : kCameraKinds) {
    const CameraIntrinsics K = world.Intrinsics(k);
    w = std::max(w, K.width);
    h = std::max(h, K.height);
  }
  auto r = std::unique_ptr<Renderer>(new Renderer(world));
  r->gl_ = GlContext::Create(backend, w, h, error);
  if (!r->gl_) return nullptr;
  const mjModel* m = world.model().m();
  if (m->vis.global.offwidth < w || m->vis.global.offheight < h) {
    *error = "the model's offscreen buffer is smaller than the largest camera";
    return nullptr;
  }
  // MuJoCo scales the clip planes by the model's extent (about 100 m here): set them in metres.
  mjModel* mm = world.model().m();
  mm->vis.map.znear = static_cast<float>(kNearClip / mm->stat.extent);
  mm->vis.map.zfar = static_cast<float>(kFarClip / mm->stat.extent);
  r->impl_ = std::make_unique<Impl>();
  Impl& I = *r->impl_;
  mjv_defaultScene(&I.scene);
  mjv_defaultOption(&I.option);
  mjr_defaultContext(&I.context);
  mjv_makeScene(m, &I.scene, kMaxSceneGeoms);
  mjr_makeContext(m, &I.context, mjFONTSCALE_50);
  mjr_setBuffer(mjFB_OFFSCREEN, &I.context);
  if (I.context.currentBuffer != mjFB_OFFSCREEN) {
    *error = "no offscreen framebuffer";
    return nullptr;
  }
  I.scene.flags[mjRND_SHADOW] = 0;
  I.scene.flags[mjRND_REFLECTION] = 0;
  I.scene.flags[mjRND_SKYBOX] = 1;
  for (int g = 0; g < mjNGROUP; ++g) I.option.geomgroup[g] = 1;
  I.effects = std::make_unique<CameraEffects>(world.scenario().cameras.stress, world.scenario().seed);
  return r;
}

Renderer::~Renderer() {
  if (impl_) {
    mjr_freeContext(&impl_->context);
    mjv_freeScene(&impl_->scene);
  }
}

void Renderer::Render(const std::string& uav, CameraKind kind, RenderedFrame& out, int binning) {
  mjModel* m = world_.model().m();
  mjData* d = world_.model().d();
  Impl& I = *impl_;
  const int cam = mj_name2id(m, mjOBJ_CAMERA, names::Camera(uav, ToString(kind)).c_str());
  INTERCEPTOR_CHECK(cam >= 0, "camera missing from the model");
  out.uav = uav;
  out.kind = kind;
  out.t_capture = d->time;
  out.K = world_.Intrinsics(kind).Binned(binning);
  out.X_WC = world_.CameraPose(uav, kind);
  // MuJoCo's cameras look along their -z with y up; ours (optical) along +z with y down.
  const Mat3 R_WG = out.X_WC.R * R_GlFromOptical().transpose();
  for (int k = 0; k < 3; ++k) d->cam_xpos[3 * cam + k] = out.X_WC.p[k];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) d->cam_xmat[9 * cam + 3 * r + c] = R_WG(r, c);
  m->cam_fovy[cam] = RadToDeg(out.K.VerticalFov());

  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FIXED;
  camera.fixedcamid = cam;
  mjv_updateScene(m, d, &I.option, nullptr, &camera, mjCAT_ALL, &I.scene);
  DropGoneGeoms(I.scene);
  const mjrRect viewport{0, 0, out.K.width, out.K.height};
  mjr_render(viewport, &I.scene, &I.context);

  const size_t row = static_cast<size_t>(out.K.width) * 3;
  const size_t bytes = row * static_cast<size_t>(out.K.height);
  I.flipped.resize(bytes);
  mjr_readPixels(I.flipped.data(), nullptr, viewport, &I.context);
  out.image.width = out.K.width;
  out.image.height = out.K.height;
  out.image.rgb.resize(bytes);
  if (world_.CameraBlackout(uav)) {  // a camera fault: the frame comes, black
    std::fill(out.image.rgb.begin(), out.image.rgb.end(), std::uint8_t{0});
    return;
  }
  // OpenGL returns rows bottom-up.
  for (int y = 0; y < out.K.height; ++y)
    std::memcpy(out.image.rgb.data() + static_cast<size_t>(y) * row,
                I.flipped.data() + static_cast<size_t>(out.K.height - 1 - y) * row, row);
  if (I.effects->active()) {
    // The camera's angular velocity from its pose at its previous frame.
    auto& [t_prev, R_prev] = I.last_pose.try_emplace(uav + "/" + ToString(kind), -1.0, out.X_WC.R).first->second;
    Vec3 w_C = Vec3::Zero();
    if (t_prev >= 0 && out.t_capture > t_prev) {
      const Eigen::AngleAxisd aa(R_prev.transpose() * out.X_WC.R);
      w_C = aa.axis() * aa.angle() / (out.t_capture - t_prev);
    }
    t_prev = out.t_capture;
    R_prev = out.X_WC.R;
    I.effects->Apply(out.image, out.K, out.X_WC, w_C);
  }
}

}  // namespace interceptor::sim
