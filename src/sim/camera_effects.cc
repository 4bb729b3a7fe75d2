#include "sim/camera_effects.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/renderer.h"

namespace interceptor::sim {

namespace {
constexpr double kMinBlurPx = 1.0;  // shorter blur is not applied
constexpr double kMaxBlurPx = 40.0;
constexpr double kGlareOutside = 0.35;     // [rad] the glow reaches this far outside the view
constexpr double kSunDiscFraction = 0.03;  // the disc's radius, of the image width
constexpr double kGlowFraction = 0.35;     // the veiling glow's radius, of the image width
constexpr int kGhosts = 4;
}  // namespace

Vec3 SunGlare::direction_W() const {
  return Vec3(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
}

void CameraEffects::Apply(Image& image, const CameraIntrinsics& K, const Pose& X_WC, const Vec3& w_WC_C) {
  if (!active() || image.rgb.empty()) return;
  cv::Mat img(image.height, image.width, CV_8UC3, image.rgb.data());
  ++frame_;
  if (c_.motion_blur) {
    // Rotation about C's y pans the image along u, about x along v.
    const Vec2 b(K.fx * w_WC_C.y() * c_.exposure, -K.fy * w_WC_C.x() * c_.exposure);
    const double len = std::min(b.norm(), kMaxBlurPx);
    if (len >= kMinBlurPx) {
      const int n = static_cast<int>(std::ceil(len)) | 1;
      cv::Mat kernel = cv::Mat::zeros(n, n, CV_32F);
      const Vec2 d = b.normalized();
      const cv::Point2d c((n - 1) / 2.0, (n - 1) / 2.0);
      cv::line(kernel,
               cv::Point(static_cast<int>(std::lround(c.x - d.x() * len / 2)),
                         static_cast<int>(std::lround(c.y - d.y() * len / 2))),
               cv::Point(static_cast<int>(std::lround(c.x + d.x() * len / 2)),
                         static_cast<int>(std::lround(c.y + d.y() * len / 2))),
               cv::Scalar(1.0), 1, cv::LINE_AA);
      kernel /= cv::sum(kernel)[0];
      cv::filter2D(img, img, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    }
  }
  if (c_.glare) {
    const Vec3 s_C = X_WC.R.transpose() * sun_.direction_W();
    const double off_axis = std::acos(std::clamp(s_C.z(), -1.0, 1.0));
    const double half_diag = std::atan(std::hypot(K.width / (2 * K.fx), K.height / (2 * K.fy)));
    if (s_C.z() > 0 && off_axis < half_diag + kGlareOutside) {
      const Vec2 sun(K.cx + K.fx * s_C.x() / s_C.z(), K.cy + K.fy * s_C.y() / s_C.z());
      const double strength = std::clamp(1.0 - (off_axis - half_diag) / kGlareOutside, 0.0, 1.0);
      cv::Mat glow(img.size(), CV_32FC3, cv::Scalar(0, 0, 0));
      const double R = kGlowFraction * K.width, disc = kSunDiscFraction * K.width;
      for (int y = 0; y < img.rows; ++y) {
        cv::Vec3f* g = glow.ptr<cv::Vec3f>(y);
        for (int x = 0; x < img.cols; ++x) {
          const double r = std::hypot(x + 0.5 - sun.x(), y + 0.5 - sun.y());
          const double v = strength * (r < disc ? 255.0 : 200.0 * std::exp(-r / R));
          g[x] = cv::Vec3f(static_cast<float>(v), static_cast<float>(v * 0.97), static_cast<float>(v * 0.85));
        }
      }
      // Ghosts on the line from the sun through the centre, each tinted.
      const Vec2 centre(K.cx, K.cy);
      const double ghost_at[kGhosts] = {0.5, 1.3, 1.7, 2.4};
      const cv::Scalar tint[kGhosts] = {{60, 90, 40}, {40, 40, 90}, {90, 60, 20}, {30, 80, 80}};
      for (int i = 0; i < kGhosts; ++i) {
        const Vec2 p = sun + ghost_at[i] * (centre - sun);
        cv::circle(glow, cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())),
                   static_cast<int>(disc * (1 + i * 0.7)), tint[i] * strength, cv::FILLED, cv::LINE_AA);
      }
      cv::Mat f;
      img.convertTo(f, CV_32FC3);
      f += glow;
      f.convertTo(img, CV_8UC3);
    }
  }
  if (c_.noise_sigma > 0) {
    cv::RNG rng(seed_ * 0x9E3779B97F4A7C15ull + frame_);
    cv::Mat noise(img.size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(c_.noise_sigma));
    cv::Mat s;
    img.convertTo(s, CV_16SC3);
    s += noise;
    s.convertTo(img, CV_8UC3);
  }
}

}  // namespace interceptor::sim
