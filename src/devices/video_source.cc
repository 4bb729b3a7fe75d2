#include "devices/video_source.h"

#include <chrono>
#include <cmath>

#include "core/frame_stamp.h"

namespace interceptor::devices {

SourceKind ClassifySource(const std::string& source) {
  if (source.find(" ! ") != std::string::npos) return SourceKind::kGstreamer;
  if (source.rfind("rtsp://", 0) == 0) return SourceKind::kRtsp;
  if (source.rfind("/dev/video", 0) == 0) return SourceKind::kV4l2;
  return SourceKind::kFile;
}

const char* ToString(SourceKind k) {
  switch (k) {
    case SourceKind::kV4l2: return "v4l2";
    case SourceKind::kGstreamer: return "gstreamer";
    case SourceKind::kRtsp: return "rtsp";
    case SourceKind::kFile: return "file";
  }
  return "?";
}

namespace {
int ApiOf(SourceKind k) {
  switch (k) {
    case SourceKind::kV4l2: return cv::CAP_V4L2;
    case SourceKind::kGstreamer: return cv::CAP_GSTREAMER;
    case SourceKind::kRtsp:
    case SourceKind::kFile: return cv::CAP_FFMPEG;  // a file too: CAP_ANY's probing of USB cameras leaks in libusb
  }
  return cv::CAP_FFMPEG;
}
double WallSeconds() { return static_cast<double>(WallClockMicros()) * 1e-6; }
constexpr double kCaptureTolerance_s = 1e-6;  // stamps are whole microseconds
}  // namespace

VideoSource::VideoSource(std::string source) : source_(std::move(source)), kind_(ClassifySource(source_)) {}

VideoSource::~VideoSource() {
  if (!reader_.joinable()) return;
  std::unique_lock<std::mutex> lock(sh_->mutex);
  sh_->stop = true;
  // The reader ends with its next frame or the source's end; a source that gives neither within
  // a second keeps its thread (which holds what it reads into) until the process ends.
  const bool ended = sh_->arrived.wait_for(lock, std::chrono::seconds(1), [&] { return sh_->ended; });
  lock.unlock();
  if (ended)
    reader_.join();
  else
    reader_.detach();
}

void VideoSource::Start() {
  reader_ = std::thread([sh = sh_, source = source_, api = ApiOf(kind_)] { ReadLoop(sh, source, api); });
}

bool VideoSource::WaitReady(double timeout_s) {
  std::unique_lock<std::mutex> lock(sh_->mutex);
  return sh_->arrived.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return sh_->ready; });
}

void VideoSource::ReadLoop(const std::shared_ptr<Shared>& sh, const std::string& source, int api) {
  const auto stopping = [&] {
    std::lock_guard<std::mutex> lock(sh->mutex);
    return sh->stop;
  };
  while (!sh->capture.open(source, api)) {
    if (stopping()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (;;) {
    CapturedFrame f;
    const bool ok = sh->capture.isOpened() && sh->capture.read(f.bgr);
    const double arrived = WallSeconds();
    std::lock_guard<std::mutex> lock(sh->mutex);
    if (sh->stop || !ok || f.bgr.empty()) {
      sh->ended = true;
      sh->arrived.notify_all();
      return;
    }
    sh->ready = true;
    const std::optional<FrameStamp> s = ReadFrameStamp(f.bgr.ptr<std::uint8_t>(0), f.bgr.step[0]);
    if (s && s->sequence == kKeepAliveSequence) {
      sh->arrived.notify_all();
      continue;
    }
    ++sh->counts.frames;
    if (s) {
      f.t_capture_s = static_cast<double>(s->t_capture_us) * 1e-6;
      f.sequence = s->sequence;
      f.latency_s = arrived - static_cast<double>(s->t_emitted_us) * 1e-6;
      sh->latencies_s.push_back(f.latency_s);
      if (sh->last_sequence && s->sequence > *sh->last_sequence + 1)
        sh->counts.dropped += s->sequence - *sh->last_sequence - 1;
      sh->last_sequence = s->sequence;
    } else {
      f.t_capture_s = arrived;
      ++sh->counts.unstamped;
    }
    if (sh->queue.size() == kQueueFrames) sh->queue.pop_front(), ++sh->counts.overrun;
    sh->queue.push_back(std::move(f));
    sh->arrived.notify_all();
  }
}

std::optional<CapturedFrame> VideoSource::Take(double t_capture_s, double timeout_s) {
  std::unique_lock<std::mutex> lock(sh_->mutex);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool waited = false;
  for (;;) {
    while (!sh_->queue.empty()) {
      CapturedFrame& f = sh_->queue.front();
      if (!f.sequence || std::abs(f.t_capture_s - t_capture_s) <= kCaptureTolerance_s) {
        CapturedFrame out = std::move(f);
        sh_->queue.pop_front();
        sh_->counts.waited += waited;
        return out;
      }
      if (f.t_capture_s > t_capture_s) {  // the wanted one never came; this one is for later
        ++sh_->counts.missed;
        return std::nullopt;
      }
      sh_->queue.pop_front();
      ++sh_->counts.skipped;
    }
    if (sh_->ended || sh_->arrived.wait_until(lock, deadline) == std::cv_status::timeout) {
      if (sh_->queue.empty()) {
        ++sh_->counts.missed;
        return std::nullopt;
      }
    }
    waited = true;
  }
}

VideoSourceCounts VideoSource::counts() const {
  std::lock_guard<std::mutex> lock(sh_->mutex);
  return sh_->counts;
}

std::vector<double> VideoSource::latencies_s() const {
  std::lock_guard<std::mutex> lock(sh_->mutex);
  return sh_->latencies_s;
}

bool VideoSource::ended() const {
  std::lock_guard<std::mutex> lock(sh_->mutex);
  return sh_->ended;
}

}  // namespace interceptor::devices
