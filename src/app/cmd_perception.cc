// interceptor perception: train the colour models from a labelled dataset, and evaluate the
// camera pipeline on one (ball recall/precision by range, centre and range errors, balloon
// position error by range, UAV MOTA/IDF1/id switches, time per stage).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "app/commands.h"
#include "core/error.h"
#include "core/stats.h"
#include "devices/camera_calibration.h"
#include "app/people_text.h"
#include "perception/color_model.h"
#include "perception/mot_metrics.h"
#include "perception/pipeline.h"

namespace interceptor {

namespace {

using nlohmann::json;
using perception::ColorModel;

constexpr size_t kMaxTargetSamples = 30000;
constexpr size_t kMaxBackgroundSamples = 150000;
constexpr int kRandomBackgroundPerFrame = 1500;
constexpr int kVehicleStride = 2;        // every other pixel of a vehicle's box, both ways
constexpr double kInnerFraction = 0.8;   // target pixels: inside this fraction of the radius
constexpr double kMinTrainRadius = 2.5;  // [px]
constexpr double kUavDontCarePx = 6;     // truth UAV boxes narrower than this are don't-care
constexpr int kMaxOverlays = 300;

struct Frame {
  json label;
  std::string image;
};

// The dataset's frames, per camera (uav), in time order.
std::map<std::string, std::vector<Frame>> ReadDataset(const std::string& dir) {
  std::ifstream in(dir + "/index.jsonl");
  if (!in) throw InputError(dir + "/index.jsonl: no dataset index there");
  std::map<std::string, std::vector<Frame>> seqs;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      throw InputError(dir + "/index.jsonl:" + std::to_string(n) + ": " + e.what());
    }
    if (!j.contains("image") || !j.contains("uav"))
      throw InputError(dir + "/index.jsonl:" + std::to_string(n) + ": no image or uav");
    seqs[j["uav"].get<std::string>() + "/" + j.value("camera", "hand")].push_back(
        {j, dir + "/" + j["image"].get<std::string>()});
  }
  for (auto& [k, v] : seqs)
    std::stable_sort(v.begin(), v.end(), [](const Frame& a, const Frame& b) {
      return a.label["t"].get<double>() < b.label["t"].get<double>();
    });
  if (seqs.empty()) throw InputError(dir + "/index.jsonl: empty dataset");
  return seqs;
}

// The trackers (the ball's track phase, its motion test against the UAV's flow, the UAV tracks)
// take consecutive camera frames: a 30 Hz camera's are 33 ms apart, a 10 Hz one's 100 ms. A
// dataset whose frames are farther apart than this scores the trackers' losses, not the
// detector (a ball recall of 10 % at 0.5 s): eval refuses it (tests/app/cli_test.cmake).
constexpr double kMaxFrameGap = 0.1;  // [s] median interval of a sequence's frames, at most

void CheckFramesConsecutive(const std::string& dir, const std::map<std::string, std::vector<Frame>>& seqs) {
  for (const auto& [name, fs] : seqs) {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < fs.size(); ++i)
      gaps.push_back(fs[i].label["t"].get<double>() - fs[i - 1].label["t"].get<double>());
    const double median = Percentile(gaps, 0.5);
    if (gaps.empty() || median <= kMaxFrameGap + 1e-9) continue;
    char why[320];
    std::snprintf(why, sizeof why,
                  "%s: the frames of %s are %.3f s apart (median); the trackers need consecutive camera frames, at "
                  "most %.2f s apart: write the dataset at the camera's rate (interceptor sim --dataset without "
                  "--dataset-every)",
                  dir.c_str(), name.c_str(), median, kMaxFrameGap);
    throw InputError(why);
  }
}

cv::Mat ReadImage(const Frame& f) {
  cv::Mat img = cv::imread(f.image, cv::IMREAD_COLOR);
  if (img.empty()) throw InputError(f.image + ": cannot read the image");
  return img;
}

struct Circle {
  Vec2 c;
  double r;
};

std::vector<Circle> Circles(const json& label, const std::string& what) {
  std::vector<Circle> out;
  const auto add = [&](const json& j) {
    out.push_back(
        {Vec2(j["center_px"][0].get<double>(), j["center_px"][1].get<double>()), j["radius_px"].get<double>()});
  };
  if (what == "ball" && label.contains("ball") && !label["ball"].is_null()) add(label["ball"]);
  if (what == "balloon" && label.contains("balloons"))
    for (const json& b : label["balloons"]) add(b);
  return out;
}

// ---------------------------------------------------------------------------------------------
// train-color

struct TrainOptions {
  std::string dataset, target = "ball", out;
  int target_components = 3, background_components = 10;
  double log_prior = 0;
  long long seed = 1;
};

