#include "perception/pipeline.h"

#include <chrono>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "perception/default_models.h"

namespace interceptor::perception {

namespace {
double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

CameraPipeline::CameraPipeline(const PipelineOptions& options, const ColorModel& ball_model,
                               const ColorModel& balloon_model, std::unique_ptr<UavDetector> uav_detector)
    : o_(options),
      uav_detector_(std::move(uav_detector)),
      uav_tracker_(options.uav_tracker),
      ball_(options.ball_options, ball_model),
      balloons_(options.balloon_options, balloon_model),
      pad_(options.landing_pad_options) {}

Detections CameraPipeline::Process(const cv::Mat& bgr, const FrameInfo& f) {
  using Clock = std::chrono::steady_clock;
  Detections out;
  out.uav = f.uav;
  out.camera = f.camera;
  out.t_capture = f.t_capture;
  out.K = f.K;
  out.X_WC = f.X_WC;
  const double dt = last_t_ ? std::max(0.0, f.t_capture - *last_t_) : 0.0;
  last_t_ = f.t_capture;
  // The camera's own rotation moves everything in the image: take it out of the predictions.
  if (last_R_WC_) {
    Mat3 K, K_last;
    K << f.K.fx, 0, f.K.cx, 0, f.K.fy, f.K.cy, 0, 0, 1;
    K_last << last_K_.fx, 0, last_K_.cx, 0, last_K_.fy, last_K_.cy, 0, 0, 1;
    const Mat3 Kinv = K_last.inverse();
    const Mat3 R_C1C0 = f.X_WC.R.transpose() * *last_R_WC_;
    const Mat3 H = K * R_C1C0 * Kinv;
    uav_tracker_.Warp(H);
    ball_.CompensateCamera(H);
  }
  last_R_WC_ = f.X_WC.R;
  last_K_ = f.K;
  times_ = {};

  uav_tracks_.clear();
  if (o_.uavs && uav_detector_) {
    const auto t0 = Clock::now();
    uav_boxes_.clear();
    for (const BoxDetection& d : uav_detector_->Detect(bgr)) uav_boxes_.push_back(d.AsMeasurement());
    uav_tracker_.Update(uav_boxes_, dt);
    for (const BoxTrack& t : uav_tracker_.tracks()) {
      if (!t.confirmed || t.misses > 1) continue;
      const Vec2 c = t.center(), s = t.size();
      uav_tracks_.push_back({t.id, cv::Rect2d(c.x() - s.x() / 2, c.y() - s.y() / 2, s.x(), s.y()), t.velocity()});
      if (!t.updated) continue;
      Detection d;
      d.cls = DetectionClass::kUav;
      d.track_id = t.id;
      d.center_px = c;
      d.box_px = s;
      d.los_C = PixelRay(f.K, c);
      d.confidence = t.score;
      out.items.push_back(d);
    }
    times_.uav = MsSince(t0);
  }
  if (o_.ball) {
    const auto t0 = Clock::now();
    times_.ball_phase = ball_.phase();
    // Grey is needed for the flow check of the search phase only.
    if (ball_.phase() == BallPhase::kSearch)
      cv::cvtColor(bgr, gray_, cv::COLOR_BGR2GRAY);
    else
      gray_.release();
    if (auto d = ball_.Update(bgr, gray_, uav_tracks_, f.K, dt)) {
      // The ball's shaded side can pass for a dark blob: no UAV where the ball is.
      std::erase_if(out.items, [&](const Detection& u) {
        const bool on_ball = u.cls == DetectionClass::kUav &&
                             (u.center_px - d->center_px).norm() < 2 * d->radius_px + 2 &&
                             u.box_px.maxCoeff() < 4 * d->radius_px + 4;
        if (on_ball) uav_tracker_.Drop(u.track_id);
        return on_ball;
      });
      out.items.push_back(*d);
    }
    times_.ball = MsSince(t0);
  }
  if (o_.balloons) {
    const auto t0 = Clock::now();
    for (const Detection& d : balloons_.Update(bgr, f.K, dt)) out.items.push_back(d);
    times_.balloon = MsSince(t0);
  }
  if (o_.landing_pad) {
    const auto t0 = Clock::now();
    Detection d;
    if (pad_.Detect(bgr, f.K, f.X_WC, d)) out.items.push_back(d);
    times_.landing_pad = MsSince(t0);
  }
  return out;
}

namespace {
void RequireModel(const char* text, const char* what) {
  if (std::string(text).empty())
    throw InputError(
        std::string("no built-in ") + what +
        " colour model: train one with `interceptor perception train-color` into config/models/ and rebuild");
}
}  // namespace

const ColorModel& DefaultBallColorModel() {
  RequireModel(kDefaultBallColorModel, "ball");
  static const ColorModel m = ColorModel::LoadFromString(kDefaultBallColorModel, "config/models/ball_color.yml");
  return m;
}

const ColorModel& DefaultBalloonColorModel() {
  RequireModel(kDefaultBalloonColorModel, "balloon");
  static const ColorModel m = ColorModel::LoadFromString(kDefaultBalloonColorModel, "config/models/balloon_color.yml");
  return m;
}

}  // namespace interceptor::perception
