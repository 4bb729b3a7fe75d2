#include "perception/ball_detector.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <cstdlib>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace interceptor::perception {

namespace {

constexpr int kSmallBlob = 20;        // [px] below this, circularity comes from the blob's box
constexpr double kSearchWidth = 0.9;  // search region half width, in tether lengths (the ball swings)
constexpr double kSearchDepth = 1.5;  // search region depth below the UAV, in tether lengths
constexpr double kTrackGate = 3.0;    // [radii] ... plus kTrackGatePx: association gate of the ball
constexpr double kTrackGatePx = 15;
constexpr double kGrabHalf = 4.0;    // [radii] half side of the grab region ...
constexpr double kGrabHalfMin = 30;  // [px] ... at least
constexpr int kFlowWindow = 11;      // [px] Lucas-Kanade window
constexpr int kFlowLevels = 2;
constexpr int kBackgroundPoints = 12;
constexpr double kEdgeBand = 2.0;   // [box heights] a UAV this near the top left the frame there
constexpr double kElongated = 1.5;  // second-moment ratio above which a blob is smeared
constexpr double kTieBreak = 0.05;
constexpr double kSwitchMargin = 0.25;  // tether-ratio error by which another UAV must do better

TrackerOptions BallFilterOptions() {
  TrackerOptions o;
  o.min_hits = 1;
  o.max_misses = 1 << 20;  // the pipeline decides when the ball is lost
  o.gate_px = 1e9;
  o.accel_sigma = 1500;
  o.size_rate_sigma = 200;
  o.meas_sigma = 1.0;
  return o;
}

cv::Rect Clip(const cv::Rect& r, const cv::Mat& img) { return r & cv::Rect(0, 0, img.cols, img.rows); }

Vec2 Centre(const cv::Rect2d& b) { return Vec2(b.x + b.width / 2, b.y + b.height / 2); }

}  // namespace

BallDetector::BallDetector(const BallDetectorOptions& options, const ColorModel& model)
    : o_(options), model_(model), ball_kf_(BallFilterOptions()) {}

void BallDetector::Reset() {
  phase_ = BallPhase::kSearch;
  target_uav_ = -1;
  ball_kf_.Clear();
  misses_ = 0;
}

std::vector<BallDetector::Blob> BallDetector::Blobs(const cv::Mat& mask, const cv::Point& origin, int min_pixels) {
  std::vector<Blob> out;
  if (mask.empty()) return out;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < min_pixels) continue;
    Blob b;
    b.pixels = area;
    b.box = cv::Rect(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                     stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    // Pixel (i, j) covers [i, i+1): its centre is at i + 0.5.
    b.center_px = Vec2(centroids.at<double>(i, 0) + 0.5 + origin.x, centroids.at<double>(i, 1) + 0.5 + origin.y);
    b.radius_px = std::sqrt(area / std::numbers::pi);
    // Motion blur smears the ball along one direction: the minor axis keeps its size (a disc's
    // variance along any axis is r^2 / 4).
    const double cxx = stats.at<int>(i, cv::CC_STAT_WIDTH), cyy = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    if (std::max(cxx, cyy) > kElongated * std::min(cxx, cyy) && area >= kSmallBlob) {
      const cv::Moments m = cv::moments(labels(b.box) == i, true);
      const double a = m.mu20 / m.m00, c = m.mu02 / m.m00, bb = m.mu11 / m.m00;
      const double lambda_min = 0.5 * (a + c) - std::sqrt(0.25 * (a - c) * (a - c) + bb * bb);
      if (lambda_min > 0) b.radius_px = 2 * std::sqrt(lambda_min + 1.0 / 12);
    }
    const double w = b.box.width, h = b.box.height;
    if (area < kSmallBlob) {
      // Too few pixels for a contour's perimeter: roundness from the box's aspect and fill.
      const double fill = area / (w * h) / (std::numbers::pi / 4);
      b.circularity = std::min(w, h) / std::max(w, h) * std::min(1.0, fill);
    } else {
      cv::Mat one = labels(b.box) == i;
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(one, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
      double best = 0;
      for (const auto& c : contours) {
        const double p = cv::arcLength(c, true), a = cv::contourArea(c);
        if (p > 0) best = std::max(best, 4 * std::numbers::pi * a / (p * p));
      }
      b.circularity = std::min(1.0, best);
    }
    b.box.x += origin.x;
    b.box.y += origin.y;
    out.push_back(b);
  }
  return out;
}

double BallDetector::TetherRatio(const Blob& b, const cv::Rect2d& uav) const {
  // The tether seen at the blob's own scale (pixels per metre from the known diameter).
  const double expected = o_.tether * b.radius_px / (o_.ball_diameter / 2);
  return (b.center_px - Centre(uav)).norm() / std::max(expected, 1e-6);
}