// The pixels a colour model is trained on: the target's, and the background's (the hard
// negatives first: around the target, the other class, the vehicles; then random ones).
struct TrainingPixels {
  std::vector<cv::Vec3f> target, background;
  static void Add(std::vector<cv::Vec3f>& to, const cv::Mat& hsv, int x, int y) {
    const cv::Vec3b& p = hsv.at<cv::Vec3b>(y, x);
    to.emplace_back(p[0], p[1], p[2]);
  }
};

bool NearAny(const std::vector<Circle>& circles, double x, double y, double grow) {
  for (const Circle& c : circles)
    if (std::hypot(x - c.c.x(), y - c.c.y()) < c.r * grow + 2) return true;
  return false;
}

// Inside the target's inner disc: target; in the ring around it, clear of every target: background.
void SampleAroundTarget(const cv::Mat& hsv, const Circle& c, const std::vector<Circle>& mine, TrainingPixels& px) {
  const int r = static_cast<int>(std::ceil(c.r * 4 + 6));
  for (int y = static_cast<int>(c.c.y()) - r; y <= static_cast<int>(c.c.y()) + r; ++y)
    for (int x = static_cast<int>(c.c.x()) - r; x <= static_cast<int>(c.c.x()) + r; ++x) {
      if (x < 0 || y < 0 || x >= hsv.cols || y >= hsv.rows) continue;
      const double d = std::hypot(x + 0.5 - c.c.x(), y + 0.5 - c.c.y());
      if (d < kInnerFraction * c.r)
        px.Add(px.target, hsv, x, y);
      else if (d > 1.6 * c.r + 2 && !NearAny(mine, x + 0.5, y + 0.5, 1.6))
        px.Add(px.background, hsv, x, y);  // the hard negatives around it
    }
}

// The other class is the hardest background of all: its pixels are negatives.
void SampleOtherClass(const cv::Mat& hsv, const Circle& c, const std::vector<Circle>& mine, TrainingPixels& px) {
  const int r = static_cast<int>(std::ceil(c.r));
  for (int y = static_cast<int>(c.c.y()) - r; y <= static_cast<int>(c.c.y()) + r; ++y)
    for (int x = static_cast<int>(c.c.x()) - r; x <= static_cast<int>(c.c.x()) + r; ++x)
      if (x >= 0 && y >= 0 && x < hsv.cols && y < hsv.rows &&
          std::hypot(x + 0.5 - c.c.x(), y + 0.5 - c.c.y()) < kInnerFraction * c.r &&
          !NearAny(mine, x + 0.5, y + 0.5, 1.6))
        px.Add(px.background, hsv, x, y);
}

// The vehicles' paint and shade are the next hardest: every pixel of their boxes.
void SampleVehicles(const cv::Mat& hsv, const json& label, const std::vector<Circle>& mine, TrainingPixels& px) {
  for (const json& u : label["uavs"]) {
    const json& b = u["box_xywh_px"];
    const cv::Rect box = cv::Rect(static_cast<int>(b[0].get<double>()), static_cast<int>(b[1].get<double>()),
                                  static_cast<int>(b[2].get<double>()) + 1, static_cast<int>(b[3].get<double>()) + 1) &
                         cv::Rect(0, 0, hsv.cols, hsv.rows);
    for (int y = box.y; y < box.y + box.height; y += kVehicleStride)
      for (int x = box.x; x < box.x + box.width; x += kVehicleStride)
        if (!NearAny(mine, x + 0.5, y + 0.5, 1.6)) px.Add(px.background, hsv, x, y);
  }
}

void SampleRandom(const cv::Mat& hsv, const std::vector<Circle>& mine, std::mt19937_64& rng, TrainingPixels& px) {
  for (int i = 0; i < kRandomBackgroundPerFrame; ++i) {
    const int x = static_cast<int>(rng() % static_cast<std::uint64_t>(hsv.cols)),
              y = static_cast<int>(rng() % static_cast<std::uint64_t>(hsv.rows));
    if (!NearAny(mine, x + 0.5, y + 0.5, 1.6)) px.Add(px.background, hsv, x, y);
  }
}

