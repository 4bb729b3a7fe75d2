#include "perception/uav_detector.h"

#include <algorithm>
#include <filesystem>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace interceptor::perception {

namespace {
constexpr int kThickRow = 3;  // [px at the detection's resolution] narrower rows are a line
}  // namespace

ClassicalUavDetector::ClassicalUavDetector(const ClassicalUavOptions& options) : o_(options) {
  const ClassicalUavOptions o = o_;
  lut_ = BgrLut::FromHsvRule([o](const cv::Vec3b& p) {
    const int h = p[0], s = p[1], v = p[2];
    const bool dark = v < o.dark_value;
    const bool coloured = s > o.vivid_saturation && v > o.vivid_min_value &&
                          !(h >= o.ball_hue_lo && h <= o.ball_hue_hi) &&
                          !(h >= o.balloon_hue_lo && h <= o.balloon_hue_hi);
    return dark || coloured;
  });
  target_colours_ = BgrLut::FromHsvRule([o](const cv::Vec3b& p) {
    const int h = p[0];
    return p[1] >= o.target_min_saturation &&
           ((h >= o.ball_hue_lo && h <= o.ball_hue_hi) || (h >= o.balloon_hue_lo && h <= o.balloon_hue_hi));
  });
}

void ClassicalUavDetector::TrimThinRows(int label, int left, int cols, int& top, int& rows, int& count) const {
  // The longest run of rows at least kThickRow pixels wide: the body without the thin line
  // hanging from it.
  int best_start = top, best_len = 0, start = top, len = 0, best_count = 0, run_count = 0;
  for (int y = top; y < top + rows; ++y) {
    const int* l = labels_.ptr<int>(y) + left;
    int n = 0;
    for (int x = 0; x < cols; ++x) n += l[x] == label;
    if (n >= kThickRow) {
      if (len == 0) start = y, run_count = 0;
      ++len;
      run_count += n;
      if (len > best_len) best_len = len, best_start = start, best_count = run_count;
    } else {
      len = 0;
    }
  }
  if (best_len == 0) return;
  top = best_start;
  rows = best_len;
  count = best_count;
}

std::vector<BoxDetection> ClassicalUavDetector::Detect(const cv::Mat& bgr, const cv::Rect& roi_in) {
  const cv::Rect full(0, 0, bgr.cols, bgr.rows);
  const cv::Rect roi = roi_in.area() > 0 ? (roi_in & full) : full;
  std::vector<BoxDetection> out;
  if (roi.area() == 0) return out;
  // At a reduced resolution (area-averaged, so that thin dark parts keep some contrast); every
  // size below is in full-resolution pixels and scaled.
  const int k = std::max(1, o_.detect_step);
  const cv::Mat* img = &bgr;
  cv::Rect r = roi;
  if (k > 1) {
    cv::resize(bgr(roi), small_, cv::Size(), 1.0 / k, 1.0 / k, cv::INTER_AREA);
    img = &small_;
    r = cv::Rect(0, 0, small_.cols, small_.rows);
  }
  lut_.Classify(*img, r, mask_);
  // Dark against the local background, which the net's veil brightens: thin lines (the tether)
  // are opened away first.
  cv::cvtColor((*img)(r), gray_, cv::COLOR_BGR2GRAY);
  const int window = (o_.contrast_window_px / k) | 1;
  cv::blur(gray_, local_, cv::Size(window, window));
  cv::subtract(local_, gray_, darker_);
  cv::threshold(darker_, darker_, o_.contrast, 255, cv::THRESH_BINARY);
  if (k == 1)
    cv::morphologyEx(darker_, darker_, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2, 2)));
  cv::bitwise_or(mask_, darker_, mask_);
  target_colours_.Classify(*img, r, excluded_);
  cv::bitwise_and(mask_, ~excluded_, mask_);
  const int close = std::max(2, o_.close_px / k + 1);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(close, close));
  cv::morphologyEx(mask_, closed_, cv::MORPH_CLOSE, kernel);
  const int n = cv::connectedComponentsWithStats(closed_, labels_, stats_, centroids_, 8, CV_32S);
  for (int i = 1; i < n; ++i) {
    int top = stats_.at<int>(i, cv::CC_STAT_TOP), rows = stats_.at<int>(i, cv::CC_STAT_HEIGHT);
    const int left = stats_.at<int>(i, cv::CC_STAT_LEFT), cols = stats_.at<int>(i, cv::CC_STAT_WIDTH);
    int count = stats_.at<int>(i, cv::CC_STAT_AREA);
    if (rows > cols) TrimThinRows(i, left, cols, top, rows, count);  // a hanging tether
    const int x = left * k + roi.x, y = top * k + roi.y;
    const int w = cols * k, h = rows * k;
    const int area = count * k * k;
    if (w * h < o_.min_area_px || h > o_.max_height_px) continue;
    const double aspect = static_cast<double>(w) / h, fill = static_cast<double>(area) / (w * h);
    if (aspect < o_.min_aspect || aspect > o_.max_aspect || fill < o_.min_fill) continue;
    if (o_.reject_border && (x <= o_.border_px || y <= o_.border_px || x + w >= bgr.cols - o_.border_px ||
                             y + h >= bgr.rows - o_.border_px))
      continue;
    BoxDetection d;
    d.box = cv::Rect2d(x, y, w, h);
    d.score = std::clamp(0.5 + 0.5 * fill, 0.0, 1.0);
    out.push_back(d);
  }
  JoinFragments(out);
  return out;
}

