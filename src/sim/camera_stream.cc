#include "sim/camera_stream.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "core/frame_stamp.h"

namespace interceptor::sim {

std::string CameraStreamSink(int port) {
  return "appsrc ! videoconvert ! video/x-raw,format=BGR ! matroskamux streamable=true ! tcpserversink "
         "host=127.0.0.1 port=" +
         std::to_string(port) + " sync=false";
}

std::string CameraStreamSource(int port) {
  return "tcpclientsrc host=127.0.0.1 port=" + std::to_string(port) +
         " ! matroskademux ! videoconvert ! video/x-raw,format=BGR ! appsink sync=false";
}

CameraStream::CameraStream(const std::string& pipeline, int width, int height, double rate_hz) : size_(width, height) {
  if (!writer_.open(pipeline, cv::CAP_GSTREAMER, 0, rate_hz, size_, true))
    throw std::runtime_error("the camera stream would not open (GStreamer: " + pipeline +
                             "; are gstreamer1.0-plugins-good and the port free?)");
}

void CameraStream::Write(const cv::Mat& bgr, double t_capture_s) {
  const auto t0 = std::chrono::steady_clock::now();
  if (bgr.type() != CV_8UC3 || bgr.cols <= 0 || bgr.rows <= 0 || size_.width % bgr.cols != 0 ||
      size_.height % bgr.rows != 0 || size_.width / bgr.cols != size_.height / bgr.rows)
    throw std::invalid_argument("camera stream: a " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                                " frame for a " + std::to_string(size_.width) + "x" + std::to_string(size_.height) +
                                " camera");
  if (bgr.size() == size_)
    bgr.copyTo(full_);
  else
    cv::resize(bgr, full_, size_, 0, 0, cv::INTER_NEAREST);
  WriteFrameStamp(full_.ptr<std::uint8_t>(0), full_.step[0],
                  {sequence_++, std::llround(t_capture_s * 1e6), WallClockMicros()});
  writer_.write(full_);
  ++frames_;
  write_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void CameraStream::WriteKeepAlive() {
  full_.create(size_, CV_8UC3);
  full_.setTo(cv::Scalar::all(0));
  WriteFrameStamp(full_.ptr<std::uint8_t>(0), full_.step[0], {kKeepAliveSequence, 0, WallClockMicros()});
  writer_.write(full_);
}

}  // namespace interceptor::sim
