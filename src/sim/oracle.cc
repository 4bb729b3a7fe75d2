#include "sim/oracle.h"

#include <algorithm>
#include <cmath>

#include "sim/mjcf.h"

namespace interceptor::sim {

namespace {

constexpr double kTargetHalfSize = 0.25;  // [m] the target drone's half span
constexpr double kTargetHalfHeight = 0.06;
constexpr double kUavHalfSize = 0.6;  // [m] an interceptor's half span
constexpr double kUavHalfHeight = 0.2;

// Projects a box (centre, half extents, rotation) and returns its image bounding box.
bool ProjectBox(const CameraIntrinsics& K, const Pose& X_CW, const Vec3& c_W, const Mat3& R_WB, const Vec3& half,
                Vec2& lo, Vec2& hi) {
  lo = Vec2::Constant(1e18);
  hi = Vec2::Constant(-1e18);
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 1 : -1) * half.z());
    const auto px = ProjectToPixel(K, X_CW.apply(c_W + R_WB * corner));
    if (!px) return false;
    lo = lo.cwiseMin(*px);
    hi = hi.cwiseMax(*px);
  }
  // Clip to the image; nothing left means not in view.
  lo = lo.cwiseMax(Vec2::Zero());
  hi = hi.cwiseMin(Vec2(K.width, K.height));
  return hi.x() > lo.x() && hi.y() > lo.y();
}

bool SphereDetection(const CameraIntrinsics& K, const Pose& X_CW, const Vec3& c_W, double radius, DetectionClass cls,
                     Detection& out) {
  const Vec3 p_C = X_CW.apply(c_W);
  const auto px = ProjectToPixel(K, p_C);
  if (!px || !InImage(K, *px)) return false;
  out.cls = cls;
  out.center_px = *px;
  out.range = p_C.norm();
  out.radius_px = SphereRadiusPx(K, radius, out.range);
  out.box_px = Vec2::Constant(2 * out.radius_px);
  out.los_C = p_C.normalized();
  out.confidence = 1;
  return true;
}

}  // namespace

Detections OraclePerception::Truth(const World& world, const std::string& uav, CameraKind kind, bool occlusion) {
  const Scenario& s = world.scenario();
  const GroundTruth& gt = world.Truth();
  Detections out;
  out.uav = uav;
  out.camera = ToString(kind);
  out.t_capture = gt.t;
  out.K = world.Intrinsics(kind);
  out.X_WC = world.CameraPose(uav, kind);
  const Pose X_CW = out.X_WC.inverse();
  const auto visible = [&](const Vec3& p_W, const std::string& body) {
    return !occlusion || world.LineOfSightClear(out.X_WC.p, p_W, uav, body);
  };
  Detection d;
  // The ball (attached or free; not once it lies in a basket).
  if (!gt.ball_in_basket &&
      SphereDetection(out.K, X_CW, gt.ball.p_W, s.target.ball.diameter / 2, DetectionClass::kBall, d) &&
      visible(gt.ball.p_W, names::kBall))
    out.items.push_back(d);
  // The target drone and the other interceptors.
  Vec2 lo, hi;
  if (ProjectBox(out.K, X_CW, gt.target.p_W, gt.target.R_WB, Vec3(kTargetHalfSize, kTargetHalfSize, kTargetHalfHeight),
                 lo, hi) &&
      visible(gt.target.p_W, names::kTarget)) {
    Detection u;
    u.cls = DetectionClass::kUav;
    u.track_id = 0;  // the target
    u.center_px = (lo + hi) / 2;
    u.box_px = hi - lo;
    const Vec3 p_C = X_CW.apply(gt.target.p_W);
    u.range = p_C.norm();
    u.los_C = p_C.normalized();
    u.confidence = 1;
    out.items.push_back(u);
  }
  int other = 1;
  for (const auto& [id, body] : gt.uavs) {
    if (id == uav) continue;
    if (ProjectBox(out.K, X_CW, body.p_W, body.R_WB, Vec3(kUavHalfSize, kUavHalfSize, kUavHalfHeight), lo, hi) &&
        visible(body.p_W, names::Uav(id))) {
      Detection u;
      u.cls = DetectionClass::kUav;
      u.track_id = other;
      u.center_px = (lo + hi) / 2;
      u.box_px = hi - lo;
      const Vec3 p_C = X_CW.apply(body.p_W);
      u.range = p_C.norm();
      u.los_C = p_C.normalized();
      u.confidence = 1;
      out.items.push_back(u);
    }
    ++other;
  }
  // Balloons still standing.
  for (size_t i = 0; i < gt.balloons_W.size(); ++i) {
    if (gt.balloon_popped[i]) continue;
    Detection b;
    if (SphereDetection(out.K, X_CW, gt.balloons_W[i], s.balloons.diameter / 2, DetectionClass::kBalloon, b) &&
        visible(gt.balloons_W[i], names::Balloon(static_cast<int>(i)))) {
      b.track_id = static_cast<int>(i);
      out.items.push_back(b);
    }
  }
  // The take-off zone's marking, for the landing camera.
  if (kind == CameraKind::kDown) {
    const Pose X_WA = s.arena.X_WA();
    const Vec3 zone_W = X_WA.apply(Vec3(s.arena.takeoff_zone.center.x(), s.arena.takeoff_zone.center.y(), 0));
    Detection z;
    if (SphereDetection(out.K, X_CW, zone_W, s.arena.takeoff_zone.size.minCoeff() / 2, DetectionClass::kLandingPad, z))
      out.items.push_back(z);
  }
  return out;
}

