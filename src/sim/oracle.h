// Oracle perception: the same Detections the vision pipeline produces, made from ground truth.
// A target is reported when it projects into the image, is not occluded (mj_ray), and passes a
// detection draw whose probability falls with range; its pixel centre gets Gaussian noise, the
// range a relative error, and false positives appear at a configured rate. Detections come out
// `latency_frames` frames late, as a real pipeline's would. This is the fast path for campaigns.
#pragma once

#include <deque>
#include <map>
#include <string>

#include "core/detections.h"
#include "core/rng.h"
#include "sim/world.h"

namespace interceptor::sim {

struct OracleOptions {
  double ball_full_range = 15;         // [m] detection probability p_near out to here,
  double ball_max_range = 40;          // [m] ... falling linearly to zero here
  double uav_full_range = 40;          // [m]
  double uav_max_range = 80;           // [m]
  double balloon_full_range = 30;      // [m]
  double balloon_max_range = 60;       // [m]
  double p_near = 0.98;                // detection probability at short range
  double pixel_noise = 0.7;            // [px] standard deviation of the centre
  double range_noise = 0.05;           // relative standard deviation of the range
  double false_positive_rate = 0.002;  // per frame, per class
  int latency_frames = 1;
  double min_radius_px = 1.0;  // smaller than this is not seen
};

class OraclePerception {
 public:
  OraclePerception(const OracleOptions& options, std::uint64_t seed)
      : options_(options), rng_(Rng(seed).Fork("oracle")) {}

  // What `uav`'s camera of `kind` reports now (delayed by the latency).
  Detections Observe(const World& world, const std::string& uav, CameraKind kind);

  // The noiseless, undelayed truth in the same form (also used to label datasets).
  static Detections Truth(const World& world, const std::string& uav, CameraKind kind, bool check_occlusion = true);

 private:
  OracleOptions options_;
  Rng rng_;
  std::map<std::string, std::deque<Detections>> pipeline_;
};

}  // namespace interceptor::sim
