#include "perception/box_tracker.h"

#include <algorithm>
#include <bit>

#include <Eigen/Dense>

#include "perception/assignment.h"

namespace interceptor::perception {

namespace {
constexpr double kInitialVelocitySigma = 200;  // [px/s]
using Mat8 = Eigen::Matrix<double, 8, 8>;
using Mat48 = Eigen::Matrix<double, 4, 8>;
}  // namespace

BoxTracker::BoxTracker(const TrackerOptions& options) : o_(options) {}

void BoxTracker::Predict(double dt) {
  if (dt <= 0) return;
  Mat8 F = Mat8::Identity();
  for (int i = 0; i < 4; ++i) F(i, i + 4) = dt;
  // Piecewise-constant acceleration noise, per axis.
  const double q_pos = o_.accel_sigma * o_.accel_sigma, q_size = o_.size_rate_sigma * o_.size_rate_sigma;
  Mat8 Q = Mat8::Zero();
  for (int i = 0; i < 4; ++i) {
    const double q = i < 2 ? q_pos : q_size;
    Q(i, i) = q * dt * dt * dt * dt / 4;
    Q(i, i + 4) = Q(i + 4, i) = q * dt * dt * dt / 2;
    Q(i + 4, i + 4) = q * dt * dt;
  }
  for (BoxTrack& t : tracks_) {
    t.x = F * t.x;
    t.x(2) = std::max(t.x(2), 1.0);
    t.x(3) = std::max(t.x(3), 1.0);
    t.P = F * t.P * F.transpose() + Q;
  }
}

const std::vector<BoxTrack>& BoxTracker::Update(const std::vector<BoxMeasurement>& dets, double dt) {
  Predict(dt);
  const int nt = static_cast<int>(tracks_.size()), nd = static_cast<int>(dets.size());
  cost_.assign(static_cast<size_t>(nt) * static_cast<size_t>(nd), kGatedCost);
  for (int i = 0; i < nt; ++i) {
    const BoxTrack& t = tracks_[static_cast<size_t>(i)];
    const double gate = std::max(o_.gate_px, o_.gate_size_factor * t.size().maxCoeff());
    for (int j = 0; j < nd; ++j) {
      const double d = (dets[static_cast<size_t>(j)].center_px - t.center()).norm();
      if (d <= gate) cost_[static_cast<size_t>(i) * static_cast<size_t>(nd) + static_cast<size_t>(j)] = d;
    }
  }
  const std::vector<int> match = SolveAssignment(cost_, nt, nd);
  taken_.assign(static_cast<size_t>(nd), 0);
  const double r = o_.meas_sigma * o_.meas_sigma;
  Mat48 H = Mat48::Zero();
  for (int i = 0; i < 4; ++i) H(i, i) = 1;
  for (int i = 0; i < nt; ++i) {
    BoxTrack& t = tracks_[static_cast<size_t>(i)];
    const int j = match[static_cast<size_t>(i)];
    t.history <<= 1;
    if (j < 0 || cost_[static_cast<size_t>(i) * static_cast<size_t>(nd) + static_cast<size_t>(j)] >= kGatedCost) {
      t.updated = false;
      ++t.misses;
      continue;
    }
    taken_[static_cast<size_t>(j)] = 1;
    const BoxMeasurement& m = dets[static_cast<size_t>(j)];
    Eigen::Vector4d z(m.center_px.x(), m.center_px.y(), m.size_px.x(), m.size_px.y());
    const Eigen::Matrix4d S = H * t.P * H.transpose() + r * Eigen::Matrix4d::Identity();
    const Eigen::Matrix<double, 8, 4> K = t.P * H.transpose() * S.inverse();
    t.x += K * (z - H * t.x);
    t.P = (Mat8::Identity() - K * H) * t.P;
    t.updated = true;
    t.misses = 0;
    ++t.hits;
    t.history |= 1u;
    t.score = m.score;
    const std::uint32_t window_mask = o_.window >= 32 ? ~0u : ((1u << o_.window) - 1);
    if (std::popcount(t.history & window_mask) >= o_.min_hits) t.confirmed = true;
  }
  // Deaths, then births from the unassigned detections.
  std::erase_if(tracks_,
                [&](const BoxTrack& t) { return t.misses > o_.max_misses || (!t.confirmed && t.misses >= o_.window); });
  for (int j = 0; j < nd; ++j) {
    if (taken_[static_cast<size_t>(j)]) continue;
    const BoxMeasurement& m = dets[static_cast<size_t>(j)];
    BoxTrack t;
    t.id = next_id_++;
    t.x << m.center_px.x(), m.center_px.y(), m.size_px.x(), m.size_px.y(), 0, 0, 0, 0;
    t.P = Mat8::Identity() * r;
    for (int i = 4; i < 8; ++i) t.P(i, i) = kInitialVelocitySigma * kInitialVelocitySigma;
    t.hits = 1;
    t.history = 1;
    t.updated = true;
    t.score = m.score;
    t.confirmed = o_.min_hits <= 1;
    tracks_.push_back(t);
  }
  return tracks_;
}

void BoxTracker::Warp(const Mat3& H) {
  for (BoxTrack& t : tracks_) {
    const Vec3 u = H * Vec3(t.x(0), t.x(1), 1);
    if (u.z() <= 1e-9) continue;
    t.x(0) = u.x() / u.z();
    t.x(1) = u.y() / u.z();
  }
}

void BoxTracker::Drop(int id) {
  std::erase_if(tracks_, [&](const BoxTrack& t) { return t.id == id; });
}

const BoxTrack* BoxTracker::Find(int id) const {
  for (const BoxTrack& t : tracks_)
    if (t.id == id) return &t;
  return nullptr;
}

}  // namespace interceptor::perception
