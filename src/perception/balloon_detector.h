// Balloon detection of the paper's Section 4.1 (Balloon detection), for one camera:
//  1. detection: the balloon colour (ColorModel) over the frame, its blobs as boxes;
//  2. tracking: the boxes through a BoxTracker, so that each balloon keeps a unique id;
//  3. per tracked box: colour segmentation inside it, then a circularity filter;
//  4. the circle through the two intersections of the blob's major axis with its contour (robust
//     to the pole below it and to a partial view), and
//  5. the balloon's 3D position in C from the known diameter. Off the optical axis a sphere images
//     as an ellipse stretched radially, and its major axis lies in the plane through the axis and
//     the centre; the rays through the axis's two ends are tangent to the sphere and subtend 2a,
//     so range = (D/2) / sin a (exact, where f D / 2r is not), along the ray through the blob's
//     centroid.
// Input: a BGR frame and its intrinsics. Output: one Detection a confirmed balloon track.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/camera_model.h"
#include "core/detections.h"
#include "perception/box_tracker.h"
#include "perception/color_model.h"

namespace interceptor::perception {

struct BalloonDetectorOptions {
  double diameter = 0.6;  // [m]
  double min_circularity = 0.6;
  int min_pixels = 12;       // [px] at full resolution
  int detect_step = 2;       // the detection stage looks at every step-th pixel
  double box_margin = 0.25;  // the box grows by this fraction before the per-box segmentation
  TrackerOptions tracker = [] {
    TrackerOptions t;
    t.min_hits = 2;
    t.window = 3;
    t.max_misses = 3;
    t.gate_px = 30;
    return t;
  }();
};

struct Circle {
  Vec2 center_px = Vec2::Zero();
  double radius_px = 0;
  Vec2 ends_px[2] = {Vec2::Zero(), Vec2::Zero()};  // where the major axis meets the contour
};

class BalloonDetector {
 public:
  BalloonDetector(const BalloonDetectorOptions& options, const ColorModel& model);

  std::vector<Detection> Update(const cv::Mat& bgr, const CameraIntrinsics& K, double dt);
  const BoxTracker& tracker() const { return tracker_; }

  // The intersections of a blob's major axis (second moments) with its contour; the circle's
  // centre is the blob's centroid and its radius half the distance between them. `mask` is binary; the result is in mask pixels (pixel (i, j) covers [i, i+1)).
  static bool CircleFromMajorAxis(const cv::Mat& mask, Circle& out);

 private:
  BalloonDetectorOptions o_;
  const ColorModel& model_;
  BoxTracker tracker_;
  cv::Mat mask_, box_mask_, labels_, stats_, centroids_;
};

struct LandingPadOptions {
  Vec2 size_m = {10, 10};  // [m] the marking's outline, side by side
  // The box's size on the ground, as a fraction of the marking's (a turned square's box is up to
  // 1.41 times as large): anything else white (a pole seen slantwise, a basket) is not the marking.
  double min_size_ratio = 0.7, max_size_ratio = 1.6;
};

// The take-off zone's marking seen by the downward camera: white paint on sand. Its centre's ray
// meets the ground plane (z = 0 in W) at the returned range. Output: a kLandingPad Detection.
class LandingPadDetector {
 public:
  explicit LandingPadDetector(const LandingPadOptions& options = {});
  bool Detect(const cv::Mat& bgr, const CameraIntrinsics& K, const Pose& X_WC, Detection& out);

 private:
  LandingPadOptions o_;
  BgrLut white_;
  cv::Mat mask_;
};

}  // namespace interceptor::perception
