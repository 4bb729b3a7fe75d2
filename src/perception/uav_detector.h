// UAV detection in a camera frame (the paper's Section 4.1 used TinyYOLOv3). One interface, two
// backends:
//  - ClassicalUavDetector, suited to the simulator: dark or strongly coloured compact blobs against
//    the sky and the sand, grouped by a closing, with shape checks (size, aspect, fill, not on the
//    image border where the vehicle's own airframe shows);
//  - DnnUavDetector: a YOLO model through OpenCV DNN (darknet cfg + weights, as TinyYOLOv3 ships,
//    or ONNX), its boxes decoded and reduced by non-maximum suppression.
// Input: a BGR frame. Output: boxes in pixels with a score. Rate: the camera's.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "perception/bgr_lut.h"
#include "perception/box_tracker.h"

namespace interceptor::perception {

struct BoxDetection {
  cv::Rect2d box;  // [px]
  double score = 0;
  int class_id = 0;
  BoxMeasurement AsMeasurement() const {
    return {Vec2(box.x + box.width / 2, box.y + box.height / 2), Vec2(box.width, box.height), score};
  }
};

class UavDetector {
 public:
  virtual ~UavDetector() = default;
  // `roi` limits the search (empty: the whole frame).
  virtual std::vector<BoxDetection> Detect(const cv::Mat& bgr, const cv::Rect& roi = {}) = 0;
  virtual std::string name() const = 0;
};

struct ClassicalUavOptions {
  int dark_value = 75;         // HSV value below this is dark (rotors, the target's frame)
  int vivid_saturation = 150;  // ... or saturation above this (painted airframes) ...
  int vivid_min_value = 60;
  int target_min_saturation = 60;                // yellow or green this saturated is a ball or balloon, never a UAV
  int ball_hue_lo = 20, ball_hue_hi = 40;        // ... except yellow (the ball, its distractors)
  int balloon_hue_lo = 45, balloon_hue_hi = 85;  // ... and green (balloons, their distractors)
  int contrast = 45;            // ... or darker than the local mean (grey) by this much (behind the net)
  int contrast_window_px = 41;  // the local mean's window
  int close_px = 5;             // closing kernel that joins a vehicle's parts
  int min_area_px = 10;         // [px^2] of the grouped blob's box
  double min_aspect = 0.9;      // width / height: airframes are wide and flat ...
  double max_aspect = 12;
  double min_fill = 0.08;      // blob pixels / box area
  bool reject_border = false;  // drop blobs touching the border (where the own airframe shows)
  int border_px = 2;
  double merge_gap = 0.5;       // a fragment closer than this fraction of a body's size (+2 px) ...
  double fragment_area = 0.35;  // ... and smaller than this fraction of its box area joins it
  int max_height_px = 400;
  int detect_step = 2;  // run at 1/step of the resolution (area-averaged)
};

class ClassicalUavDetector final : public UavDetector {
 public:
  explicit ClassicalUavDetector(const ClassicalUavOptions& options = {});
  std::vector<BoxDetection> Detect(const cv::Mat& bgr, const cv::Rect& roi = {}) override;
  std::string name() const override { return "classical"; }

 private:
  void TrimThinRows(int label, int left, int cols, int& top, int& rows, int& count) const;
  void JoinFragments(std::vector<BoxDetection>& out) const;

  ClassicalUavOptions o_;
  BgrLut lut_, target_colours_;
  cv::Mat small_, mask_, closed_, labels_, stats_, centroids_, gray_, local_, darker_, excluded_;
};

// How a YOLO model's output rows read.
enum class YoloOutput {
  kDarknet,  // OpenCV's Region layer (darknet cfg): [cx, cy, w, h] of the input, normalised; the
             // class scores already include the objectness
  kYoloV5,   // ONNX exports in the YOLOv5/v7 style: [cx, cy, w, h] in input pixels; score =
             // objectness x class score
};

struct DnnUavOptions {
  std::string model;    // .cfg (darknet; weights beside it) or .onnx
  std::string weights;  // darknet .weights (empty: model with .weights)
  int input_width = 416, input_height = 416;
  double confidence = 0.5;  // objectness x class score
  double nms_iou = 0.4;
  int class_id = -1;                         // keep only this class (-1: all)
  bool swap_rb = true;                       // darknet models are trained on RGB
  YoloOutput output = YoloOutput::kDarknet;  // chosen from the file's extension by the detector
};

class DnnUavDetector final : public UavDetector {
 public:
  // Loads the network; throws InputError naming the file when it cannot.
  explicit DnnUavDetector(const DnnUavOptions& options);
  ~DnnUavDetector() override;
  std::vector<BoxDetection> Detect(const cv::Mat& bgr, const cv::Rect& roi = {}) override;
  std::string name() const override { return "dnn"; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Decodes YOLO output rows [cx, cy, w, h, objectness, class scores...] (see YoloOutput) into boxes
// in a frame of the given size, then applies NMS. Exposed for tests.
std::vector<BoxDetection> DecodeYolo(const std::vector<cv::Mat>& outputs, const cv::Size& frame,
                                     const DnnUavOptions& o);

}  // namespace interceptor::perception
