#include "devices/camera_calibration.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace interceptor::devices {

namespace {

cv::Mat CameraMatrix(const CameraIntrinsics& K) {
  return (cv::Mat_<double>(3, 3) << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
}

cv::Mat DistortionVector(const CameraCalibration& c) {
  cv::Mat d(5, 1, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = c.distortion[static_cast<std::size_t>(i)];
  return d;
}

bool IsImage(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp";
}

// The board's inner corners in its own plane (z = 0), row by row, as findChessboardCorners orders them.
std::vector<cv::Point3f> BoardCorners(const Chessboard& b) {
  std::vector<cv::Point3f> out;
  for (int r = 0; r < b.rows; ++r)
    for (int c = 0; c < b.columns; ++c)
      out.emplace_back(static_cast<float>(c * b.square_m), static_cast<float>(r * b.square_m), 0.0f);
  return out;
}

// The corners of one image, refined to a tenth of a pixel; empty when the board is not found.
std::vector<cv::Point2f> FindCorners(const cv::Mat& gray, const Chessboard& b) {
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(gray, cv::Size(b.columns, b.rows), corners, flags)) return {};
  cv::cornerSubPix(gray, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
  return corners;
}

}  // namespace

CameraCalibration ReadCalibration(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": no such calibration file");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": not a calibration file (" + e.what() + ")");
  }
  if (!fs.isOpened()) throw InputError(path + ": cannot read the calibration file");
  CameraCalibration c;
  cv::Mat K, d;
  fs["image_width"] >> c.K.width;
  fs["image_height"] >> c.K.height;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> d;
  if (!fs["avg_reprojection_error"].empty()) fs["avg_reprojection_error"] >> c.reprojection_error_px;
  if (c.K.width <= 0 || c.K.height <= 0) throw InputError(path + ": image_width and image_height must be positive");
  if (K.rows != 3 || K.cols != 3 || K.type() != CV_64F)
    throw InputError(path + ": camera_matrix must be a 3x3 matrix of doubles");
  if (d.total() < 4 || d.total() > 5 || d.type() != CV_64F)
    throw InputError(path + ": distortion_coefficients must be 4 or 5 doubles (k1 k2 p1 p2 [k3])");
  c.K.fx = K.at<double>(0, 0), c.K.fy = K.at<double>(1, 1), c.K.cx = K.at<double>(0, 2), c.K.cy = K.at<double>(1, 2);
  if (!(c.K.fx > 0) || !(c.K.fy > 0)) throw InputError(path + ": the focal lengths must be positive");
  for (std::size_t i = 0; i < d.total(); ++i) c.distortion[i] = d.at<double>(static_cast<int>(i));
  return c;
}

void WriteCalibration(const std::string& path, const CameraCalibration& c) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw IoError(path + ": cannot write the calibration file");
  fs << "image_width" << c.K.width << "image_height" << c.K.height;
  fs << "camera_matrix" << CameraMatrix(c.K) << "distortion_coefficients" << DistortionVector(c);
  fs << "avg_reprojection_error" << c.reprojection_error_px;
}

std::string FrameSizeError(const CameraCalibration& c, int width, int height) {
  if (width == c.K.width && height == c.K.height) return "";
  return "a " + std::to_string(width) + "x" + std::to_string(height) + " frame from a camera calibrated at " +
         std::to_string(c.K.width) + "x" + std::to_string(c.K.height) +
         " (calibrate it at the size it streams, or set its mode to the calibration's)";
}

Vec2 UndistortPixel(const CameraCalibration& c, const Vec2& uv) {
  const std::vector<cv::Point2d> in{{uv.x(), uv.y()}};
  std::vector<cv::Point2d> out;
  const cv::Mat K = CameraMatrix(c.K);
  cv::undistortPoints(in, out, K, DistortionVector(c), cv::noArray(), K);
  return {out[0].x, out[0].y};
}

cv::Mat UndistortImage(const CameraCalibration& c, const cv::Mat& bgr) {
  if (std::all_of(c.distortion.begin(), c.distortion.end(), [](double k) { return k == 0; })) return bgr;
  cv::Mat ideal;
  cv::undistort(bgr, ideal, CameraMatrix(c.K), DistortionVector(c));
  return ideal;
}

Chessboard ParseBoard(const std::string& s, double square_m) {
  Chessboard b;
  b.square_m = square_m;
  const auto x = s.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t used = 0;
    b.columns = std::stoi(s.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("columns");
    b.rows = std::stoi(s.substr(x + 1), &used);
    if (used != s.size() - x - 1) throw std::invalid_argument("rows");
  } catch (const std::exception&) {
    throw InputError("--board " + s + ": give the inner corners as COLUMNSxROWS, e.g. 9x6");
  }
  if (b.columns < 3 || b.rows < 3) throw InputError("--board " + s + ": at least 3x3 inner corners");
  if (!(square_m > 0)) throw InputError("--square-m must be positive");
  return b;
}

const char* ToString(CalibrationOutcome o) {
  switch (o) {
    case CalibrationOutcome::kCalibrated: return "calibrated";
    case CalibrationOutcome::kTooFewViews: return "too_few_views";
    case CalibrationOutcome::kMixedSizes: return "mixed_sizes";
  }
  return "?";
}

CalibrationResult CalibrateFromImages(const std::string& dir, const Chessboard& board) {
  if (!std::filesystem::is_directory(dir)) throw InputError("--images " + dir + ": no such folder");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && IsImage(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  CalibrationResult r;
  std::vector<std::vector<cv::Point2f>> image_points;
  cv::Size size;
  for (const auto& f : files) {
    const cv::Mat gray = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
    std::vector<cv::Point2f> corners = gray.empty() ? std::vector<cv::Point2f>{} : FindCorners(gray, board);
    if (corners.empty()) {
      r.skipped.push_back(f.filename().string());
      continue;
    }
    if (!image_points.empty() && gray.size() != size) {
      r.outcome = CalibrationOutcome::kMixedSizes;
      r.skipped.push_back(f.filename().string());
      return r;
    }
    size = gray.size();
    image_points.push_back(std::move(corners));
    r.used.push_back(f.filename().string());
  }
  if (static_cast<int>(image_points.size()) < kMinCalibrationViews) return r;
  const std::vector<std::vector<cv::Point3f>> object_points(image_points.size(), BoardCorners(board));
  cv::Mat K, d;
  std::vector<cv::Mat> rvecs, tvecs;
  r.calibration.reprojection_error_px = cv::calibrateCamera(object_points, image_points, size, K, d, rvecs, tvecs);
  r.calibration.K.width = size.width, r.calibration.K.height = size.height;
  r.calibration.K.fx = K.at<double>(0, 0), r.calibration.K.fy = K.at<double>(1, 1);
  r.calibration.K.cx = K.at<double>(0, 2), r.calibration.K.cy = K.at<double>(1, 2);
  for (std::size_t i = 0; i < 5 && i < d.total(); ++i) r.calibration.distortion[i] = d.at<double>(static_cast<int>(i));
  r.outcome = CalibrationOutcome::kCalibrated;
  return r;
}

}  // namespace interceptor::devices
