// Multi-target tracking of boxes in the image, as SORT does (Bewley et al. 2016) with the paper's
// choices (Section 4.1): a constant-velocity Kalman filter per track on [cx, cy, w, h] (pixels),
// association of predictions to detections by the Hungarian algorithm on the Euclidean distance
// between centres, with a gate; a track is born (confirmed) after M hits within its last N frames,
// dies after K consecutive misses, and keeps its id for life.
//
// Inputs per frame: the detector's boxes and the time since the previous frame. Output: the
// tracks, confirmed or tentative, with their filtered boxes. Rate: the camera's.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/frames.h"

namespace interceptor::perception {

struct BoxMeasurement {
  Vec2 center_px = Vec2::Zero();
  Vec2 size_px = Vec2::Zero();  // width, height
  double score = 1;
};

struct TrackerOptions {
  int min_hits = 3;               // M: hits ...
  int window = 5;                 // N: ... within the last N frames to be confirmed
  int max_misses = 5;             // K: consecutive misses before a track dies
  double gate_px = 25;            // [px] the association gate, at least this ...
  double gate_size_factor = 1.0;  // ... or this many times the track's larger side
  double accel_sigma = 400;       // [px/s^2] process noise of the centre
  double size_rate_sigma = 100;   // [px/s^2] process noise of the size
  double meas_sigma = 2;          // [px] measurement noise of centre and size
};

struct BoxTrack {
  int id = -1;
  bool confirmed = false;
  bool updated = false;       // a detection was assigned in the latest frame
  int misses = 0;             // consecutive
  int hits = 0;               // in all
  std::uint32_t history = 0;  // bit i: a hit i frames ago
  double score = 0;
  Eigen::Matrix<double, 8, 1> x;  // [cx, cy, w, h, vcx, vcy, vw, vh]
  Eigen::Matrix<double, 8, 8> P;

  Vec2 center() const { return x.head<2>(); }
  Vec2 size() const { return x.segment<2>(2); }
  Vec2 velocity() const { return x.segment<2>(4); }
};

class BoxTracker {
 public:
  explicit BoxTracker(const TrackerOptions& options = {});

  // Predicts every track by dt [s], associates `detections`, updates, births and deaths.
  // Returns the tracks after the update (tentative ones included; see BoxTrack::confirmed).
  const std::vector<BoxTrack>& Update(const std::vector<BoxMeasurement>& detections, double dt);
  // Predicts only (a frame in which the detector did not run).
  void Predict(double dt);
  // Moves every track by the image motion of the camera's own rotation since the last frame:
  // u' ~ H u with H = K R_C1C0 K^-1 (the homography at infinity), so that only the targets' own
  // motion is left for the filter to predict.
  void Warp(const Mat3& H);
  // Removes one track (the ball pipeline drops the UAVs that are not its target).
  void Drop(int id);
  void Clear() { tracks_.clear(); }

  const std::vector<BoxTrack>& tracks() const { return tracks_; }
  const BoxTrack* Find(int id) const;
  int next_id() const { return next_id_; }

 private:
  TrackerOptions o_;
  std::vector<BoxTrack> tracks_;
  int next_id_ = 1;
  // Scratch, reused between frames.
  std::vector<double> cost_;
  std::vector<char> taken_;
};

}  // namespace interceptor::perception