Detections OraclePerception::Observe(const World& world, const std::string& uav, CameraKind kind) {
  Detections truth = Truth(world, uav, kind);
  if (world.CameraBlackout(uav)) truth.items.clear();  // nothing is seen in a black frame
  Detections noisy = truth;
  noisy.items.clear();
  const auto p_detect = [&](double range, double full, double max) {
    if (range <= full) return options_.p_near;
    if (range >= max) return 0.0;
    return options_.p_near * (max - range) / (max - full);
  };
  for (Detection d : truth.items) {
    double full = options_.ball_full_range, max = options_.ball_max_range;
    if (d.cls == DetectionClass::kUav) full = options_.uav_full_range, max = options_.uav_max_range;
    if (d.cls == DetectionClass::kBalloon) full = options_.balloon_full_range, max = options_.balloon_max_range;
    if (d.cls != DetectionClass::kLandingPad) {
      if (d.radius_px > 0 && d.radius_px < options_.min_radius_px) continue;
      if (!rng_.Bernoulli(p_detect(d.range, full, max))) continue;
    }
    d.center_px += Vec2(rng_.Normal(0, options_.pixel_noise), rng_.Normal(0, options_.pixel_noise));
    d.los_C = PixelRay(truth.K, d.center_px);
    d.range *= std::max(0.1, 1 + rng_.Normal(0, options_.range_noise));
    if (d.cls == DetectionClass::kBall) d.phase = BallPhase::kTrack;
    d.confidence = std::clamp(1 - d.range / max, 0.05, 1.0);
    noisy.items.push_back(d);
  }
  // False positives: a spurious ball or balloon somewhere in the image.
  for (DetectionClass cls : {DetectionClass::kBall, DetectionClass::kBalloon}) {
    if (!rng_.Bernoulli(options_.false_positive_rate)) continue;
    Detection f;
    f.cls = cls;
    f.center_px = Vec2(rng_.Uniform(0, truth.K.width), rng_.Uniform(0, truth.K.height));
    f.los_C = PixelRay(truth.K, f.center_px);
    f.range = rng_.Uniform(3, 30);
    f.radius_px = SphereRadiusPx(truth.K, cls == DetectionClass::kBall ? 0.05 : 0.3, f.range);
    f.confidence = 0.1;
    noisy.items.push_back(f);
  }
  auto& q = pipeline_[uav + "/" + truth.camera];
  q.push_back(std::move(noisy));
  if (static_cast<int>(q.size()) <= options_.latency_frames) {
    Detections empty = q.front();
    empty.items.clear();
    return empty;
  }
  Detections out = std::move(q.front());
  q.pop_front();
  return out;
}

}  // namespace interceptor::sim