void TrainColor(const TrainOptions& o) {
  if (o.target != "ball" && o.target != "balloon")
    throw InputError("perception train-color: --target must be ball or balloon");
  const auto seqs = ReadDataset(o.dataset);
  std::mt19937_64 rng(static_cast<std::uint64_t>(o.seed));
  TrainingPixels px;
  std::vector<cv::Vec3f>& target = px.target;
  std::vector<cv::Vec3f>& background = px.background;
  size_t frames_used = 0;
  for (const auto& [name, frames] : seqs)
    for (const Frame& f : frames) {
      const std::vector<Circle> mine = Circles(f.label, o.target);
      const std::vector<Circle> other = Circles(f.label, o.target == "ball" ? "balloon" : "ball");
      bool any = false;
      for (const Circle& c : mine) any |= c.r >= kMinTrainRadius;
      if (!any && !(rng() % 8 == 0)) continue;  // frames without the target add background only now and then
      cv::Mat bgr = ReadImage(f), hsv;
      cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
      ++frames_used;
      for (const Circle& c : mine)
        if (c.r >= kMinTrainRadius) SampleAroundTarget(hsv, c, mine, px);
      for (const Circle& c : other) SampleOtherClass(hsv, c, mine, px);
      SampleVehicles(hsv, f.label, mine, px);
      SampleRandom(hsv, mine, rng, px);
    }
  std::shuffle(target.begin(), target.end(), rng);
  std::shuffle(background.begin(), background.end(), rng);
  if (target.size() > kMaxTargetSamples) target.resize(kMaxTargetSamples);
  if (background.size() > kMaxBackgroundSamples) background.resize(kMaxBackgroundSamples);
  if (target.size() < 50)
    throw InputError(o.dataset + ": only " + std::to_string(target.size()) + " " + o.target +
                     " pixels; a dataset with the " + o.target + " in view is needed");
  const cv::Mat T = cv::Mat(target).reshape(1), B = cv::Mat(background).reshape(1);
  perception::ColorModelOptions co;
  co.target_components = o.target_components;
  co.background_components = o.background_components;
  co.log_prior = o.log_prior;
  const ColorModel m = ColorModel::Train(T, B, co, o.target);
  m.Save(o.out);
  // The table's decisions on the training pixels.
  long tp = 0, fp = 0;
  for (const cv::Vec3f& p : target) tp += m.LogRatio(cv::Vec3d(p[0], p[1], p[2])) > 0;
  for (const cv::Vec3f& p : background) fp += m.LogRatio(cv::Vec3d(p[0], p[1], p[2])) > 0;
  std::cout << "trained the " << o.target << " colour model on " << frames_used << " frames: " << target.size()
            << " target and " << background.size() << " background pixels; on them, target recall "
            << Percent(static_cast<double>(tp) / static_cast<double>(target.size())) << ", background accepted "
            << Fixed(100.0 * static_cast<double>(fp) / static_cast<double>(background.size()), 3) << " %\nwrote "
            << o.out << "\n";
}

// ---------------------------------------------------------------------------------------------
// eval

struct EvalOptions {
  std::string dataset, ball_model, balloon_model, uav_detector = "classical", uav_model, overlay;
  bool json_out = false;
};

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

CameraIntrinsics IntrinsicsOf(const json& l) {
  const json& k = l["intrinsics"];
  CameraIntrinsics K;
  K.width = k["width"], K.height = k["height"], K.fx = k["fx"], K.fy = k["fy"], K.cx = k["cx"], K.cy = k["cy"];
  return K;
}

Pose PoseOf(const json& l) {
  Pose X;
  const json& p = l["X_WC"];
  X.p = Vec3(p["p"][0], p["p"][1], p["p"][2]);
  X.R = Quat(p["q_wxyz"][0].get<double>(), p["q_wxyz"][1].get<double>(), p["q_wxyz"][2].get<double>(),
             p["q_wxyz"][3].get<double>())
            .toRotationMatrix();
  return X;
}

// Each detection's box and its class and track id, in red.
void Annotate(cv::Mat& img, const Detections& d) {
  const auto pt = [](const Vec2& v) { return cv::Point(static_cast<int>(v.x()), static_cast<int>(v.y())); };
  for (const Detection& x : d.items) {
    cv::rectangle(img, cv::Rect(pt(x.center_px - x.box_px / 2), pt(x.center_px + x.box_px / 2)), {0, 0, 255}, 1);
    cv::putText(img, std::string(ToString(x.cls)) + " " + std::to_string(x.track_id),
                pt(x.center_px - x.box_px / 2) - cv::Point(0, 3), cv::FONT_HERSHEY_PLAIN, 0.8, {0, 0, 255});
  }
}

// The metrics of the camera pipeline over a labelled dataset: the ball's recall by range,
// precision and errors; the balloons' position errors; the UAV tracker's CLEAR MOT and IDF1; the
// stages' times. Each sequence runs through a pipeline of its own.
class PerceptionEval {
 public:
  explicit PerceptionEval(const EvalOptions& o)
      : o_(o),
        ball_model_(o.ball_model.empty() ? perception::DefaultBallColorModel() : ColorModel::Load(o.ball_model)),
        balloon_model_(o.balloon_model.empty() ? perception::DefaultBalloonColorModel()
                                               : ColorModel::Load(o.balloon_model)) {
    if (o.uav_detector != "classical" && o.uav_detector != "dnn")
      throw InputError("perception eval: --uav-detector must be classical or dnn");
    if (o.uav_detector == "dnn" && o.uav_model.empty())
      throw InputError("perception eval: --uav-detector dnn needs --uav-model");
  }
  void Sequence(const std::vector<Frame>& fs);
  // A sequence a frame at a time (a recording's): a new pipeline, then each frame with its image.
  void BeginSequence();
  Detections OneFrame(const Frame& f, const cv::Mat& bgr);
  Detections Detect(const Frame& f, const cv::Mat& bgr);  // the pipeline alone, nothing scored
  json Json() const;
  void Print(const json& j) const;

