// A camera read through OpenCV's VideoCapture, as a companion computer reads its cameras: a V4L2
// device (/dev/video0), a GStreamer pipeline (any text with " ! "), an RTSP URL or a video file.
// A reader thread takes every frame as it arrives, with the wall time it arrived, into a bounded
// queue; the agent takes them from there by capture time.
//
// A frame's capture time is the stamp the camera embedded in it (core/frame_stamp.h: the
// simulator's streamed cameras stamp theirs); a frame without one was captured, as far as anyone
// can tell, when it arrived. Nothing is silently reused or lost: a frame missing from the stamps'
// sequence is counted dropped, one overwritten in a full queue overrun, one passed over for a
// newer frame skipped, a wanted capture time that never came missed. Keep-alive frames (the
// sender is up, nothing captured yet) say the source is ready and are not kept.
// Guarded by tests/devices/video_source_test.cc (a simulated camera's stream on loopback).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace interceptor::devices {

struct CapturedFrame {
  cv::Mat bgr;
  double t_capture_s = 0;                 // the stamp's, else the arrival on the wall clock
  std::optional<std::uint32_t> sequence;  // the stamp's
  double latency_s = 0;                   // arrival less the stamp's emission (wall clock; 0 unstamped)
};

struct VideoSourceCounts {
  long frames = 0;     // arrived
  long unstamped = 0;  // arrived without a stamp
  long dropped = 0;    // missing from the stamps' sequence
  long overrun = 0;    // overwritten in the full queue before anyone took them
  long skipped = 0;    // passed over: older than the capture time asked for
  long missed = 0;     // capture times asked for that never came
  long waited = 0;     // asked for before they had arrived
};

// Which of OpenCV's back-ends a source names.
enum class SourceKind { kV4l2, kGstreamer, kRtsp, kFile };
SourceKind ClassifySource(const std::string& source);
const char* ToString(SourceKind k);

class VideoSource {
 public:
  static constexpr std::size_t kQueueFrames = 8;

  explicit VideoSource(std::string source);
  ~VideoSource();
  VideoSource(const VideoSource&) = delete;
  VideoSource& operator=(const VideoSource&) = delete;

  // Starts the reader: it opens the source (trying again every 0.1 s while it will not: a stream
  // whose sender is not up yet; VideoCapture opens on the source's first frame), then reads.
  void Start();
  // Whether a frame (a keep-alive one too) has arrived within timeout_s of asking.
  bool WaitReady(double timeout_s);

  // The frame captured at t_capture_s (to 1 us), waiting up to timeout_s for it; older frames are
  // skipped. None when a later frame came first or nothing came in time (missed). An unstamped
  // source gives its oldest waiting frame.
  std::optional<CapturedFrame> Take(double t_capture_s, double timeout_s);

  const std::string& source() const { return source_; }
  SourceKind kind() const { return kind_; }
  VideoSourceCounts counts() const;
  std::vector<double> latencies_s() const;  // every stamped frame's, in arrival order
  bool ended() const;                       // the source ended (end of file, the sender gone)

 private:
  // What the reader thread shares with its owner; the thread holds it too, so that a source that
  // never ends (a live camera) may be left to its thread when the owner goes.
  struct Shared {
    cv::VideoCapture capture;
    std::mutex mutex;
    std::condition_variable arrived;
    std::deque<CapturedFrame> queue;
    VideoSourceCounts counts;
    std::vector<double> latencies_s;
    std::optional<std::uint32_t> last_sequence;
    bool stop = false, ended = false, ready = false;
  };
  static void ReadLoop(const std::shared_ptr<Shared>& sh, const std::string& source, int api);

  std::string source_;
  SourceKind kind_;
  std::shared_ptr<Shared> sh_ = std::make_shared<Shared>();
  std::thread reader_;
};

}  // namespace interceptor::devices