double BallDetector::Score(const Blob& b, const cv::Rect2d& uav) const {
  const Vec2 c = Centre(uav);
  const double ratio = TetherRatio(b, uav);
  if (b.center_px.y() < c.y() || ratio < o_.tether_ratio_lo || ratio > o_.tether_ratio_hi) return -1;
  return b.circularity;
}

Detection BallDetector::Make(const Blob& b, BallPhase phase, double confidence) const {
  Detection d;
  d.cls = DetectionClass::kBall;
  d.center_px = b.center_px;
  d.radius_px = b.radius_px;
  d.box_px = Vec2::Constant(2 * b.radius_px);
  d.range = RangeFromSphereRadius(K_, o_.ball_diameter / 2, b.radius_px);
  d.los_C = PixelRay(K_, b.center_px);
  d.confidence = std::clamp(confidence, 0.0, 1.0);
  d.phase = phase;
  return d;
}

bool BallDetector::MovesWithUav(const Blob& b, const UavBox& uav, const cv::Rect& region, const cv::Mat& gray,
                                double dt) {
  if (prev_gray_.empty() || prev_gray_.size() != gray.size() || dt <= 0) return true;
  // The UAV's motion from its track; the flow runs from this frame back to the previous one.
  const cv::Point2f with_uav(static_cast<float>(-uav.velocity_px.x() * dt),
                             static_cast<float>(-uav.velocity_px.y() * dt));
  // Everything happens in a window around the region, grown by the motion: the flow's pyramids
  // and the features cost what the window costs, not the frame.
  const int grow = static_cast<int>(cv::norm(with_uav)) + kFlowWindow * (1 << kFlowLevels);
  const cv::Rect win =
      Clip(cv::Rect(region.x - grow, region.y - grow, region.width + 2 * grow, region.height + 2 * grow), gray);
  const cv::Mat cur = gray(win), prv = prev_gray_(win);
  const cv::Point2f o(static_cast<float>(win.x), static_cast<float>(win.y));
  // The background's motion: features in the region away from the blob and the UAV.
  cv::Mat feature_mask(win.size(), CV_8UC1, cv::Scalar(0));
  feature_mask(region - win.tl()).setTo(255);
  cv::rectangle(feature_mask, b.box - win.tl() - cv::Point(3, 3) + cv::Size(6, 6), cv::Scalar(0), cv::FILLED);
  cv::rectangle(feature_mask, cv::Rect(uav.box) - win.tl() - cv::Point(3, 3) + cv::Size(6, 6), cv::Scalar(0),
                cv::FILLED);
  std::vector<cv::Point2f> pts, prev;
  cv::goodFeaturesToTrack(cur, pts, kBackgroundPoints, 0.01, 5, feature_mask);
  if (pts.size() < 3) return true;  // a featureless background (sky): no static distractor there
  std::vector<uchar> status;
  std::vector<float> err;
  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  cv::calcOpticalFlowPyrLK(cur, prv, pts, prev, status, err, cv::Size(kFlowWindow, kFlowWindow), kFlowLevels, term);
  std::vector<double> fx, fy;
  for (size_t i = 0; i < pts.size(); ++i)
    if (status[i]) fx.push_back(prev[i].x - pts[i].x), fy.push_back(prev[i].y - pts[i].y);
  if (fx.size() < 3) return true;
  std::nth_element(fx.begin(), fx.begin() + static_cast<long>(fx.size() / 2), fx.end());
  std::nth_element(fy.begin(), fy.begin() + static_cast<long>(fy.size() / 2), fy.end());
  const cv::Point2f bg(static_cast<float>(fx[fx.size() / 2]), static_cast<float>(fy[fy.size() / 2]));
  if (cv::norm(with_uav - bg) < o_.moving_uav_px) return true;  // no relative motion: no evidence
  // Two hypotheses for where the blob was: carried by the UAV, or fixed to the background. Each
  // seeds the flow; the one that converges near its seed with the better match wins.
  const cv::Point2f c(static_cast<float>(b.center_px.x() - 0.5) - o.x, static_cast<float>(b.center_px.y() - 0.5) - o.y);
  std::vector<cv::Point2f> q = {c, c}, seed = {c + with_uav, c + bg};
  cv::calcOpticalFlowPyrLK(cur, prv, q, seed, status, err, cv::Size(kFlowWindow, kFlowWindow), 0, term,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  const cv::Point2f seed_uav = c + with_uav, seed_bg = c + bg;
  const bool uav_ok = status[0] && cv::norm(seed[0] - seed_uav) < o_.static_flow_px * 3;
  const bool bg_ok = status[1] && cv::norm(seed[1] - seed_bg) < o_.static_flow_px * 3;
  if (bg_ok && (!uav_ok || err[1] < err[0])) return false;
  return true;
}

std::optional<Detection> BallDetector::Search(const cv::Mat& bgr, const cv::Mat& gray, const std::vector<UavBox>& uavs,
                                              double dt) {
  std::optional<Detection> best;
  double best_score = o_.min_score;
  int best_uav = -1;
  cv::Rect2d best_box;
  for (const UavBox& u : uavs) {
    const double px_per_m = u.box.width / o_.uav_span;
    const double L = o_.tether * px_per_m;
    const Vec2 c = Centre(u.box);
    const cv::Rect region = Clip(cv::Rect(static_cast<int>(c.x() - kSearchWidth * L - u.box.width / 2),
                                          static_cast<int>(c.y()), static_cast<int>(2 * kSearchWidth * L + u.box.width),
                                          static_cast<int>(kSearchDepth * L + u.box.height + 8)),
                                 bgr);
    if (region.area() <= 0) continue;
    regions_.search.push_back(region);
    model_.Classify(bgr, region, mask_);
    for (const Blob& b : Blobs(mask_, region.tl(), o_.min_pixels)) {
      // A blob under two UAVs belongs to the one whose tether length it matches best.
      const double s = Score(b, u.box) - kTieBreak * std::abs(TetherRatio(b, u.box) - 1);
      if (s <= best_score) continue;
      if (!MovesWithUav(b, u, region, gray, dt)) continue;
      best_score = s;
      best = Make(b, BallPhase::kSearch, s);
      best_uav = u.id;
      best_box = u.box;
    }
  }
  if (best) {
    phase_ = BallPhase::kTrack;
    target_uav_ = best_uav;
    last_uav_box_ = best_box;
    ball_kf_.Clear();
    ball_kf_.Update({{best->center_px, best->box_px, 1}}, 0);
    misses_ = 0;
    last_range_ = best->range;
  }
  return best;
}

std::optional<Detection> BallDetector::TrackOrGrab(const cv::Mat& bgr, const std::vector<UavBox>& uavs, double dt) {
  ball_kf_.Predict(dt);
  if (ball_kf_.tracks().empty()) {
    Reset();
    return std::nullopt;
  }
  const BoxTrack& kf = ball_kf_.tracks().front();
  const Vec2 pred = kf.center();
  const double r_pred = std::max(1.0, kf.size().maxCoeff() / 2);
  const UavBox* target = TargetUav(uavs, pred, r_pred);
  // The grab phase is for a ball near enough for its UAV to have left the frame (above it):
  // a small ball whose UAV vanished elsewhere is lost, not grabbed.
  if (!target && phase_ == BallPhase::kTrack && !UavLeftAtEdge(bgr) && r_pred < o_.grab_min_radius_px) {
    if (++misses_ > o_.lost_after) Reset();
    return std::nullopt;
  }
  phase_ = target ? BallPhase::kTrack : BallPhase::kGrab;
  wedge_mask_.release();
  const cv::Rect roi = target
                           ? WedgeRoi(bgr, *target, pred, r_pred)
                           : GrabRoi(bgr, pred, std::max(kGrabHalf * r_pred, kGrabHalfMin) + kf.velocity().norm() * dt);
  if (roi.area() <= 0) {
    if (!target) Reset();
    return std::nullopt;
  }
  model_.Classify(bgr, roi, mask_);
  if (!wedge_mask_.empty()) cv::bitwise_and(mask_, wedge_mask_, mask_);
  const std::vector<Blob> blobs = Blobs(mask_, roi.tl(), o_.min_pixels);
  const Blob* chosen = Nearest(blobs, pred, r_pred, kTrackGate * r_pred + kTrackGatePx + kf.velocity().norm() * dt);
  if (!chosen) {
    if (++misses_ > o_.lost_after) Reset();
    return std::nullopt;
  }
  misses_ = 0;
  ReassignUav(*chosen, target, uavs);
  ball_kf_.Update({{chosen->center_px, Vec2::Constant(2 * chosen->radius_px), 1}}, 0);
  Detection d = Make(*chosen, phase_, 0.5 + 0.5 * chosen->circularity);
  last_range_ = d.range;
  return d;
}

// The ball's UAV among this frame's boxes; in the grab phase a UAV above the ball at the
// tether's distance is the target again.
const UavBox* BallDetector::TargetUav(const std::vector<UavBox>& uavs, const Vec2& pred, double r_pred) {
  const UavBox* target = nullptr;
  for (const UavBox& u : uavs)
    if (u.id == target_uav_) target = &u;
  if (target || phase_ != BallPhase::kGrab) return target;
  Blob probe;
  probe.center_px = pred;
  probe.radius_px = r_pred;
  probe.circularity = 1;
  for (const UavBox& u : uavs)
    if (Score(probe, u.box) > 0) target = &u, target_uav_ = u.id;
  return target;
}

bool BallDetector::UavLeftAtEdge(const cv::Mat& bgr) const {
  return last_uav_box_.y < kEdgeBand * last_uav_box_.height + 2 || last_uav_box_.x < 2 ||
         last_uav_box_.x + last_uav_box_.width > bgr.cols - 2;
}

// The wedge: from the UAV's box down, opening by the swing angle, as long as the tether seen
// from the last range (or as the prediction needs), with the gate round the prediction; its
// mask in wedge_mask_.
cv::Rect BallDetector::WedgeRoi(const cv::Mat& bgr, const UavBox& target, const Vec2& pred, double r_pred) {
  last_uav_box_ = target.box;
  const double L = o_.tether * K_.fx / std::max(last_range_, 0.3);
  const double depth = std::max(1.5 * L, pred.y() - target.box.y + 4 * r_pred);
  const double spread = depth * std::tan(o_.wedge_half_angle);
  const cv::Point a(static_cast<int>(target.box.x), static_cast<int>(target.box.y + target.box.height / 2));
  const cv::Point b(static_cast<int>(target.box.x + target.box.width), a.y);
  const cv::Point c(static_cast<int>(b.x + spread), static_cast<int>(a.y + depth));
  const cv::Point d(static_cast<int>(a.x - spread), c.y);
  regions_.wedge = {a, b, c, d};
  const int margin = static_cast<int>(kTrackGate * r_pred + kTrackGatePx);
  const cv::Rect around(static_cast<int>(pred.x()) - margin, static_cast<int>(pred.y()) - margin, 2 * margin,
                        2 * margin);
  const cv::Rect roi = Clip(cv::boundingRect(regions_.wedge) | around, bgr);
  if (roi.area() <= 0) return roi;
  wedge_mask_ = cv::Mat::zeros(roi.size(), CV_8UC1);
  std::vector<cv::Point> local;
  for (const cv::Point& p : regions_.wedge) local.push_back(p - roi.tl());
  cv::fillConvexPoly(wedge_mask_, local, cv::Scalar(255));
  cv::rectangle(wedge_mask_, around - roi.tl(), cv::Scalar(255), cv::FILLED);
  return roi;
}

// The grab phase's square round the prediction, `half` wide each way.
cv::Rect BallDetector::GrabRoi(const cv::Mat& bgr, const Vec2& pred, double half) {
  const cv::Rect roi = Clip(cv::Rect(static_cast<int>(pred.x() - half), static_cast<int>(pred.y() - half),
                                     static_cast<int>(2 * half), static_cast<int>(2 * half)),
                            bgr);
  regions_.grab = roi;
  return roi;
}

// Nearest to the prediction within the gate, with a preference for the expected size.
const BallDetector::Blob* BallDetector::Nearest(const std::vector<Blob>& blobs, const Vec2& pred, double r_pred,
                                                double gate) const {
  const Blob* chosen = nullptr;
  double chosen_cost = 1e18;
  for (const Blob& b : blobs) {
    if (b.circularity < o_.min_circularity_track && b.pixels < 4 * kSmallBlob) continue;
    const double dist = (b.center_px - pred).norm();
    if (dist > gate + b.radius_px) continue;
    const double cost = dist + 2 * std::abs(b.radius_px - r_pred);
    if (cost < chosen_cost) chosen_cost = cost, chosen = &b;
  }
  return chosen;
}

// The ball's UAV is the one above it at the tether's length (another may cross the wedge).
void BallDetector::ReassignUav(const Blob& ball, const UavBox* target, const std::vector<UavBox>& uavs) {
  double best_ratio_error = target ? std::abs(TetherRatio(ball, target->box) - 1) : 1e9;
  for (const UavBox& u : uavs)
    if (Score(ball, u.box) > 0 && std::abs(TetherRatio(ball, u.box) - 1) + kSwitchMargin < best_ratio_error) {
      best_ratio_error = std::abs(TetherRatio(ball, u.box) - 1);
      target_uav_ = u.id;
      phase_ = BallPhase::kTrack;
    }
}

std::optional<Detection> BallDetector::Update(const cv::Mat& bgr, const cv::Mat& gray, const std::vector<UavBox>& uavs,
                                              const CameraIntrinsics& K, double dt) {
  K_ = K;
  regions_ = {};
  std::optional<Detection> d;
  // The flow check needs the previous frame: a search starts one frame after it is first possible.
  const bool have_previous = !prev_gray_.empty() && prev_gray_.size() == gray.size();
  if (phase_ != BallPhase::kSearch)
    d = TrackOrGrab(bgr, uavs, dt);
  else if (have_previous)
    d = Search(bgr, gray, uavs, dt);
  gray.copyTo(prev_gray_);
  return d;
}

}  // namespace interceptor::perception