 private:
  static size_t BinOf(const std::vector<double>& bins, double r) {
    for (size_t i = 0; i + 1 < bins.size(); ++i)
      if (r < bins[i + 1]) return i;
    return bins.size() - 2;
  }
  bool ScoreBall(const Frame& f, const std::vector<Circle>& truth_ball, const Detection* ball, bool grabber);
  void ScoreBalloons(const Frame& f, const Detections& d, const perception::FrameInfo& info);
  std::vector<perception::MotObject> ScoreUavs(const Frame& f, const Detections& d);
  void Overlay(const perception::CameraPipeline& pipe, const Frame& f, const cv::Mat& bgr, const Detections& d,
               const std::vector<Circle>& truth_ball, const std::vector<perception::MotObject>& truth, bool ball_wrong);

  const EvalOptions& o_;
  const ColorModel ball_model_, balloon_model_;
  const std::vector<double> ball_bins_ = {0, 5, 10, 15, 20, 30, 1e9};
  std::vector<long> ball_truth_ = std::vector<long>(ball_bins_.size() - 1),
                    ball_found_ = std::vector<long>(ball_bins_.size() - 1);
  long ball_dets_ = 0, ball_true_dets_ = 0;
  std::vector<double> centre_err_, range_err_10_, range_err_15_;
  const std::vector<double> balloon_bins_ = {0, 10, 20, 30, 45, 1e9};
  std::vector<std::vector<double>> balloon_err_ = std::vector<std::vector<double>>(balloon_bins_.size() - 1);
  std::vector<double> balloon_err_30_;
  long balloon_truth_ = 0, balloon_matched_ = 0;
  perception::MotAccumulator mot_;
  std::vector<double> t_search_, t_track_, t_uav_, t_balloon_;
  long frames_ = 0, ms_errors_ = 0;
  int overlays_ = 0;
  std::unique_ptr<perception::CameraPipeline> pipe_;
};

void PerceptionEval::Sequence(const std::vector<Frame>& fs) {
  BeginSequence();
  for (const Frame& f : fs) OneFrame(f, ReadImage(f));
}

void PerceptionEval::BeginSequence() {
  mot_.NewSequence();
  perception::PipelineOptions po;
  std::unique_ptr<perception::UavDetector> detector;
  if (o_.uav_detector == "dnn") {
    perception::DnnUavOptions d;
    d.model = o_.uav_model;
    detector = std::make_unique<perception::DnnUavDetector>(d);
  } else {
    detector = std::make_unique<perception::ClassicalUavDetector>();
  }
  pipe_ = std::make_unique<perception::CameraPipeline>(po, ball_model_, balloon_model_, std::move(detector));
}

perception::FrameInfo InfoOf(const json& label) {
  perception::FrameInfo info;
  info.uav = label["uav"];
  info.camera = label.value("camera", "hand");
  info.t_capture = label["t"];
  info.K = IntrinsicsOf(label);
  info.X_WC = PoseOf(label);
  return info;
}

Detections PerceptionEval::Detect(const Frame& f, const cv::Mat& bgr) { return pipe_->Process(bgr, InfoOf(f.label)); }

Detections PerceptionEval::OneFrame(const Frame& f, const cv::Mat& bgr) {
  perception::CameraPipeline& pipe = *pipe_;
  const perception::FrameInfo info = InfoOf(f.label);
  const Detections d = pipe.Process(bgr, info);
  ++frames_;
  const perception::StageTimes& st = pipe.times();
  (st.ball_phase == BallPhase::kSearch ? t_search_ : t_track_).push_back(st.ball);
  t_uav_.push_back(st.uav);
  t_balloon_.push_back(st.balloon);
  // The ball pipeline runs on the grabbers' cameras only (the popper's looks through its needles).
  const bool grabber = f.label.value("role", "grabber") == "grabber";
  const std::vector<Circle> truth_ball = grabber ? Circles(f.label, "ball") : std::vector<Circle>{};
  const Detection* ball = nullptr;
  for (const Detection& x : d.items)
    if (x.cls == DetectionClass::kBall) ball = &x;
  const bool matched = ScoreBall(f, truth_ball, ball, grabber);
  ScoreBalloons(f, d, info);
  const std::vector<perception::MotObject> truth = ScoreUavs(f, d);
  const long before = ms_errors_;
  ms_errors_ = mot_.Summary().misses + mot_.Summary().false_positives;
  const bool ball_wrong =
      (!truth_ball.empty() && !matched && f.label["ball"]["range_m"].get<double>() <= 15) || (ball && !matched);
  if (!o_.overlay.empty() && (ball_wrong || ms_errors_ != before) && overlays_ < kMaxOverlays)
    Overlay(pipe, f, bgr, d, truth_ball, truth, ball_wrong);
  return d;
}

