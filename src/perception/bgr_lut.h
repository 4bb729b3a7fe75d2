// A per-pixel decision precomputed for every quantised BGR colour (6 bits a channel, 256 KiB):
// the rule is written in OpenCV's 8-bit HSV, evaluated once per table cell at the cell's centre
// colour (converted by cv::cvtColor itself, so the table agrees with a frame's conversion), and a
// frame is then classified by one table lookup a pixel, without converting it to HSV.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

namespace interceptor::perception {

class BgrLut {
 public:
  static constexpr int kBits = 6;
  static constexpr int kCells = 1 << (3 * kBits);

  // rule(hsv) -> true where the pixel belongs to the class.
  static BgrLut FromHsvRule(const std::function<bool(const cv::Vec3b& hsv)>& rule);

  bool At(const cv::Vec3b& bgr) const { return table_[static_cast<size_t>(Index(bgr))] != 0; }
  // mask (255 = in the class) of a region of a BGR image; the region is clipped to the image and
  // the mask has the clipped region's size.
  void Classify(const cv::Mat& bgr, const cv::Rect& roi, cv::Mat& mask) const;
  // The same on every step-th pixel of every step-th row: a mask of ceil(size / step).
  void ClassifyDecimated(const cv::Mat& bgr, int step, cv::Mat& mask) const;
  bool empty() const { return table_.empty(); }

 private:
  static int Index(const cv::Vec3b& bgr) {
    return ((bgr[0] >> (8 - kBits)) << (2 * kBits)) | ((bgr[1] >> (8 - kBits)) << kBits) | (bgr[2] >> (8 - kBits));
  }
  std::vector<std::uint8_t> table_;
};

}  // namespace interceptor::perception
