#include "perception/balloon_detector.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "perception/ball_detector.h"

namespace interceptor::perception {

namespace {
constexpr double kMarchStep = 0.05;  // [px] along the major axis
constexpr double kEdgeBias = 0.25;   // [px]
constexpr double kMaxAspect = 2.0;   // of a detection's box (a balloon cut by the border or a pole)
constexpr double kMinFill = 0.35;
constexpr int kWhiteMaxSaturation = 40;
constexpr int kWhiteMinValue = 215;
constexpr int kPadMinPixels = 30;
constexpr int kPadBorder = 2;  // [px]
}  // namespace

BalloonDetector::BalloonDetector(const BalloonDetectorOptions& options, const ColorModel& model)
    : o_(options), model_(model), tracker_(options.tracker) {}

bool BalloonDetector::CircleFromMajorAxis(const cv::Mat& mask, Circle& out) {
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 < 1) return false;
  const double cx = m.m10 / m.m00, cy = m.m01 / m.m00;  // in pixel-index coordinates
  const double theta = 0.5 * std::atan2(2 * m.mu11, m.mu20 - m.mu02);
  const Vec2 dir(std::cos(theta), std::sin(theta));
  const auto inside = [&](const Vec2& p) {  // p in continuous coordinates, pixel (i, j) = [i, i+1)
    const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
    return x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<std::uint8_t>(y, x) != 0;
  };
  const Vec2 c(cx + 0.5, cy + 0.5);
  if (!inside(c)) return false;  // not a convex blob
  const double max_len = std::hypot(mask.cols, mask.rows);
  Vec2 ends[2];
  for (int s = 0; s < 2; ++s) {
    const Vec2 d = s == 0 ? dir : Vec2(-dir);
    double t = 0;
    while (t < max_len && inside(c + (t + kMarchStep) * d)) t += kMarchStep;
    // A pixel is in the mask when its centre is inside the balloon, so the mask's edge lies
    // outside the true contour; a quarter pixel on average, measured on the simulator's frames.
    ends[s] = c + std::max(0.0, t + kMarchStep / 2 - kEdgeBias) * d;
  }
  out.ends_px[0] = ends[0];
  out.ends_px[1] = ends[1];
  // The centre from the blob's first moments (sub-pixel; the ends are quantised along the axis).
  out.center_px = c;
  out.radius_px = (ends[0] - ends[1]).norm() / 2;
  return out.radius_px > 0.5;
}

std::vector<Detection> BalloonDetector::Update(const cv::Mat& bgr, const CameraIntrinsics& K, double dt) {
  // Detection on a decimated mask (a quarter of the pixels); the measurement at full resolution.
  const int k = std::max(1, o_.detect_step);
  model_.ClassifyDecimated(bgr, k, mask_);
  const int n = cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8, CV_32S);
  std::vector<BoxMeasurement> boxes;
  for (int i = 1; i < n; ++i) {
    if (stats_.at<int>(i, cv::CC_STAT_AREA) * k * k < o_.min_pixels) continue;
    const double w = stats_.at<int>(i, cv::CC_STAT_WIDTH) * k, h = stats_.at<int>(i, cv::CC_STAT_HEIGHT) * k;
    // A balloon is round: its box is about square and well filled.
    const double fill = stats_.at<int>(i, cv::CC_STAT_AREA) * k * k / (w * h);
    if (w > kMaxAspect * h || h > kMaxAspect * w || fill < kMinFill) continue;
    boxes.push_back(
        {Vec2(stats_.at<int>(i, cv::CC_STAT_LEFT) * k + w / 2, stats_.at<int>(i, cv::CC_STAT_TOP) * k + h / 2),
         Vec2(w, h), 1});
  }
  tracker_.Update(boxes, dt);
  std::vector<Detection> out;
  for (const BoxTrack& t : tracker_.tracks()) {
    if (!t.confirmed || !t.updated) continue;
    // Segment again inside the (grown) box: the largest blob there is the balloon.
    const Vec2 half = t.size() * (0.5 + o_.box_margin) + Vec2::Constant(2);
    const cv::Rect box =
        cv::Rect(static_cast<int>(t.center().x() - half.x()), static_cast<int>(t.center().y() - half.y()),
                 static_cast<int>(2 * half.x()) + 1, static_cast<int>(2 * half.y()) + 1) &
        cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (box.area() <= 0) continue;
    model_.Classify(bgr, box, box_mask_);
    const std::vector<BallDetector::Blob> blobs = BallDetector::Blobs(box_mask_, box.tl(), o_.min_pixels);
    const BallDetector::Blob* best = nullptr;
    for (const auto& b : blobs)
      if (!best || b.pixels > best->pixels) best = &b;
    if (!best || best->circularity < o_.min_circularity) continue;
    cv::Mat one;
    cv::Mat labels;
    cv::connectedComponents(box_mask_, labels, 8, CV_32S);
    const cv::Point seed(static_cast<int>(best->center_px.x() - 0.5) - box.x,
                         static_cast<int>(best->center_px.y() - 0.5) - box.y);
    if (seed.x < 0 || seed.y < 0 || seed.x >= box.width || seed.y >= box.height) continue;
    const int label = labels.at<int>(seed);
    if (label == 0) continue;
    one = labels == label;
    Circle c;
    if (!CircleFromMajorAxis(one, c)) continue;
    c.center_px += Vec2(box.x, box.y);
    const Vec3 ray0 = PixelRay(K, c.ends_px[0] + Vec2(box.x, box.y)),
               ray1 = PixelRay(K, c.ends_px[1] + Vec2(box.x, box.y));
    const double half_angle = 0.5 * std::acos(std::clamp(ray0.dot(ray1), -1.0, 1.0));
    if (!(half_angle > 0)) continue;
    // A blob cut by the image border is not a whole balloon: its range would be wrong.
    const cv::Rect bb = best->box;
    if (bb.x <= 0 || bb.y <= 0 || bb.x + bb.width >= bgr.cols || bb.y + bb.height >= bgr.rows) continue;
    Detection d;
    d.cls = DetectionClass::kBalloon;
    d.track_id = t.id;
    d.center_px = c.center_px;
    d.radius_px = c.radius_px;
    d.box_px = Vec2(bb.width, bb.height);
    d.range = o_.diameter / 2 / std::sin(half_angle);
    d.los_C = PixelRay(K, c.center_px);
    d.confidence = best->circularity;
    out.push_back(d);
  }
  return out;
}