// The ball: recall by range, and for a detection on the truth the centre and range errors.
bool PerceptionEval::ScoreBall(const Frame& f, const std::vector<Circle>& truth_ball, const Detection* ball,
                               bool grabber) {
  bool matched = false;
  if (!truth_ball.empty()) {
    const Circle& tb = truth_ball.front();
    const double range = f.label["ball"]["range_m"];
    const size_t b = BinOf(ball_bins_, range);
    ++ball_truth_[b];
    if (ball && (ball->center_px - tb.c).norm() <= std::max(2 * tb.r, 4.0)) {
      matched = true;
      ++ball_found_[b];
      centre_err_.push_back((ball->center_px - tb.c).norm());
      const double rel = 100 * std::abs(ball->range - range) / range;
      if (range <= 10) range_err_10_.push_back(rel);
      if (range <= 15) range_err_15_.push_back(rel);
    }
  }
  if (ball && grabber) ++ball_dets_, ball_true_dets_ += matched;
  return matched;
}

// Balloons: each truth balloon to the nearest detection inside its radius.
void PerceptionEval::ScoreBalloons(const Frame& f, const Detections& d, const perception::FrameInfo& info) {
  for (const json& tb : f.label["balloons"]) {
    const Vec2 c(tb["center_px"][0].get<double>(), tb["center_px"][1].get<double>());
    const double r = tb["radius_px"], range = tb["range_m"];
    const Vec3 p_true(tb["p_C_m"][0].get<double>(), tb["p_C_m"][1].get<double>(), tb["p_C_m"][2].get<double>());
    // Only whole balloons inside the frame are scored (a cut one has no diameter to see).
    if (c.x() - r < 1 || c.y() - r < 1 || c.x() + r > info.K.width - 1 || c.y() + r > info.K.height - 1) continue;
    ++balloon_truth_;
    const Detection* best = nullptr;
    for (const Detection& x : d.items)
      if (x.cls == DetectionClass::kBalloon && (x.center_px - c).norm() <= std::max(r, 4.0) &&
          (!best || (x.center_px - c).norm() < (best->center_px - c).norm()))
        best = &x;
    if (!best) continue;
    ++balloon_matched_;
    const double err = 100 * (best->p_C() - p_true).norm() / range;
    balloon_err_[BinOf(balloon_bins_, range)].push_back(err);
    if (range <= 30) balloon_err_30_.push_back(err);
  }
}

// UAVs: the frame's truth and hypotheses into the MOT accumulator; the truth for the overlay.
std::vector<perception::MotObject> PerceptionEval::ScoreUavs(const Frame& f, const Detections& d) {
  std::vector<perception::MotObject> truth, hyps;
  for (const json& u : f.label["uavs"]) {
    const json& b = u["box_xywh_px"];
    const double w = b[2], h = b[3];
    perception::MotObject t;
    t.id = u["id"];
    t.center_px = Vec2(b[0].get<double>() + w / 2, b[1].get<double>() + h / 2);
    t.gate_px = std::max(0.5 * std::hypot(w, h), 4.0);
    t.dont_care = std::max(w, h) < kUavDontCarePx;
    truth.push_back(t);
  }
  for (const Detection& x : d.items)
    if (x.cls == DetectionClass::kUav) hyps.push_back({x.track_id, x.center_px, 0, false});
  mot_.Frame(truth, hyps);
  return truth;
}

// A frame with a mistake, drawn: truth green, detections red, the ball's regions blue.
void PerceptionEval::Overlay(const perception::CameraPipeline& pipe, const Frame& f, const cv::Mat& bgr,
                             const Detections& d, const std::vector<Circle>& truth_ball,
                             const std::vector<perception::MotObject>& truth, bool ball_wrong) {
  ++overlays_;
  cv::Mat img = bgr.clone();
  const auto pt = [](const Vec2& v) { return cv::Point(static_cast<int>(v.x()), static_cast<int>(v.y())); };
  for (const auto& t : truth) cv::circle(img, pt(t.center_px), static_cast<int>(t.gate_px), {0, 255, 0}, 1);
  for (const Circle& c : truth_ball) cv::circle(img, pt(c.c), static_cast<int>(c.r + 3), {0, 255, 0}, 1);
  Annotate(img, d);
  const perception::BallRegions& rg = pipe.ball().regions();
  for (const cv::Rect& r : rg.search) cv::rectangle(img, r, {255, 0, 0}, 1);
  if (!rg.wedge.empty()) cv::polylines(img, rg.wedge, true, {255, 0, 0}, 1);
  if (rg.grab.area() > 0) cv::rectangle(img, rg.grab, {255, 128, 0}, 1);
  std::filesystem::create_directories(o_.overlay);
  cv::imwrite(
      o_.overlay + "/" + std::filesystem::path(f.image).stem().string() + (ball_wrong ? "_ball" : "_uav") + ".png",
      img);
}

