#include "estimation/path_phase.h"

#include <cmath>

namespace interceptor {

namespace {

constexpr int kDisagreementsToRestart = 3;
constexpr double kHintMinSpeed = 0.5;      // [m/s] a slower velocity estimate does not tell the way
constexpr double kDirectionMaxStep = 5.0;  // [m] of arc between successive positions, at most, to count
constexpr double kDirectionMargin = 2.0;   // so many more steps one way than the other tell the way

}  // namespace

bool PathPhaseTracker::Update(const FigureEightPath& path, const Vec3& p_W, const Vec3& v_hint_W, double speed_hint,
                              double t) {
  const double lap = path.length();
  if (!(lap > 0) || !p_W.allFinite() || !std::isfinite(t)) return false;
  if (!fixes_.empty() && (t - fixes_.back().t > p_.restart_after || t < fixes_.back().t)) fixes_.clear();
  double s_any = 0;
  if (path.DistanceTo(p_W, &s_any) > p_.gate) return false;
  double s_fix = s_any;
  if (!fixes_.empty()) {
    // Near the prediction: the nearest point within the search, unwrapped like the fixes before.
    const double pred = fixes_.size() >= kMinFixes ? Predict(t) : fixes_.back().s;
    const double flown = std::abs(b_) * (t - fixes_.back().t);
    const double half = p_.search + p_.search_growth * flown;
    double best = 1e18, s_best = pred;
    for (double ds = -half; ds <= half; ds += p_.sample) {
      const double d = (path.Position(pred + ds) - p_W).norm();
      if (d < best) best = d, s_best = pred + ds;
    }
    if (best > p_.gate) {
      // Not where the track expects it: an odd fix (ignored), or, several in a row, a wrong
      // track (started again from here).
      if (++disagreements_ < kDisagreementsToRestart) return false;
      fixes_.clear();
    } else {
      s_fix = s_best;
    }
  }
  disagreements_ = 0;
  fixes_.push_back({t, s_fix});
  while (fixes_.size() > p_.max_fixes || (fixes_.size() > kMinFixes && t - fixes_.front().t > p_.window))
    fixes_.pop_front();
  // The sign of the prior: the way the velocity estimate points along the path here.
  const double along = path.Tangent(s_fix).dot(v_hint_W);
  hint_sign_ = std::abs(along) > kHintMinSpeed ? (along > 0 ? 1 : -1) : 0;
  Refit(speed_hint);
  return true;
}

int PathDirection(const FigureEightPath& path, const std::vector<Vec3>& track_W) {
  const double lap = path.length();
  if (!(lap > 0)) return 0;
  int with = 0, against = 0;
  double s_prev = 0;
  for (size_t i = 0; i < track_W.size(); ++i) {
    double s = 0;
    path.DistanceTo(track_W[i], &s);
    if (i > 0) {
      // The step between successive positions, the short way round; a jump to the other leg
      // at the crossing is no step.
      double ds = std::fmod(s - s_prev, lap);
      if (ds > lap / 2) ds -= lap;
      if (ds < -lap / 2) ds += lap;
      if (std::abs(ds) < kDirectionMaxStep && std::abs(ds) > 1e-9) ++(ds > 0 ? with : against);
    }
    s_prev = s;
  }
  // Most steps one way, by a clear margin.
  if (with > kDirectionMargin * against) return 1;
  if (against > kDirectionMargin * with) return -1;
  return 0;
}

void PathPhaseTracker::Refit(double speed_hint) {
  const size_t n = fixes_.size();
  t0_ = fixes_.back().t;
  double mt = 0, ms = 0;
  for (const Fix& f : fixes_) mt += f.t - t0_, ms += f.s;
  mt /= static_cast<double>(n), ms /= static_cast<double>(n);
  double stt = 0, sts = 0;
  for (const Fix& f : fixes_) {
    const double dt = f.t - t0_ - mt;
    stt += dt * dt, sts += dt * (f.s - ms);
  }
  // Least squares for the slope, with the prior b ~ +-|speed_hint| (the sign the data give).
  const double info_data = stt / (p_.fix_sigma * p_.fix_sigma);
  const double info_prior = 1.0 / (p_.rate_prior_sigma * p_.rate_prior_sigma);
  const double b_data = stt > 1e-12 ? sts / stt : 0.0;
  // Its sign from the velocity estimate until the fixes span enough time to tell it themselves.
  const int sign = direction_ != 0                             ? direction_
                   : hint_sign_ != 0 && info_data < info_prior ? hint_sign_
                                                               : (b_data >= 0 ? 1 : -1);
  const double prior = sign * std::abs(speed_hint);
  b_ = (info_data * b_data + info_prior * prior) / (info_data + info_prior);
  if (direction_ != 0 && b_ * direction_ < 0) b_ = prior;  // fixes of a glimpse said the other way
  a_ = ms - b_ * mt;
}

double PathPhaseTracker::ArcAt(const FigureEightPath& path, double t) const {
  const double lap = path.length();
  double s = std::fmod(Predict(t), lap);
  if (s < 0) s += lap;
  return s;
}

}  // namespace interceptor
