// The ball pipeline of the paper's Section 4.1 (Ball detection), for one camera.
//
//  Search: for each tracked UAV, the colour likelihood (ColorModel) is thresholded in a vertical
//    region under its box, about the tether long. Each contour gets the paper's score
//        circularity C = 4 pi A / P^2,
//        score = C   when the contour's distance from the UAV matches the tether for the
//                    contour's size (L_px = tether * r_px / r_ball, within a tolerance),
//              = -1  otherwise,
//    and contours that do not move with the UAV are rejected as static distractors by sparse
//    Lucas-Kanade flow over successive frames. The best score wins.
//  Track: a wedge-shaped region below the target UAV, placed and sized from the last range; a
//    Kalman filter for the ball and the target UAV's track in the image (the others are ignored).
//  Grab: once the target UAV leaves the frame, a square region around the predicted ball.
//
// Output: the pixel centre, radius and range (perspective, from the known diameter), the unit
// line of sight in C, a confidence and the phase. Rate: the camera's.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera_model.h"
#include "core/detections.h"
#include "perception/box_tracker.h"
#include "perception/color_model.h"

namespace interceptor::perception {

struct BallDetectorOptions {
  double ball_diameter = 0.10;    // [m]
  double tether = 1.45;           // [m]
  double uav_span = 0.5;          // [m] the target drone's span, to size the search region
  double min_score = 0.45;        // a contour needs this score in the search phase
  double tether_ratio_lo = 0.45;  // accepted distance / expected tether length in pixels
  double tether_ratio_hi = 1.35;
  double min_circularity_track = 0.3;
  double wedge_half_angle = 0.7;   // [rad]
  int lost_after = 6;              // frames without the ball: back to search
  double grab_min_radius_px = 10;  // the grab phase starts only for a ball this large, unless its
                                   // UAV left the frame at an edge
  int min_pixels = 3;
  double static_flow_px = 0.6;  // [px] flow convergence tolerance (x3) of the motion hypotheses
  double moving_uav_px = 2.0;   // [px] the UAV must move this much against the background for the test
};

// A UAV as the ball pipeline sees it: a tracked box.
struct UavBox {
  int id = -1;
  cv::Rect2d box;
  Vec2 velocity_px = Vec2::Zero();  // [px/s] from its track
};

// Where the last frame's regions were (for tests and the overlay).
struct BallRegions {
  std::vector<cv::Rect> search;
  std::vector<cv::Point> wedge;  // polygon
  cv::Rect grab;
};

class BallDetector {
 public:
  BallDetector(const BallDetectorOptions& options, const ColorModel& model);

  // One frame: `bgr` and its grey copy, the confirmed UAV tracks, the camera, dt since the last frame.
  std::optional<Detection> Update(const cv::Mat& bgr, const cv::Mat& gray, const std::vector<UavBox>& uavs,
                                  const CameraIntrinsics& K, double dt);

  // The camera's rotation since the last frame, as BoxTracker::Warp takes it.
  void CompensateCamera(const Mat3& H) { ball_kf_.Warp(H); }

  BallPhase phase() const { return phase_; }
  int target_uav() const { return target_uav_; }
  const BallRegions& regions() const { return regions_; }
  void Reset();

  struct Blob {
    Vec2 center_px;
    double radius_px = 0;
    double circularity = 0;
    int pixels = 0;
    cv::Rect box;
  };
  // The blobs of a binary mask (in image coordinates, offset by `origin`). Exposed for tests.
  static std::vector<Blob> Blobs(const cv::Mat& mask, const cv::Point& origin, int min_pixels);
  // The paper's score for a blob below a UAV box.
  double Score(const Blob& b, const cv::Rect2d& uav) const;
  // The blob's distance from the UAV over the tether's length at the blob's scale.
  double TetherRatio(const Blob& b, const cv::Rect2d& uav) const;

 private:
  std::optional<Detection> Search(const cv::Mat& bgr, const cv::Mat& gray, const std::vector<UavBox>& uavs, double dt);
  std::optional<Detection> TrackOrGrab(const cv::Mat& bgr, const std::vector<UavBox>& uavs, double dt);
  const UavBox* TargetUav(const std::vector<UavBox>& uavs, const Vec2& pred, double r_pred);
  bool UavLeftAtEdge(const cv::Mat& bgr) const;
  cv::Rect WedgeRoi(const cv::Mat& bgr, const UavBox& target, const Vec2& pred, double r_pred);
  cv::Rect GrabRoi(const cv::Mat& bgr, const Vec2& pred, double half);
  const Blob* Nearest(const std::vector<Blob>& blobs, const Vec2& pred, double r_pred, double gate) const;
  void ReassignUav(const Blob& ball, const UavBox* target, const std::vector<UavBox>& uavs);
  bool MovesWithUav(const Blob& b, const UavBox& uav, const cv::Rect& region, const cv::Mat& gray, double dt);
  Detection Make(const Blob& b, BallPhase phase, double confidence) const;

  BallDetectorOptions o_;
  const ColorModel& model_;
  CameraIntrinsics K_;
  BallPhase phase_ = BallPhase::kSearch;
  int target_uav_ = -1;
  cv::Rect2d last_uav_box_;
  BoxTracker ball_kf_;
  int misses_ = 0;
  double last_range_ = -1;
  cv::Mat prev_gray_;
  BallRegions regions_;
  cv::Mat mask_, wedge_mask_;
};

}  // namespace interceptor::perception
