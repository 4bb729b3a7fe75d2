#include "perception/bgr_lut.h"

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace interceptor::perception {

BgrLut BgrLut::FromHsvRule(const std::function<bool(const cv::Vec3b& hsv)>& rule) {
  constexpr int kSide = 1 << kBits;
  constexpr int kStep = 256 / kSide;
  cv::Mat bgr(1, kCells, CV_8UC3);
  for (int b = 0; b < kSide; ++b)
    for (int g = 0; g < kSide; ++g)
      for (int r = 0; r < kSide; ++r) {
        const cv::Vec3b c(static_cast<uchar>(b * kStep + kStep / 2), static_cast<uchar>(g * kStep + kStep / 2),
                          static_cast<uchar>(r * kStep + kStep / 2));
        bgr.at<cv::Vec3b>(0, Index(c)) = c;
      }
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  BgrLut lut;
  lut.table_.assign(kCells, 0);
  for (int i = 0; i < kCells; ++i) lut.table_[static_cast<size_t>(i)] = rule(hsv.at<cv::Vec3b>(0, i)) ? 255 : 0;
  return lut;
}

void BgrLut::Classify(const cv::Mat& bgr, const cv::Rect& roi_in, cv::Mat& mask) const {
  INTERCEPTOR_CHECK(bgr.type() == CV_8UC3 && !table_.empty(),
                    "lookup table: a BGR image and a built table are expected");
  const cv::Rect roi = roi_in & cv::Rect(0, 0, bgr.cols, bgr.rows);
  mask.create(roi.height, roi.width, CV_8UC1);
  const std::uint8_t* table = table_.data();
  for (int y = 0; y < roi.height; ++y) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(roi.y + y) + roi.x;
    std::uint8_t* out = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < roi.width; ++x) out[x] = table[Index(in[x])];
  }
}

void BgrLut::ClassifyDecimated(const cv::Mat& bgr, int step, cv::Mat& mask) const {
  INTERCEPTOR_CHECK(bgr.type() == CV_8UC3 && !table_.empty() && step >= 1,
                    "lookup table: a BGR image and a built table are expected");
  mask.create((bgr.rows + step - 1) / step, (bgr.cols + step - 1) / step, CV_8UC1);
  const std::uint8_t* table = table_.data();
  for (int y = 0; y < mask.rows; ++y) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(y * step);
    std::uint8_t* out = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) out[x] = table[Index(in[x * step])];
  }
}

}  // namespace interceptor::perception
