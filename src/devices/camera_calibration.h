// A real camera's calibration: its intrinsics and lens distortion, in OpenCV's own file format,
// made from chessboard images by OpenCV's calibration (no maths of ours), and used to undistort
// a detection's pixel before it becomes a ray.
//
// The file is a cv::FileStorage YAML document with the keys OpenCV's calibration sample writes
// (samples/cpp/calibration.cpp): image_width, image_height, camera_matrix (3x3),
// distortion_coefficients (5x1: k1 k2 p1 p2 k3), avg_reprojection_error [px]. Guarded by
// camera_calibration_test.cc (a round trip, synthetic chessboard views with a known camera, and
// the refusals).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera_model.h"

namespace interceptor::devices {

struct CameraCalibration {
  CameraIntrinsics K;                  // the image size and the pinhole
  std::array<double, 5> distortion{};  // k1 k2 p1 p2 k3 (OpenCV's plumb-bob model)
  double reprojection_error_px = 0;    // RMS over the calibration's views
};

// Reads or writes the file; Read throws InputError naming the file and what is wrong with it.
CameraCalibration ReadCalibration(const std::string& path);
void WriteCalibration(const std::string& path, const CameraCalibration& c);

// "" when a frame of width x height is the calibration's size, else why not (the calibration holds
// for that size only).
std::string FrameSizeError(const CameraCalibration& c, int width, int height);

// The ideal (distortion-free) pixel of a measured one: what the pinhole model's rays expect.
Vec2 UndistortPixel(const CameraCalibration& c, const Vec2& uv);
// A whole frame undistorted to the calibration's pinhole (cv::undistort); the frame itself when
// the calibration has no distortion.
cv::Mat UndistortImage(const CameraCalibration& c, const cv::Mat& bgr);

// A chessboard's inner corners (columns x rows) and the side of its squares.
struct Chessboard {
  int columns = 9, rows = 6;
  double square_m = 0.025;  // [m]
};
// Parses "9x6".
Chessboard ParseBoard(const std::string& columns_x_rows, double square_m);

// Why the calibration stopped, and with what.
enum class CalibrationOutcome { kCalibrated, kTooFewViews, kMixedSizes };
const char* ToString(CalibrationOutcome o);

struct CalibrationResult {
  CalibrationOutcome outcome = CalibrationOutcome::kTooFewViews;
  CameraCalibration calibration;
  std::vector<std::string> used;     // the images whose board was found
  std::vector<std::string> skipped;  // no board found, or unreadable
};

inline constexpr int kMinCalibrationViews = 5;

// OpenCV's chessboard calibration over every image in `dir` (png, jpg, bmp), in name order:
// cv::findChessboardCorners, cv::cornerSubPix, cv::calibrateCamera.
CalibrationResult CalibrateFromImages(const std::string& dir, const Chessboard& board);

}  // namespace interceptor::devices
