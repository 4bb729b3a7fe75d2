// What one agent knows about the targets: the ball's EKF and the path fitted to its estimates
// (Algorithm 3), and the registry of balloons (position, popped, tries). Fed by the perception at
// camera rate; read by the tasks.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/detections.h"
#include "estimation/path_fit.h"
#include "estimation/path_phase.h"
#include "estimation/target_ekf.h"

namespace interceptor {

struct BalloonRecord {
  // Stable while the record lives, unlike its index: records that converge onto one balloon are
  // merged and the later one erased, its id (and those it had taken in) kept in merged_ids.
  int id = -1;
  std::vector<int> merged_ids;
  Vec3 p_W = Vec3::Zero();           // estimated centre
  Vec3 registered_W = Vec3::Zero();  // where the UAV was when it first saw it
  int sightings = 0;
  double weight = 0;           // sum of the sightings' inverse variances (1 / range^2)
  double nearest_range = 1e9;  // [m] the closest it was seen from
  int attempts = 0;
  bool popped = false;       // gone: burst by this vehicle, by a teammate, or found gone
  bool popped_here = false;  // burst by this vehicle's own servo (what it tells the team)
  bool abandoned = false;
};

// Distinct balloons by position: confirmations of the same balloon (by two vehicles, or twice)
// count once. Balloons stand metres apart; estimates of one agree to well under that.
class BalloonTally {
 public:
  static constexpr double kSameBalloon = 3.0;  // [m] balloons are drawn at least 4 m apart
  void Add(const Vec3& p_W) {
    for (const Vec3& q : points_)
      if ((q - p_W).norm() < kSameBalloon) return;
    points_.push_back(p_W);
  }
  int count() const { return static_cast<int>(points_.size()); }

 private:
  std::vector<Vec3> points_;
};

// A teammate's pop under way: the balloon it flies at, and since when (its task's start). A
// record within BalloonTally::kSameBalloon of it is that teammate's to pop: two vehicles on one
// balloon keep each other from its approach point until both time out and give it up
// (tests/mission/pop_task_test.cc, PopTask.LeavesAnEarlierTeammatesBalloon).
struct PopClaim {
  std::string uav;
  Vec3 p_W = Vec3::Zero();
  double since = 0;  // [s]
};

// The target drone, or any aircraft that is not one of ours, from the cameras' UAV detections:
// its last position and a velocity from low-passed differences. A detection near a position a
// teammate shares is that teammate.
class IntruderTrack {
 public:
  static constexpr double kTeammateRadius = 2.5;  // [m]
  static constexpr double kMaxRange = 40.0;       // [m] farther detections are too uncertain
  void Absorb(const Detections& d, const std::vector<Vec3>& teammates_W);
  bool Fresh(double t, double max_age) const { return valid_ && t - stamp_ < max_age; }
  const Vec3& position() const { return p_W_; }
  const Vec3& velocity() const { return v_W_; }

