// The colour model of the paper's Section 4.1: a Gaussian mixture over HSV pixel values, fitted
// by EM (cv::ml::EM) from labelled pixels, for the target colour and for everything else. A pixel
// belongs to the target when
//
//     log p_target(hsv) + log prior  >  log p_background(hsv)
//
// Evaluating the mixtures per pixel is far too slow (80-900 ms a frame), so the decision and the
// target's posterior are precomputed once into a lookup table indexed by the quantised BGR value
// (6 bits a channel, 256 KiB); the table's builder converts each cell's centre to HSV itself.
// Hue wraps at 180 in OpenCV: each mixture is fitted on hue rotated so that its circular mean
// sits at 90, and evaluated at the same rotation, so a red target straddling 0/180 is one blob.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "perception/bgr_lut.h"

namespace interceptor::perception {

// One Gaussian mixture over (h', s, v), h' = (h + hue_shift) mod 180, OpenCV 8-bit HSV units.
struct HsvMixture {
  int hue_shift = 0;
  std::vector<double> weights;
  std::vector<cv::Vec3d> means;
  std::vector<cv::Matx33d> inv_covs;
  std::vector<double> log_norms;  // log(weight) - 0.5 log((2 pi)^3 det)

  // Fits k components to N x 3 samples (CV_32F or CV_64F, OpenCV HSV units) with cv::ml::EM.
  // Returns false when EM fails (too few samples, degenerate data).
  bool Fit(const cv::Mat& hsv_samples, int k);
  double LogLikelihood(const cv::Vec3d& hsv) const;
};

struct ColorModelOptions {
  int target_components = 3;
  int background_components = 6;
  double log_prior = 0.0;  // added to the target's side: > 0 favours recall
};

class ColorModel {
 public:
  // Fits both mixtures and builds the table. Throws std::runtime_error when EM fails.
  static ColorModel Train(const cv::Mat& target_hsv, const cv::Mat& background_hsv, const ColorModelOptions& options,
                          const std::string& name);

  // File I/O through cv::FileStorage (YAML). Load throws InputError naming the file.
  void Save(const std::string& path) const;
  static ColorModel Load(const std::string& path);
  // The same from a model file's text (the defaults compiled into the binary).
  static ColorModel LoadFromString(const std::string& yaml, const std::string& source_name);

  // The decision for one BGR pixel, and the mask (255 = target) of a region of a BGR image.
  bool IsTarget(const cv::Vec3b& bgr) const { return lut_.At(bgr); }
  void Classify(const cv::Mat& bgr, const cv::Rect& roi, cv::Mat& mask) const { lut_.Classify(bgr, roi, mask); }
  void ClassifyDecimated(const cv::Mat& bgr, int step, cv::Mat& mask) const { lut_.ClassifyDecimated(bgr, step, mask); }
  // The log-likelihood ratio without the table (slow; for tests and the table itself).
  double LogRatio(const cv::Vec3d& hsv) const;

  struct Parts {
    std::string name;
    double log_prior = 0;
    HsvMixture target, background;
  };
  static ColorModel FromParts(Parts parts);

  const std::string& name() const { return name_; }
  const HsvMixture& target() const { return target_; }
  const HsvMixture& background() const { return background_; }
  double log_prior() const { return log_prior_; }

 private:
  void BuildTable();

  std::string name_;
  HsvMixture target_, background_;
  double log_prior_ = 0;
  BgrLut lut_;
};

// The circular mean of OpenCV hues (0..180), as a hue.
double CircularMeanHue(const cv::Mat& hsv_samples);

}  // namespace interceptor::perception