// A vehicle's parts (a painted frame, dark rotors and legs) can fall apart: near boxes join.
void ClassicalUavDetector::JoinFragments(std::vector<BoxDetection>& out) const {
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < out.size() && !merged; ++i)
      for (size_t j = i + 1; j < out.size() && !merged; ++j) {
        // Only a fragment joins a body (two vehicles side by side stay apart).
        const bool i_big = out[i].box.area() >= out[j].box.area();
        const cv::Rect2d &a = i_big ? out[i].box : out[j].box, &b = i_big ? out[j].box : out[i].box;
        if (b.area() > o_.fragment_area * a.area()) continue;
        const double gap = o_.merge_gap * std::max(a.width, a.height) + 2;
        const cv::Rect2d grown(a.x - gap, a.y - gap, a.width + 2 * gap, a.height + 2 * gap);
        if ((grown & b).area() <= 0) continue;
        out[i].box = a | b;
        out[i].score = std::max(out[i].score, out[j].score);
        out.erase(out.begin() + static_cast<long>(j));
        merged = true;
      }
  }
}

std::vector<BoxDetection> DecodeYolo(const std::vector<cv::Mat>& outputs, const cv::Size& frame,
                                     const DnnUavOptions& o) {
  std::vector<cv::Rect> boxes;
  std::vector<cv::Rect2d> boxes_d;
  std::vector<float> scores;
  std::vector<int> classes;
  for (const cv::Mat& raw : outputs) {
    // Rows of [cx, cy, w, h, objectness, class scores...]; a 3-D [1, N, C] blob is flattened.
    const cv::Mat out = raw.dims == 2 ? raw : raw.reshape(1, static_cast<int>(raw.total() / raw.size[raw.dims - 1]));
    if (out.cols < 6) continue;
    for (int r = 0; r < out.rows; ++r) {
      const float* row = out.ptr<float>(r);
      const float objectness = row[4];
      int best = 0;
      float best_score = 0;
      for (int c = 5; c < out.cols; ++c)
        if (row[c] > best_score) best_score = row[c], best = c - 5;
      const bool v5 = o.output == YoloOutput::kYoloV5;
      const double score = v5 ? static_cast<double>(objectness) * best_score : static_cast<double>(best_score);
      if (score < o.confidence || (o.class_id >= 0 && best != o.class_id)) continue;
      // To the frame: normalised coordinates, or pixels of the network's input.
      const double sx = v5 ? static_cast<double>(frame.width) / o.input_width : frame.width;
      const double sy = v5 ? static_cast<double>(frame.height) / o.input_height : frame.height;
      const double cx = row[0] * sx, cy = row[1] * sy, w = row[2] * sx, h = row[3] * sy;
      boxes_d.emplace_back(cx - w / 2, cy - h / 2, w, h);
      boxes.emplace_back(static_cast<int>(cx - w / 2), static_cast<int>(cy - h / 2), static_cast<int>(w),
                         static_cast<int>(h));
      scores.push_back(static_cast<float>(score));
      classes.push_back(best);
    }
  }
  std::vector<int> keep;
  cv::dnn::NMSBoxes(boxes, scores, static_cast<float>(o.confidence), static_cast<float>(o.nms_iou), keep);
  std::vector<BoxDetection> result;
  for (int i : keep)
    result.push_back(
        {boxes_d[static_cast<size_t>(i)], scores[static_cast<size_t>(i)], classes[static_cast<size_t>(i)]});
  return result;
}

struct DnnUavDetector::Impl {
  DnnUavOptions o;
  cv::dnn::Net net;
  std::vector<std::string> out_names;
  cv::Mat blob;
  std::vector<cv::Mat> outputs;
};

DnnUavDetector::DnnUavDetector(const DnnUavOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->o = options;
  impl_->o.output = YoloOutput::kDarknet;
  const std::filesystem::path model(options.model);
  if (!std::filesystem::exists(model)) throw InputError(options.model + ": no such model file");
  try {
    if (model.extension() == ".onnx") {
      impl_->o.output = YoloOutput::kYoloV5;
      impl_->net = cv::dnn::readNetFromONNX(options.model);
    } else {
      std::string weights = options.weights;
      if (weights.empty()) weights = std::filesystem::path(model).replace_extension(".weights").string();
      if (!std::filesystem::exists(weights)) throw InputError(weights + ": no such weights file");
      impl_->net = cv::dnn::readNetFromDarknet(options.model, weights);
    }
  } catch (const cv::Exception& e) {
    throw InputError(options.model + ": OpenCV DNN cannot load it: " + e.what());
  }
  if (impl_->net.empty()) throw InputError(options.model + ": OpenCV DNN loaded an empty network");
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  impl_->out_names = impl_->net.getUnconnectedOutLayersNames();
}

DnnUavDetector::~DnnUavDetector() = default;

std::vector<BoxDetection> DnnUavDetector::Detect(const cv::Mat& bgr, const cv::Rect& roi_in) {
  const cv::Rect full(0, 0, bgr.cols, bgr.rows);
  const cv::Rect roi = roi_in.area() > 0 ? (roi_in & full) : full;
  Impl& m = *impl_;
  cv::dnn::blobFromImage(bgr(roi), m.blob, 1.0 / 255.0, cv::Size(m.o.input_width, m.o.input_height), cv::Scalar(),
                         m.o.swap_rb, false);
  m.net.setInput(m.blob);
  m.net.forward(m.outputs, m.out_names);
  std::vector<BoxDetection> dets = DecodeYolo(m.outputs, roi.size(), m.o);
  for (BoxDetection& d : dets) d.box.x += roi.x, d.box.y += roi.y;
  return dets;
}

}  // namespace interceptor::perception
