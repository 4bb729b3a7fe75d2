// A camera's calibration (devices/camera_calibration.h): OpenCV's chessboard calibration recovers
// a known camera from synthetic views of a board, the file round-trips in OpenCV's format, a
// detection's pixel is undistorted, and bad files, boards and frame sizes are refused.
#include "devices/camera_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace interceptor::devices {
namespace {

CameraCalibration Truth() {
  CameraCalibration c;
  c.K.width = 640, c.K.height = 480;
  c.K.fx = 510, c.K.fy = 505, c.K.cx = 322, c.K.cy = 238;
  c.distortion = {-0.12, 0.03, 0, 0, 0};
  return c;
}

// One view of the board (its inner corners `b`, one square of white margin) through camera `c`,
// drawn 4x finer and averaged down so that its edges fall between pixels as a lens's would.
cv::Mat View(const CameraCalibration& c, const Chessboard& b, const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  constexpr int kFine = 4;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << c.K.fx * kFine, 0, c.K.cx * kFine + 1.5, 0, c.K.fy * kFine,
                     c.K.cy * kFine + 1.5, 0, 0, 1);
  const cv::Mat d(std::vector<double>(c.distortion.begin(), c.distortion.end()), true);
  cv::Mat fine(c.K.height * kFine, c.K.width * kFine, CV_8UC1, cv::Scalar(110));
  const auto quad = [&](double x0, double y0, double x1, double y1, int shade) {
    // Each side in 8 pieces, so that the lens bends it.
    std::vector<cv::Point3d> edge;
    for (int i = 0; i < 8; ++i) edge.emplace_back(x0 + (x1 - x0) * i / 8.0, y0, 0);
    for (int i = 0; i < 8; ++i) edge.emplace_back(x1, y0 + (y1 - y0) * i / 8.0, 0);
    for (int i = 0; i < 8; ++i) edge.emplace_back(x1 - (x1 - x0) * i / 8.0, y1, 0);
    for (int i = 0; i < 8; ++i) edge.emplace_back(x0, y1 - (y1 - y0) * i / 8.0, 0);
    std::vector<cv::Point2d> px;
    cv::projectPoints(edge, rvec, tvec, K, d, px);
    std::vector<cv::Point> poly;
    for (const auto& p : px) poly.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
    cv::fillPoly(fine, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(shade), cv::LINE_8);
  };
  const double s = b.square_m;
  quad(-2 * s, -2 * s, (b.columns + 1) * s, (b.rows + 1) * s, 245);
  for (int r = -1; r < b.rows; ++r)
    for (int col = -1; col < b.columns; ++col)
      if ((r + col) % 2 == 0) quad(col * s, r * s, (col + 1) * s, (r + 1) * s, 15);
  cv::Mat out;
  cv::resize(fine, out, cv::Size(c.K.width, c.K.height), 0, 0, cv::INTER_AREA);
  return out;
}

class CalibrationFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           (std::string("calib_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::filesystem::path dir_;
};

TEST_F(CalibrationFiles, OpenCvsCalibrationRecoversAKnownCameraFromViewsOfABoard) {
  const CameraCalibration truth = Truth();
  const Chessboard board{9, 6, 0.025};
  for (int k = 0; k < 12; ++k) {
    const cv::Vec3d rvec(0.35 * std::sin(1.7 * k), 0.35 * std::cos(1.3 * k), 0.15 * std::sin(0.9 * k));
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    const cv::Vec3d centre(4 * board.square_m, 2.5 * board.square_m, 0);
    const cv::Vec3d tvec = -(R * centre) + cv::Vec3d(0.03 * std::sin(k), 0.02 * std::cos(2 * k), 0.40 + 0.04 * (k % 3));
    cv::imwrite((dir_ / (std::string("view") + std::to_string(100 + k) + ".png")).string(),
                View(truth, board, rvec, tvec));
  }
  std::ofstream(dir_ / "notes.txt") << "not an image";
  cv::imwrite((dir_ / "blank.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));

  const CalibrationResult r = CalibrateFromImages(dir_.string(), board);
  ASSERT_EQ(r.outcome, CalibrationOutcome::kCalibrated);
  EXPECT_EQ(r.used.size(), 12u);
  EXPECT_EQ(r.skipped, std::vector<std::string>{"blank.png"});
  const CameraCalibration& c = r.calibration;
  EXPECT_EQ(c.K.width, 640);
  EXPECT_EQ(c.K.height, 480);
  EXPECT_NEAR(c.K.fx, truth.K.fx, 0.005 * truth.K.fx);
  EXPECT_NEAR(c.K.fy, truth.K.fy, 0.005 * truth.K.fy);
  EXPECT_NEAR(c.K.cx, truth.K.cx, 2.0);
  EXPECT_NEAR(c.K.cy, truth.K.cy, 2.0);
  EXPECT_NEAR(c.distortion[0], truth.distortion[0], 0.02);
  EXPECT_LT(c.reprojection_error_px, 0.3);
  // Written and read back as OpenCV writes it.
  const std::string file = (dir_ / "hand.yaml").string();
  WriteCalibration(file, c);
  const CameraCalibration back = ReadCalibration(file);
  EXPECT_DOUBLE_EQ(back.K.fx, c.K.fx);
  EXPECT_DOUBLE_EQ(back.K.cy, c.K.cy);
  EXPECT_DOUBLE_EQ(back.distortion[1], c.distortion[1]);
  EXPECT_DOUBLE_EQ(back.reprojection_error_px, c.reprojection_error_px);
  cv::FileStorage fs(file, cv::FileStorage::READ);
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 640);
}

TEST_F(CalibrationFiles, TooFewViewsSayWhyNothingWasCalibrated) {
  const CameraCalibration truth = Truth();
  const Chessboard board{9, 6, 0.025};
  for (int k = 0; k < kMinCalibrationViews - 1; ++k)
    cv::imwrite((dir_ / (std::string("v") + std::to_string(k) + ".png")).string(),
                View(truth, board, cv::Vec3d(0.1 * k, 0.2, 0), cv::Vec3d(-0.1, -0.06, 0.45)));
  const CalibrationResult r = CalibrateFromImages(dir_.string(), board);
  EXPECT_EQ(r.outcome, CalibrationOutcome::kTooFewViews);
  EXPECT_EQ(r.used.size(), static_cast<std::size_t>(kMinCalibrationViews - 1));
  EXPECT_THROW(CalibrateFromImages((dir_ / "none").string(), board), InputError);
}

TEST(CameraCalibration, AMeasuredPixelIsUndistortedToThePinholesPixel) {
  const CameraCalibration c = Truth();
  const cv::Mat K = (cv::Mat_<double>(3, 3) << c.K.fx, 0, c.K.cx, 0, c.K.fy, c.K.cy, 0, 0, 1);
  const cv::Mat d(std::vector<double>(c.distortion.begin(), c.distortion.end()), true);
  for (const cv::Point3d p : {cv::Point3d(0.3, -0.2, 1.0), cv::Point3d(-0.5, 0.35, 1.0), cv::Point3d(0, 0, 1)}) {
    std::vector<cv::Point2d> measured;
    cv::projectPoints(std::vector<cv::Point3d>{p}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d, measured);
    const Vec2 ideal = UndistortPixel(c, {measured[0].x, measured[0].y});
    EXPECT_NEAR(ideal.x(), c.K.cx + c.K.fx * p.x / p.z, 0.05);
    EXPECT_NEAR(ideal.y(), c.K.cy + c.K.fy * p.y / p.z, 0.05);
  }
}

TEST(CameraCalibration, AFrameOfAnotherSizeIsAnError) {
  const CameraCalibration c = Truth();
  EXPECT_EQ(FrameSizeError(c, 640, 480), "");
  EXPECT_NE(FrameSizeError(c, 1280, 720).find("a 1280x720 frame from a camera calibrated at 640x480"),
            std::string::npos);
}

TEST_F(CalibrationFiles, ABadFileOrBoardIsRefusedWithWhy) {
  const std::string bad = (dir_ / "bad.yaml").string();
  std::ofstream(bad) << "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n";
  try {
    ReadCalibration(bad);
    ADD_FAILURE() << "read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix must be a 3x3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadCalibration((dir_ / "missing.yaml").string()), InputError);
  EXPECT_EQ(ParseBoard("9x6", 0.03).columns, 9);
  EXPECT_EQ(ParseBoard("9x6", 0.03).rows, 6);
  EXPECT_THROW(ParseBoard("9by6", 0.03), InputError);
  EXPECT_THROW(ParseBoard("2x6", 0.03), InputError);
  EXPECT_THROW(ParseBoard("9x6", 0), InputError);
}

}  // namespace
}  // namespace interceptor::devices
