// Where along the fitted eight the target is, and how fast it goes round: its arc length s on
// the path, tracked through the gaps between sightings. A grabber that waits at a stand-off point
// faces away from most of the lap and sees the ball only as it comes by.
//
//   update  a measured target position (W) at time t; it is placed on the path near where the
//           track predicts (not at the path's nearest point overall: at the eight's crossing both
//           legs are equally near, and the nearest is the wrong leg half the time)
//   model   s = a + b t, fitted by least squares to the fixes of the last `window` seconds (a
//           pass seen for a fraction of a second says little about the speed; passes seconds
//           apart say it to centimetres a second), with a prior on |b| from the target's speed
//           estimate while the fixes span too short a time
//   output  the arc length at any later time, and the signed rate (+: with increasing s)
#pragma once

#include <deque>
#include <vector>

#include "core/figure_eight.h"

namespace interceptor {

struct PathPhaseParams {
  double window = 20.0;  // [s] fixes this recent make the fit
  size_t max_fixes = 300;
  double fix_sigma = 0.7;  // [m] of arc, one fix
  // [m/s] of the speed estimate that starts a track: a third of a second of fixes from 25 m
  // (1 m of range error each) said 4.6 m/s of a 7 m/s target.
  double rate_prior_sigma = 0.5;
  double search = 8.0;          // [m] of arc searched around the prediction ...
  double search_growth = 0.1;   // ... widened by this fraction of the arc flown since the last fix
  double gate = 3.0;            // [m] a measurement farther than this from the path there is not on it
  double restart_after = 30.0;  // [s] unseen this long, the track starts afresh
  double sample = 0.25;         // [m] step of the search along the path
};

// The way the target goes round the path, from its positions in the order they were measured:
// +1 with increasing arc length, -1 against it, 0 when they do not tell. (A track started from a
// glimpse of a passing ball took its way from a filter that had not yet seen it move, and went
// round the wrong way: the grabber waited facing away from the oncoming ball.)
int PathDirection(const FigureEightPath& path, const std::vector<Vec3>& track_W);

class PathPhaseTracker {
 public:
  static constexpr size_t kMinFixes = 3;
  explicit PathPhaseTracker(const PathPhaseParams& p = {}) : p_(p) {}
  void Reset() { fixes_.clear(), disagreements_ = 0; }
  // The way round, when known (+1, -1; 0: not known): the rate then always has its sign. Kept
  // through Reset.
  void set_direction(int direction) { direction_ = direction > 0 ? 1 : direction < 0 ? -1 : 0; }
  int direction() const { return direction_; }
  // Returns false when the measurement is not on the path (it is then ignored). `v_hint_W` and
  // `speed_hint` are the target's velocity and speed as otherwise estimated (a filter's): they
  // start the rate of a new track.
  bool Update(const FigureEightPath& path, const Vec3& p_W, const Vec3& v_hint_W, double speed_hint, double t);
  // A few fixes, the latest within `restart_after`.
  bool valid(double t) const { return fixes_.size() >= kMinFixes && t - fixes_.back().t < p_.restart_after; }
  // Arc length at time t, in [0, length).
  double ArcAt(const FigureEightPath& path, double t) const;
  double rate() const { return b_; }  // [m/s] signed
  double last_update() const { return fixes_.empty() ? -1e18 : fixes_.back().t; }

 private:
  struct Fix {
    double t, s;  // s unwrapped, consistent with the fixes before it
  };
  void Refit(double speed_hint);
  double Predict(double t) const { return a_ + b_ * (t - t0_); }

  PathPhaseParams p_;
  std::deque<Fix> fixes_;
  double a_ = 0, b_ = 0, t0_ = 0;  // s = a + b (t - t0)
  int hint_sign_ = 0;
  int direction_ = 0;
  int disagreements_ = 0;  // fixes in a row not where the track expects them
};

}  // namespace interceptor