LandingPadDetector::LandingPadDetector(const LandingPadOptions& options)
    : o_(options), white_(BgrLut::FromHsvRule([](const cv::Vec3b& h) {
        return h[1] < kWhiteMaxSaturation && h[2] > kWhiteMinValue;
      })) {}

bool LandingPadDetector::Detect(const cv::Mat& bgr, const CameraIntrinsics& K, const Pose& X_WC, Detection& out) {
  white_.Classify(bgr, cv::Rect(0, 0, bgr.cols, bgr.rows), mask_);
  std::vector<cv::Point> pts;
  cv::findNonZero(mask_, pts);
  if (static_cast<int>(pts.size()) < kPadMinPixels) return false;
  // The marking is a square outline: its box's centre is the zone's centre, when all of it is
  // in view (a cut outline's box is pulled toward the image's centre).
  const cv::Rect r = cv::boundingRect(pts);
  if (r.x <= kPadBorder || r.y <= kPadBorder || r.x + r.width >= bgr.cols - kPadBorder ||
      r.y + r.height >= bgr.rows - kPadBorder)
    return false;
  // Where a pixel's (unit) ray meets the ground, if it does.
  const auto ground = [&](const Vec2& uv, Vec3& p_W) {
    const Vec3 ray_W = X_WC.R * PixelRay(K, uv);
    if (ray_W.z() > -1e-3) return false;
    p_W = X_WC.p + ray_W * (-X_WC.p.z() / ray_W.z());
    return true;
  };
  Vec3 a, b, d, e;
  if (!ground(Vec2(r.x, r.y), a) || !ground(Vec2(r.x + r.width, r.y + r.height), b) ||
      !ground(Vec2(r.x + r.width, r.y), d) || !ground(Vec2(r.x, r.y + r.height), e))
    return false;
  const double side = ((b - a).norm() + (e - d).norm()) / 2 / std::numbers::sqrt2;
  if (side < o_.min_size_ratio * o_.size_m.minCoeff() || side > o_.max_size_ratio * o_.size_m.maxCoeff()) return false;
  const Vec2 c(r.x + r.width / 2.0, r.y + r.height / 2.0);
  Vec3 centre_W;
  if (!ground(c, centre_W)) return false;
  out = Detection();
  out.cls = DetectionClass::kLandingPad;
  out.center_px = c;
  out.box_px = Vec2(r.width, r.height);
  out.range = (centre_W - X_WC.p).norm();
  out.los_C = PixelRay(K, c);
  out.confidence = 1;
  return true;
}

}  // namespace interceptor::perception