json PerceptionEval::Json() const {
  const perception::MotSummary ms = mot_.Summary();
  long truth15 = 0, found15 = 0;
  json by_range = json::array();
  for (size_t i = 0; i + 1 < ball_bins_.size(); ++i) {
    if (ball_bins_[i + 1] <= 15) truth15 += ball_truth_[i], found15 += ball_found_[i];
    by_range.push_back(
        {{"from_m", ball_bins_[i]},
         {"to_m", Num(ball_bins_[i + 1] < 1e8 ? ball_bins_[i + 1] : std::nan(""))},
         {"frames", ball_truth_[i]},
         {"recall", Num(ball_truth_[i] ? static_cast<double>(ball_found_[i]) / static_cast<double>(ball_truth_[i])
                                       : std::nan(""))}});
  }
  json balloon_by_range = json::array();
  for (size_t i = 0; i + 1 < balloon_bins_.size(); ++i)
    balloon_by_range.push_back({{"from_m", balloon_bins_[i]},
                                {"to_m", Num(balloon_bins_[i + 1] < 1e8 ? balloon_bins_[i + 1] : std::nan(""))},
                                {"detections", balloon_err_[i].size()},
                                {"position_error_median_pct", Num(Percentile(balloon_err_[i], 0.5))},
                                {"position_error_p95_pct", Num(Percentile(balloon_err_[i], 0.95))}});
  const auto ratio = [](long a, long b) {
    return b ? json(static_cast<double>(a) / static_cast<double>(b)) : json(nullptr);
  };
  return {
      {"dataset", o_.dataset},
      {"frames", frames_},
      {"uav_detector", o_.uav_detector},
      {"ball",
       {{"recall_15m", ratio(found15, truth15)},
        {"precision", ratio(ball_true_dets_, ball_dets_)},
        {"center_error_median_px", Num(Percentile(centre_err_, 0.5))},
        {"center_error_p95_px", Num(Percentile(centre_err_, 0.95))},
        {"range_error_10m_pct", Num(Percentile(range_err_10_, 0.5))},
        {"range_error_10m_p90_pct", Num(Percentile(range_err_10_, 0.9))},
        {"range_error_15m_pct", Num(Percentile(range_err_15_, 0.5))},
        {"truth_frames_15m", truth15},
        {"detections", ball_dets_},
        {"false_detections", ball_dets_ - ball_true_dets_},
        {"by_range", by_range}}},
      {"balloon",
       {{"position_error_30m_pct", Num(Percentile(balloon_err_30_, 0.5))},
        {"position_error_30m_p90_pct", Num(Percentile(balloon_err_30_, 0.9))},
        {"recall", ratio(balloon_matched_, balloon_truth_)},
        {"by_range", balloon_by_range}}},
      {"uav",
       {{"mota", ms.mota},
        {"idf1", ms.idf1},
        {"id_switches", ms.switches},
        {"id_switches_per_1000_frames", ms.switches_per_1000_frames},
        {"objects", ms.objects},
        {"misses", ms.misses},
        {"false_positives", ms.false_positives}}},
      {"timing_ms",
       {{"ball_search", Num(Percentile(t_search_, 0.5))},
        {"ball_track", Num(Percentile(t_track_, 0.5))},
        {"uav", Num(Percentile(t_uav_, 0.5))},
        {"balloon", Num(Percentile(t_balloon_, 0.5))},
        {"ball_search_p95", Num(Percentile(t_search_, 0.95))},
        {"ball_track_p95", Num(Percentile(t_track_, 0.95))}}},
  };
}