 private:
  Vec3 p_W_ = Vec3::Zero(), v_W_ = Vec3::Zero();
  double stamp_ = 0;  // [s] of the latest detection, while valid_
  bool valid_ = false;
};

// The ball filter's state at one time, with the speed round the path estimated then.
struct BallFix {
  TargetEkf::State x = TargetEkf::State::Zero();
  double t = 0;      // [s] the time the state is at
  double speed = 0;  // [m/s] Knowledge::ball_speed_estimate
};

struct Knowledge {
  IntruderTrack intruder;
  TargetEkf ball_ekf;
  double ball_ekf_t = 0;          // [s] the time the EKF's state is at (while it is initialised)
  long ball_out_of_sequence = 0;  // ball measurements older than the EKF's state, not fused
  // The filter at the latest fused measurement with the ball clear of this vehicle: the ball on
  // its tether, not in or against this vehicle's basket (where it no longer goes with the drone).
  std::optional<BallFix> ball_clear;
  std::optional<double> last_ball_seen;     // [s] the latest fused ball measurement
  std::optional<double> ball_low_since;     // [s] since when every ball measurement lies near the ground
  int ball_hits = 0;                        // consecutive frames with the ball
  int ball_rejected_in_row = 0;             // ball measurements in a row that the EKF gated out
  std::vector<Vec3> ball_track_W;           // EKF estimates for the fit, 10 Hz
  std::optional<double> last_track_sample;  // [s]
  std::optional<FigureEightPath> path;      // the fitted path of the ball (where it can be caught)
  // A teammate's good fit of the ball's path, as it shares it: where a vehicle that has none of
  // its own keeps out of the ball's way (a standby grabber that had lost the ball waited on its
  // path and a rotor knocked the ball off, seed 1090 of the randomized campaign).
  std::optional<FigureEightPath> team_path;
  PathPhaseTracker ball_phase;  // where along `path` the ball is, and its speed round it
  PathFit fit;
  std::optional<double> last_fit;  // [s]
  size_t fitted_points = 0;        // ball_track_W size at the last fit
  std::vector<BalloonRecord> balloons;
  std::vector<PopClaim> pop_claims;  // the teammates' pops under way
  int next_balloon_id = 0;
  int popped = 0;
  double ball_speed_estimate = 0;  // [m/s]
};

// Updates the ball EKF and the balloon registry from one camera's detections.
// `counts_hits`: this camera's frames count toward the consecutive-detection counter (the
// camera that searches); the others only feed the estimates. `balloon_z` bounds where a balloon
// can be (its centre's height range), so that a false detection along a ray cannot register one
// under the ground.
struct BalloonPrior {
  double z_min = 1.0, z_max = 4.0;  // [m]
};
void AbsorbDetections(Knowledge& k, const Detections& d, const Vec3& p_uav_W, bool counts_hits,
                      const BalloonPrior& prior = {});
// A teammate confirmed a pop at p_W: this vehicle's own record of that balloon (the nearest
// within the radius records merge at) is popped too, so that it does not fly there, find it gone
// and claim the pop again from its own, farther estimate (counted twice by the team's tally, the
// mission ended with a balloon standing). Returns whether a record was marked.
bool MarkPoppedByTeam(Knowledge& k, const Vec3& p_W);
// The teammate's claim on the balloon at p_W, or null.
const PopClaim* ClaimOn(const Knowledge& k, const Vec3& p_W);
// The teammate `uav` now flies at the balloon at p_W (nullopt: at none), since t.
void SetClaim(Knowledge& k, const std::string& uav, const std::optional<Vec3>& p_W, double t);
// The index of the record of balloon `id` now: the record itself, or the one it was merged into;
// -1 when there is none.
int BalloonIndex(const Knowledge& k, int id);
// Where the ball is expected at time t, from the EKF's last state: by the EKF's own motion model
// up to `model_horizon` seconds on (its turn rate does not hold for longer), then along the
// fitted path at the estimated speed when the fit is good. False when neither can say. After the
// grab it tells where the drone flies on, the tether above the ball: the drone is seen only
// while a camera looks at it.
bool PredictBall(const Knowledge& k, double t, Vec3& p_W, Vec3& v_W, double model_horizon = 5.0);
// Where the ball's drone flies at time t, the tether above the point this returns: PredictBall
// from `ball_clear`, the ball's last state on its tether. After this vehicle's grab the filter
// has followed the ball into the basket; a ball knocked off its tether and caught after (seed
// 80162) stood still in the filter while the drone flew on, and the drone predicted over the
// basket pushed the grabber to the ground for 40 s. False when no state was clear.
bool PredictDrone(const Knowledge& k, double t, Vec3& p_W, Vec3& v_W, double model_horizon = 5.0);
// The way the ball goes round the fitted path at arc length s: +1 with increasing arc length, -1
// against it. The way round from the fit when known, else the filter's velocity there.
double BallDirectionOnPath(const Knowledge& k, double s);
// Refits the path every few seconds once there are enough estimates. Returns true on a new good fit.
bool MaybeFitPath(Knowledge& k, double t);
// Takes a fit of the ball's path: the path when the fit is good, the way the ball goes round it
// (from the track it was fitted to, in time order), and a fresh phase track on it.
void AdoptPathFit(Knowledge& k, const PathFit& fit, const std::vector<Vec3>& track_W);

}  // namespace interceptor
