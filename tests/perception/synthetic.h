// Synthetic frames and colour models for the perception tests: a sky-to-sand background, dark
// drones, yellow balls and green balloons drawn with OpenCV, and colour models trained by EM on
// pixels drawn around the same colours.
#pragma once

#include <random>

#include <opencv2/imgproc.hpp>

#include "perception/color_model.h"

namespace interceptor::perception::testing {

inline const cv::Scalar kSky(235, 200, 150), kSand(110, 140, 158), kYellow(20, 215, 250), kGreen(40, 190, 26),
    kDark(20, 20, 20);

inline cv::Mat Background(int w = 1280, int h = 720, int horizon = 420) {
  cv::Mat img(h, w, CV_8UC3, kSky);
  img(cv::Rect(0, horizon, w, h - horizon)).setTo(kSand);
  // A checker on the sand, for the flow's features.
  for (int y = horizon; y < h; y += 24)
    for (int x = (y / 24) % 2 * 24; x < w; x += 48)
      img(cv::Rect(x, y, 24, 24) & cv::Rect(0, 0, w, h)) = cv::Scalar(100, 128, 146);
  return img;
}

// A drone seen from the side: a dark flat box with rotors, w px wide.
inline void DrawDrone(cv::Mat& img, cv::Point2d c, double w) {
  const int h = std::max(2, static_cast<int>(w * 0.25));
  cv::rectangle(img, cv::Rect(static_cast<int>(c.x - w / 2), static_cast<int>(c.y - h / 2), static_cast<int>(w), h),
                kDark, cv::FILLED);
}

inline void DrawDisc(cv::Mat& img, cv::Point2d c, double r, const cv::Scalar& colour) {
  // Pixel (i, j) is in when its centre is inside the disc, as the renderer rasterises.
  for (int y = static_cast<int>(c.y - r - 1); y <= static_cast<int>(c.y + r + 1); ++y)
    for (int x = static_cast<int>(c.x - r - 1); x <= static_cast<int>(c.x + r + 1); ++x)
      if (x >= 0 && y >= 0 && x < img.cols && y < img.rows && std::hypot(x + 0.5 - c.x, y + 0.5 - c.y) <= r)
        img.at<cv::Vec3b>(y, x) =
            cv::Vec3b(static_cast<uchar>(colour[0]), static_cast<uchar>(colour[1]), static_cast<uchar>(colour[2]));
}

// HSV samples around a BGR colour, with shading (value) and a little hue and saturation noise.
inline cv::Mat Samples(const std::vector<cv::Scalar>& colours, int n, std::mt19937& rng) {
  std::normal_distribution<double> noise(0, 6);
  std::uniform_real_distribution<double> shade(0.6, 1.0);
  cv::Mat bgr(n, 1, CV_8UC3);
  for (int i = 0; i < n; ++i) {
    const cv::Scalar& c = colours[static_cast<size_t>(i) % colours.size()];
    const double s = shade(rng);
    bgr.at<cv::Vec3b>(i) =
        cv::Vec3b(cv::saturate_cast<uchar>(c[0] * s + noise(rng)), cv::saturate_cast<uchar>(c[1] * s + noise(rng)),
                  cv::saturate_cast<uchar>(c[2] * s + noise(rng)));
  }
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat f;
  hsv.reshape(1, n).convertTo(f, CV_32F);
  return f;
}

inline ColorModel TrainModel(const cv::Scalar& target, const std::vector<cv::Scalar>& others, std::uint32_t seed = 3) {
  std::mt19937 rng(seed);
  return ColorModel::Train(Samples({target}, 3000, rng), Samples(others, 6000, rng), {}, "test");
}

inline ColorModel BallModel() { return TrainModel(kYellow, {kSky, kSand, kDark, kGreen, cv::Scalar(100, 128, 146)}); }
inline ColorModel BalloonModel() {
  return TrainModel(kGreen, {kSky, kSand, kDark, kYellow, cv::Scalar(100, 128, 146)});
}

}  // namespace interceptor::perception::testing
