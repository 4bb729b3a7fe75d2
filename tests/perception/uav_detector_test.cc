#include "perception/uav_detector.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "synthetic.h"

namespace interceptor::perception {
namespace {

TEST(ClassicalUavDetector, FindsDarkDronesAndNotTheBall) {
  cv::Mat img = testing::Background();
  testing::DrawDrone(img, {300, 150}, 60);
  testing::DrawDrone(img, {900, 300}, 24);
  testing::DrawDisc(img, {300, 300}, 6, testing::kYellow);
  testing::DrawDisc(img, {700, 500}, 12, testing::kGreen);
  ClassicalUavDetector det;
  std::vector<BoxDetection> boxes = det.Detect(img);
  ASSERT_EQ(boxes.size(), 2u);
  std::sort(boxes.begin(), boxes.end(), [](const auto& a, const auto& b) { return a.box.x < b.box.x; });
  EXPECT_NEAR(boxes[0].box.x + boxes[0].box.width / 2, 300, 2);
  EXPECT_NEAR(boxes[0].box.width, 60, 3);
  EXPECT_NEAR(boxes[1].box.x + boxes[1].box.width / 2, 900, 2);
}

TEST(ClassicalUavDetector, AVehiclesSeparatePartsAreOneBox) {
  // A painted frame with dark rotors a few pixels off each end (as an interceptor shows).
  cv::Mat img = testing::Background();
  cv::rectangle(img, cv::Rect(500, 200, 60, 10), cv::Scalar(200, 90, 30), cv::FILLED);  // blue frame
  cv::rectangle(img, cv::Rect(470, 195, 22, 4), testing::kDark, cv::FILLED);
  cv::rectangle(img, cv::Rect(568, 195, 22, 4), testing::kDark, cv::FILLED);
  ClassicalUavDetector det;
  const std::vector<BoxDetection> boxes = det.Detect(img);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_NEAR(boxes[0].box.width, 120, 3);
}

// A tiny YOLO in darknet's format, written by the test: three 2x2 max-pools (a 4x4 grid on a
// 32x32 input), then a 1x1 convolution whose objectness is the red channel (logit 20 R - 10) and
// whose single class is always on, then a [yolo] layer with one 16x16 anchor.
void WriteTinyYolo(const std::string& cfg, const std::string& weights) {
  std::ofstream(cfg) << "[net]\nwidth=32\nheight=32\nchannels=3\n\n"
                        "[maxpool]\nsize=2\nstride=2\n\n[maxpool]\nsize=2\nstride=2\n\n[maxpool]\nsize=2\nstride=2\n\n"
                        "[convolutional]\nfilters=6\nsize=1\nstride=1\npad=0\nactivation=linear\n\n"
                        "[yolo]\nmask=0\nanchors=16,16\nclasses=1\nnum=1\n";
  std::ofstream w(weights, std::ios::binary);
  const std::int32_t major = 0, minor = 2, revision = 0;
  const std::uint64_t seen = 0;
  w.write(reinterpret_cast<const char*>(&major), 4);
  w.write(reinterpret_cast<const char*>(&minor), 4);
  w.write(reinterpret_cast<const char*>(&revision), 4);
  w.write(reinterpret_cast<const char*>(&seen), 8);
  // Biases of the 6 outputs [tx, ty, tw, th, objectness, class], then weights [out][in = R, G, B].
  const float biases[6] = {0, 0, 0, 0, -10, 10};
  w.write(reinterpret_cast<const char*>(biases), sizeof biases);
  float kernel[6][3] = {};
  kernel[4][0] = 20;  // objectness from red (the blob is RGB: swapRB)
  w.write(reinterpret_cast<const char*>(kernel), sizeof kernel);
}

TEST(DnnUavDetector, LoadsATinyDarknetYoloAndDecodesItsBoxes) {
  const auto dir = std::filesystem::temp_directory_path() / "interceptor_tiny_yolo";
  std::filesystem::create_directories(dir);
  const std::string cfg = (dir / "tiny.cfg").string(), weights = (dir / "tiny.weights").string();
  WriteTinyYolo(cfg, weights);
  DnnUavOptions o;
  o.model = cfg;
  o.input_width = o.input_height = 32;
  DnnUavDetector det(o);
  // A red square over grid cell (column 2, row 1) of a 256 x 256 frame: pixels [128, 192) x [64, 128).
  cv::Mat img(256, 256, CV_8UC3, cv::Scalar(0, 0, 0));
  img(cv::Rect(128, 64, 64, 64)).setTo(cv::Scalar(0, 0, 255));
  const std::vector<BoxDetection> boxes = det.Detect(img);
  ASSERT_EQ(boxes.size(), 1u);
  // The cell's centre (tx = ty = 0 -> sigmoid 0.5), the anchor's size (16 of 32: half the frame).
  EXPECT_NEAR(boxes[0].box.x + boxes[0].box.width / 2, 160, 1);
  EXPECT_NEAR(boxes[0].box.y + boxes[0].box.height / 2, 96, 1);
  EXPECT_NEAR(boxes[0].box.width, 128, 1);
  EXPECT_GT(boxes[0].score, 0.99);
  std::filesystem::remove_all(dir);
}

TEST(DnnUavDetector, NamesAMissingModel) {
  DnnUavOptions o;
  o.model = "/nonexistent/yolov3-tiny.cfg";
  EXPECT_THROW(DnnUavDetector{o}, InputError);
}

TEST(DecodeYolo, NonMaximumSuppressionKeepsTheBestOfOverlappingBoxes) {
  // Three rows in the YOLOv5 layout (input pixels, score = objectness x class): two overlapping.
  cv::Mat out = (cv::Mat_<float>(3, 6) << 100, 100, 40, 40, 0.9f, 1.0f,  //
                 104, 102, 40, 40, 0.8f, 1.0f,                           //
                 300, 200, 30, 30, 0.7f, 1.0f);
  DnnUavOptions o;
  o.output = YoloOutput::kYoloV5;
  o.input_width = o.input_height = 416;
  const std::vector<BoxDetection> boxes = DecodeYolo({out}, cv::Size(832, 832), o);
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_NEAR(boxes[0].score, 0.9, 1e-6);
  EXPECT_NEAR(boxes[0].box.x, 2 * (100 - 20), 1e-6);  // scaled from the 416 input to the 832 frame
}

}  // namespace
}  // namespace interceptor::perception