void PerceptionEval::Print(const json& j) const {
  const json& ball = j["ball"];
  std::printf("%ld frames from %s\n", frames_, o_.dataset.c_str());
  std::printf(
      "ball: recall to 15 m %s, precision %s, centre error median %s px (p95 %s), range error to 10 m median %s %% (p90 "
      "%s %%)\n",
      Percent(ball["recall_15m"]).c_str(), Percent(ball["precision"]).c_str(),
      Fixed(Percentile(centre_err_, 0.5), 2).c_str(), Fixed(Percentile(centre_err_, 0.95), 2).c_str(),
      Fixed(Percentile(range_err_10_, 0.5), 1).c_str(), Fixed(Percentile(range_err_10_, 0.9), 1).c_str());
  for (const json& b : ball["by_range"])
    std::printf("  %5.0f-%-5s m: %5ld frames, recall %s\n", b["from_m"].get<double>(),
                b["to_m"].is_null() ? "" : Fixed(b["to_m"].get<double>(), 0).c_str(), b["frames"].get<long>(),
                Percent(b["recall"]).c_str());
  std::printf("balloon: position error to 30 m median %s %% of range (p90 %s %%), recall %s\n",
              Fixed(Percentile(balloon_err_30_, 0.5), 1).c_str(), Fixed(Percentile(balloon_err_30_, 0.9), 1).c_str(),
              Percent(j["balloon"]["recall"]).c_str());
  std::printf(
      "uav: MOTA %s, IDF1 %s, %ld id switches (%s per 1000 frames), %ld misses, %ld false positives of %ld objects\n",
      Fixed(j["uav"]["mota"].get<double>(), 3).c_str(), Fixed(j["uav"]["idf1"].get<double>(), 3).c_str(),
      j["uav"]["id_switches"].get<long>(), Fixed(j["uav"]["id_switches_per_1000_frames"].get<double>(), 2).c_str(),
      j["uav"]["misses"].get<long>(), j["uav"]["false_positives"].get<long>(), j["uav"]["objects"].get<long>());
  std::printf("time per frame (median ms): ball search %s, ball track %s, uav %s, balloon %s\n",
              Fixed(Percentile(t_search_, 0.5), 2).c_str(), Fixed(Percentile(t_track_, 0.5), 2).c_str(),
              Fixed(Percentile(t_uav_, 0.5), 2).c_str(), Fixed(Percentile(t_balloon_, 0.5), 2).c_str());
}

void Eval(const EvalOptions& o) {
  const auto seqs = ReadDataset(o.dataset);
  CheckFramesConsecutive(o.dataset, seqs);
  PerceptionEval eval(o);
  for (const auto& [name, fs] : seqs) eval.Sequence(fs);
  const json j = eval.Json();
  if (o.json_out)
    std::cout << j.dump(2) << "\n";
  else
    eval.Print(j);
}

// --- perception run: the pipeline on a recording ----------------------------------------------

struct RecordingOptions {
  std::string video, calibration, truth, out;
  EvalOptions eval;  // the models and detectors, as eval takes them
};

std::vector<json> ReadTruthLines(const std::string& path) {
  std::vector<json> out;
  if (path.empty()) return out;
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the truth file");
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    try {
      out.push_back(json::parse(line));
    } catch (const json::exception& e) {
      throw InputError(path + ":" + std::to_string(n) + ": " + e.what());
    }
  }
  return out;
}

// A frame's label without truth: the calibration's camera at the origin, time from the frame rate.
json BareLabel(const devices::CameraCalibration& cal, int frame, double fps) {
  const CameraIntrinsics& K = cal.K;
  return {{"uav", "video"},
          {"camera", "hand"},
          {"t", frame / fps},
          {"intrinsics",
           {{"width", K.width}, {"height", K.height}, {"fx", K.fx}, {"fy", K.fy}, {"cx", K.cx}, {"cy", K.cy}}},
          {"X_WC", {{"p", {0, 0, 0}}, {"q_wxyz", {1, 0, 0, 0}}}}};
}

json DetectionsJson(int frame, double t, const Detections& d) {
  json items = json::array();
  for (const Detection& x : d.items)
    items.push_back({{"class", ToString(x.cls)},
                     {"track_id", x.track_id},
                     {"center_px", {x.center_px.x(), x.center_px.y()}},
                     {"box_px", {x.box_px.x(), x.box_px.y()}},
                     {"radius_px", x.radius_px},
                     {"range_m", Num(x.range > 0 ? x.range : std::nan(""))},
                     {"confidence", x.confidence}});
  return {{"frame", frame}, {"t", t}, {"detections", items}};
}

