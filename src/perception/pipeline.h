// One camera's whole perception: UAV detection and tracking, the ball pipeline, the balloons and
// (for the downward camera) the take-off zone's marking, producing the same Detections as the
// simulator's oracle. One instance per camera; it keeps its trackers between frames.
//
// Input per frame: the BGR image, when it was exposed, the camera's intrinsics and pose (from the
// vehicle's state estimate). Output: Detections in C and I. Stage times are measured on the wall
// clock for reporting only; nothing decides on them.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "core/detections.h"
#include "perception/balloon_detector.h"
#include "perception/ball_detector.h"
#include "perception/box_tracker.h"
#include "perception/color_model.h"
#include "perception/uav_detector.h"

namespace interceptor::perception {

struct PipelineOptions {
  bool uavs = true, ball = true, balloons = true, landing_pad = false;
  BallDetectorOptions ball_options;
  BalloonDetectorOptions balloon_options;
  LandingPadOptions landing_pad_options;
  TrackerOptions uav_tracker = [] {
    TrackerOptions t;
    t.min_hits = 2;
    t.window = 3;
    t.max_misses = 8;
    t.gate_px = 40;
    t.gate_size_factor = 1.5;
    return t;
  }();
};

struct StageTimes {  // [ms] of the latest frame; negative when the stage did not run
  double uav = -1, ball = -1, balloon = -1, landing_pad = -1;
  BallPhase ball_phase = BallPhase::kNone;  // the ball pipeline's phase when the frame came in
};

struct FrameInfo {
  std::string uav, camera;
  double t_capture = 0;  // [s]
  CameraIntrinsics K;
  Pose X_WC;
};

class CameraPipeline {
 public:
  // The colour models must outlive the pipeline. `uav_detector` may be null (no UAV stage).
  CameraPipeline(const PipelineOptions& options, const ColorModel& ball_model, const ColorModel& balloon_model,
                 std::unique_ptr<UavDetector> uav_detector);

  Detections Process(const cv::Mat& bgr, const FrameInfo& frame);

  const StageTimes& times() const { return times_; }
  const BallDetector& ball() const { return ball_; }
  const BoxTracker& uav_tracker() const { return uav_tracker_; }

 private:
  PipelineOptions o_;
  std::unique_ptr<UavDetector> uav_detector_;
  BoxTracker uav_tracker_;
  BallDetector ball_;
  BalloonDetector balloons_;
  LandingPadDetector pad_;
  std::optional<double> last_t_;
  std::optional<Mat3> last_R_WC_;
  CameraIntrinsics last_K_;  // the previous frame's (the resolution may change between frames)
  StageTimes times_;
  cv::Mat gray_;
  std::vector<BoxMeasurement> uav_boxes_;
  std::vector<UavBox> uav_tracks_;
};

// The colour models trained on the simulator's frames and shipped in config/models/, compiled in.
const ColorModel& DefaultBallColorModel();
const ColorModel& DefaultBalloonColorModel();

}  // namespace interceptor::perception
