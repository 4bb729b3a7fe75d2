// What a camera's perception reports, from the vision pipeline or the simulator's oracle alike.
#pragma once

#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/frames.h"

namespace interceptor {

enum class DetectionClass { kUav, kBall, kBalloon, kLandingPad };
const char* ToString(DetectionClass c);

// Which phase of the paper's ball pipeline produced a ball detection (Section 4.1).
enum class BallPhase { kNone, kSearch, kTrack, kGrab };

struct Detection {
  DetectionClass cls = DetectionClass::kBall;
  int track_id = -1;              // stable id from the tracker, -1 if untracked
  Vec2 center_px = Vec2::Zero();  // [px] in I
  Vec2 box_px = Vec2::Zero();     // [px] bounding-box width and height
  double radius_px = 0;           // [px] for round targets
  double range = -1;              // [m] along the LOS; negative when unknown
  Vec3 los_C = Vec3::UnitZ();     // unit line of sight in C
  double confidence = 0;          // [0, 1]
  BallPhase phase = BallPhase::kNone;
  // Position in C [m] when the range is known (range * los_C).
  Vec3 p_C() const { return range > 0 ? Vec3(range * los_C) : Vec3(Vec3::Constant(std::nan(""))); }
};

struct Detections {
  std::string uav;       // whose camera
  std::string camera;    // "hand", "gimbal", "down"
  double t_capture = 0;  // [s] simulated time the frame was exposed
  CameraIntrinsics K;
  Pose X_WC;  // camera pose at capture
  std::vector<Detection> items;
};

}  // namespace interceptor