// Each frame of the video through the camera pipeline (undistorted first when the calibration has
// distortion): detections.jsonl and annotated.avi in --out, and with --truth the eval figures
// (eval.json), as `perception eval` gives them for the live frames.
void RunOnRecording(const RecordingOptions& o) {
  const devices::CameraCalibration cal = devices::ReadCalibration(o.calibration);
  cv::VideoCapture cap(o.video);
  if (!cap.isOpened()) throw InputError(o.video + ": OpenCV cannot open the video");
  const double fps = cap.get(cv::CAP_PROP_FPS) > 0 ? cap.get(cv::CAP_PROP_FPS) : 30.0;
  const std::vector<json> truth = ReadTruthLines(o.truth);
  std::filesystem::create_directories(o.out);
  std::ofstream detections(o.out + "/detections.jsonl");
  cv::VideoWriter annotated(o.out + "/annotated.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                            cv::Size(cal.K.width, cal.K.height));
  EvalOptions eo = o.eval;
  eo.dataset = o.video;
  PerceptionEval eval(eo);
  eval.BeginSequence();
  int frames = 0;
  for (cv::Mat bgr; cap.read(bgr); ++frames) {
    if (const std::string e = devices::FrameSizeError(cal, bgr.cols, bgr.rows); !e.empty())
      throw InputError(o.video + ": frame " + std::to_string(frames) + ": " + e);
    if (!truth.empty() && frames >= static_cast<int>(truth.size()))
      throw InputError(o.truth + ": " + std::to_string(truth.size()) + " lines for a video of more frames");
    bgr = devices::UndistortImage(cal, bgr);
    Frame f{truth.empty() ? BareLabel(cal, frames, fps) : truth[static_cast<std::size_t>(frames)],
            o.out + "/frame_" + std::to_string(frames)};
    if (truth.empty()) f.label["ball"] = nullptr;
    const Detections d = truth.empty() ? eval.Detect(f, bgr) : eval.OneFrame(f, bgr);
    detections << DetectionsJson(frames, f.label["t"].get<double>(), d).dump() << "\n";
    Annotate(bgr, d);
    annotated.write(bgr);
  }
  json j = {{"video", o.video}, {"frames", frames}, {"fps", fps}};
  if (!truth.empty()) {
    j["eval"] = eval.Json();
    std::ofstream(o.out + "/eval.json") << j["eval"].dump(2) << "\n";
  }
  std::cout << j.dump(2) << "\n";
}

}  // namespace

void RegisterPerceptionCommands(CLI::App& app) {
  CLI::App* p =
      app.add_subcommand("perception", "Train the colour models and evaluate the camera pipeline on labelled datasets");
  p->require_subcommand(1);
  auto t = std::make_shared<TrainOptions>();
  CLI::App* tc = p->add_subcommand("train-color", "Fit the HSV Gaussian mixtures (EM) of a target and its background");
  tc->add_option("--dataset", t->dataset, "a dataset folder written by `interceptor sim --dataset`")->required();
  tc->add_option("--target", t->target, "ball or balloon")->capture_default_str();
  tc->add_option("--out", t->out, "the model file to write (YAML)")->required();
  tc->add_option("--components", t->target_components, "Gaussians for the target")
      ->capture_default_str()
      ->check(CLI::Range(1, 12));
  tc->add_option("--background-components", t->background_components, "Gaussians for the background")
      ->capture_default_str()
      ->check(CLI::Range(1, 24));
  tc->add_option("--log-prior", t->log_prior, "added to the target's log likelihood (> 0 favours recall)")
      ->capture_default_str();
  tc->add_option("--seed", t->seed, "pixel sampling seed")->capture_default_str();
  tc->callback([t] { TrainColor(*t); });

  auto e = std::make_shared<EvalOptions>();
  CLI::App* ev = p->add_subcommand("eval", "Detector and tracker metrics on a labelled dataset");
  ev->add_option("--dataset", e->dataset, "a dataset folder written by `interceptor sim --dataset`")->required();
  ev->add_option("--ball-model", e->ball_model, "ball colour model (default: the built-in one)");
  ev->add_option("--balloon-model", e->balloon_model, "balloon colour model (default: the built-in one)");
  ev->add_option("--uav-detector", e->uav_detector, "classical or dnn")
      ->capture_default_str()
      ->check(CLI::IsMember({"classical", "dnn"}));
  ev->add_option("--uav-model", e->uav_model, "for dnn: a darknet .cfg (weights beside it) or an .onnx");
  ev->add_flag("--json", e->json_out, "print the metrics as JSON");
  ev->add_option("--overlay", e->overlay,
                 "write the frames with a mistake, truth and detections drawn, to this folder");
  ev->callback([e] { Eval(*e); });

  auto r = std::make_shared<RecordingOptions>();
  CLI::App* rn = p->add_subcommand("run",
                                   "The camera pipeline on a recorded video: detections, an annotated video, "
                                   "and with its truth the eval figures");
  rn->add_option("--video", r->video, "a video file (interceptor sim --record writes UAV_hand.avi)")->required();
  rn->add_option("--calibration", r->calibration, "its camera's calibration (OpenCV's YAML)")->required();
  rn->add_option("--truth", r->truth, "each frame's truth as JSON lines (UAV_hand.truth.jsonl): score the frames");
  rn->add_option("--out", r->out, "folder for detections.jsonl, annotated.avi and eval.json")->required();
  rn->add_option("--uav-detector", r->eval.uav_detector, "classical or dnn")
      ->capture_default_str()
      ->check(CLI::IsMember({"classical", "dnn"}));
  rn->add_option("--uav-model", r->eval.uav_model, "for dnn: a darknet .cfg (weights beside it) or an .onnx");
  rn->callback([r] { RunOnRecording(*r); });
}

}  // namespace interceptor
