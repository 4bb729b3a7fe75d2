// A simulated camera served as a real one is: a stream of 8-bit BGR frames of the camera's own
// size through a GStreamer pipeline (OpenCV's VideoWriter), each frame stamped with its sequence
// number and capture time (core/frame_stamp.h), for an agent to open with OpenCV's VideoCapture
// as it would open a real camera (devices/video_source.h).
//
// The default transport is raw frames in a streamable Matroska container over TCP on loopback
// (gstreamer1.0-plugins-good's matroskamux; tcpserversink from plugins-base): lossless, so the
// stamp and every pixel arrive as written. A frame rendered binned (factor b) is scaled back to
// the camera's size by pixel replication, so that binning it again by b gives the rendered frame
// exactly. Guarded by tests/devices/video_source_test.cc.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace interceptor::sim {

// The sending and the receiving pipeline of a camera streamed on 127.0.0.1:port.
std::string CameraStreamSink(int port);
std::string CameraStreamSource(int port);

class CameraStream {
 public:
  // Opens `pipeline` (an appsrc first) for frames of width x height; throws std::runtime_error
  // when GStreamer will not open it (a missing plug-in, a port in use).
  CameraStream(const std::string& pipeline, int width, int height, double rate_hz);

  // Writes the frame, stamped: `bgr` of the camera's size, or of it divided by a whole factor.
  // Throws std::invalid_argument for any other size.
  void Write(const cv::Mat& bgr, double t_capture_s);

  // A keep-alive frame (black, kKeepAliveSequence): the stream is up, for receivers to connect
  // to before the first capture (a receiver's VideoCapture opens on its first frame).
  void WriteKeepAlive();

  long frames() const { return frames_; }
  double write_s() const { return write_s_; }  // wall time spent writing

 private:
  cv::VideoWriter writer_;
  cv::Size size_;
  cv::Mat full_;
  std::uint32_t sequence_ = 0;
  long frames_ = 0;
  double write_s_ = 0;
};

}  // namespace interceptor::sim
