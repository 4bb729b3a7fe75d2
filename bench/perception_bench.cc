// The camera pipeline's hot paths on one core, on a synthetic 1280 x 720 frame (the hand
// camera's): the colour table, the ball pipeline in its search and track phases, the UAV
// detector, the balloon detector, the tracker and the assignment.
#include <benchmark/benchmark.h>

#include <random>

#include "perception/assignment.h"
#include "perception/ball_detector.h"
#include "perception/balloon_detector.h"
#include "perception/box_tracker.h"
#include "perception/pipeline.h"
#include "perception/uav_detector.h"
#include "synthetic.h"

namespace interceptor::perception {
namespace {

const CameraIntrinsics kK = CameraIntrinsics::FromHorizontalFov(1280, 720, 70 * std::numbers::pi / 180);

// A drone 10 m away with its ball, two balloons and another vehicle.
cv::Mat Frame(double dx = 0) {
  cv::Mat img = testing::Background();
  const double r = kK.fx * 0.05 / 10, w = kK.fx * 0.5 / 10, L = kK.fx * 1.45 / 10;
  testing::DrawDrone(img, {500 + dx, 200}, w);
  testing::DrawDisc(img, {500 + dx, 200 + L}, r, testing::kYellow);
  testing::DrawDrone(img, {1000, 250}, 80);
  testing::DrawDisc(img, {300, 500}, 12, testing::kGreen);
  testing::DrawDisc(img, {800, 560}, 8, testing::kGreen);
  return img;
}

const ColorModel& BallModel() {
  static const ColorModel m = testing::BallModel();
  return m;
}

void BM_ColorTable_FullFrame(benchmark::State& state) {
  const cv::Mat img = Frame();
  cv::Mat mask;
  for (auto _ : state) {
    BallModel().Classify(img, cv::Rect(0, 0, img.cols, img.rows), mask);
    benchmark::DoNotOptimize(mask.data);
  }
}
BENCHMARK(BM_ColorTable_FullFrame)->Unit(benchmark::kMillisecond);

std::vector<UavBox> Uavs(double dx) {
  const double w = kK.fx * 0.5 / 10;
  return {{1, cv::Rect2d(500 + dx - w / 2, 200 - w / 8, w, w / 4), Vec2(180, 0)},
          {2, cv::Rect2d(960, 240, 80, 20), Vec2::Zero()}};
}

// The search phase as the pipeline runs it: the grey frame for the flow, the regions under each
// UAV, the contours, their scores and the flow check.
void BM_BallPipeline_Search(benchmark::State& state) {
  BallDetector det({}, BallModel());
  const cv::Mat a = Frame(0), b = Frame(6);
  cv::Mat gray;
  cv::cvtColor(a, gray, cv::COLOR_BGR2GRAY);
  det.Update(a, gray, Uavs(0), kK, 1.0 / 30);  // the previous frame
  for (auto _ : state) {
    det.Reset();
    cv::cvtColor(b, gray, cv::COLOR_BGR2GRAY);
    auto d = det.Update(b, gray, Uavs(6), kK, 1.0 / 30);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_BallPipeline_Search)->Unit(benchmark::kMillisecond);

// The track phase: the region of interest (the wedge) is known from the last frame.
void BM_BallPipeline_Track(benchmark::State& state) {
  BallDetector det({}, BallModel());
  const cv::Mat a = Frame(0);
  cv::Mat gray;
  cv::cvtColor(a, gray, cv::COLOR_BGR2GRAY);
  det.Update(a, gray, Uavs(0), kK, 1.0 / 30);
  det.Update(a, gray, Uavs(0), kK, 1.0 / 30);
  if (det.phase() != BallPhase::kTrack) state.SkipWithError("the ball was not found");
  const cv::Mat none;
  for (auto _ : state) {
    auto d = det.Update(a, none, Uavs(0), kK, 1.0 / 30);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_BallPipeline_Track)->Unit(benchmark::kMillisecond);

void BM_UavDetector_Classical(benchmark::State& state) {
  const cv::Mat img = Frame();
  ClassicalUavDetector det;
  for (auto _ : state) {
    auto boxes = det.Detect(img);
    benchmark::DoNotOptimize(boxes);
  }
}
BENCHMARK(BM_UavDetector_Classical)->Unit(benchmark::kMillisecond);

void BM_BalloonDetector(benchmark::State& state) {
  static const ColorModel model = testing::BalloonModel();
  const cv::Mat img = Frame();
  BalloonDetector det({}, model);
  for (auto _ : state) {
    auto d = det.Update(img, kK, 1.0 / 30);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_BalloonDetector)->Unit(benchmark::kMillisecond);

// One tracker update with 10 tracks and 10 detections (moved a little).
void BM_BoxTracker_Update_10Tracks(benchmark::State& state) {
  std::vector<BoxMeasurement> dets;
  for (int i = 0; i < 10; ++i) dets.push_back({Vec2(60.0 + 110 * i, 100 + 40 * (i % 3)), Vec2(40, 12), 1});
  BoxTracker t;
  for (int k = 0; k < 5; ++k) t.Update(dets, 1.0 / 30);
  int k = 0;
  for (auto _ : state) {
    for (auto& d : dets) d.center_px.x() += (++k % 2 ? 1 : -1);
    benchmark::DoNotOptimize(t.Update(dets, 1.0 / 30).data());
  }
}
BENCHMARK(BM_BoxTracker_Update_10Tracks)->Unit(benchmark::kMicrosecond);

void BM_Assignment_10x10(benchmark::State& state) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 100);
  std::vector<double> c(100);
  for (double& x : c) x = u(rng);
  for (auto _ : state) benchmark::DoNotOptimize(SolveAssignment(c, 10, 10));
}
BENCHMARK(BM_Assignment_10x10)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace interceptor::perception
