// A simulated camera's stream (sim/camera_stream.h: GStreamer through OpenCV's VideoWriter,
// Matroska over TCP on loopback) read as a real camera is (devices/video_source.h: OpenCV's
// VideoCapture): every pixel and stamp arrives, a binned frame comes back exactly when binned
// again, frames the camera never sent are counted, and a source that will not open says so.
#include "devices/video_source.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include "core/frame_stamp.h"
#include "sim/camera_stream.h"

namespace interceptor::devices {
namespace {

// A free TCP port on loopback (the kernel's pick).
int FreePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t n = sizeof a;
  const bool ok = bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  getsockname(s, reinterpret_cast<sockaddr*>(&a), &n) == 0;
  close(s);
  EXPECT_TRUE(ok);
  return ntohs(a.sin_port);
}

cv::Mat Noise(int w, int h, int seed) {
  cv::Mat m(h, w, CV_8UC3);
  cv::theRNG().state = static_cast<std::uint64_t>(seed);
  cv::randu(m, 0, 256);
  return m;
}

// The source started and ready: the camera's keep-alive frames until it has one.
void Connect(sim::CameraStream& camera, VideoSource& source) {
  source.Start();
  for (int i = 0; i < 100 && !source.WaitReady(0.05); ++i) camera.WriteKeepAlive();
  ASSERT_TRUE(source.WaitReady(0)) << source.source();
}

// The frame less its stamp's pixels, for comparing pictures.
cv::Mat Picture(const cv::Mat& bgr) { return bgr.rowRange(1, bgr.rows); }

TEST(VideoSourceTest, AStreamedCamerasFramesArriveWholeWithTheirCaptureTimes) {
  const int port = FreePort();
  sim::CameraStream camera(sim::CameraStreamSink(port), 320, 240, 30);
  VideoSource source(sim::CameraStreamSource(port));
  EXPECT_EQ(source.kind(), SourceKind::kGstreamer);
  Connect(camera, source);
  std::vector<cv::Mat> sent;
  for (int i = 0; i < 6; ++i) {
    // Full frames, then binned ones (a search frame), as the simulator renders them.
    sent.push_back(i < 3 ? Noise(320, 240, i) : Noise(160, 120, i));
    camera.Write(sent.back(), 1.0 + i / 30.0);
  }
  for (int i = 0; i < 6; ++i) {
    const std::optional<CapturedFrame> f = source.Take(1.0 + i / 30.0, 5);
    ASSERT_TRUE(f) << "frame " << i;
    ASSERT_EQ(f->bgr.size(), cv::Size(320, 240)) << "the camera's own size, always";
    ASSERT_TRUE(f->sequence);
    EXPECT_EQ(*f->sequence, static_cast<std::uint32_t>(i));
    EXPECT_NEAR(f->t_capture_s, 1.0 + i / 30.0, 1e-6);
    EXPECT_GE(f->latency_s, 0);
    cv::Mat got = f->bgr;
    if (i >= 3) cv::resize(f->bgr, got, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
    EXPECT_EQ(cv::norm(Picture(got), Picture(sent[i]), cv::NORM_INF), 0) << "frame " << i;
  }
  const VideoSourceCounts c = source.counts();
  EXPECT_EQ(c.frames, 6);
  EXPECT_EQ(c.dropped + c.skipped + c.missed + c.overrun + c.unstamped, 0);
  EXPECT_EQ(source.latencies_s().size(), 6u);
}

TEST(VideoSourceTest, AFrameAskedForThatNeverCameIsMissedAndOlderOnesSkipped) {
  const int port = FreePort();
  sim::CameraStream camera(sim::CameraStreamSink(port), 64, 48, 30);
  VideoSource source(sim::CameraStreamSource(port));
  Connect(camera, source);
  for (int i = 0; i < 3; ++i) camera.Write(Noise(64, 48, i), 2.0 + i * 0.1);
  EXPECT_TRUE(source.Take(2.2, 5)) << "frames 2.0 and 2.1 passed over";
  EXPECT_FALSE(source.Take(2.25, 0.2)) << "nothing captured then";
  camera.Write(Noise(64, 48, 9), 2.4);
  EXPECT_FALSE(source.Take(2.3, 5)) << "a later frame came first";
  EXPECT_TRUE(source.Take(2.4, 1)) << "and is still there for its own time";
  const VideoSourceCounts c = source.counts();
  EXPECT_EQ(c.skipped, 2);
  EXPECT_EQ(c.missed, 2);
  EXPECT_EQ(c.frames, 4);
  EXPECT_THROW(sim::CameraStream(sim::CameraStreamSink(FreePort()), 64, 48, 30).Write(Noise(50, 48, 1), 0),
               std::invalid_argument)
      << "a frame of no whole binning of the camera";
}

TEST(VideoSourceTest, AVideoFilesFramesComeInOrderUnstampedAtTheirArrival) {
  const std::string file = ::testing::TempDir() + "/video_source_test.avi";
  {
    cv::VideoWriter w(file, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 10, cv::Size(64, 48), true);
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 3; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(40 * (i + 1))));
  }
  VideoSource source(file);
  EXPECT_EQ(source.kind(), SourceKind::kFile);
  source.Start();
  ASSERT_TRUE(source.WaitReady(5));
  for (int i = 0; i < 3; ++i) {
    const std::optional<CapturedFrame> f = source.Take(0, 5);
    ASSERT_TRUE(f) << i;
    EXPECT_FALSE(f->sequence);
    EXPECT_GT(f->t_capture_s, 1e9) << "its arrival on the wall clock";
    EXPECT_EQ(f->bgr.at<cv::Vec3b>(10, 10)[0], 40 * (i + 1));
  }
  EXPECT_FALSE(source.Take(0, 0.5)) << "the file has ended";
  const VideoSourceCounts c = source.counts();
  EXPECT_EQ(c.frames, 3);
  EXPECT_EQ(c.unstamped, 3);
  EXPECT_TRUE(source.ended());
}

TEST(VideoSourceTest, ASourceThatWillNotOpenIsNeverReady) {
  VideoSource none("/nonexistent/clip.avi");
  EXPECT_EQ(none.kind(), SourceKind::kFile);
  none.Start();
  EXPECT_FALSE(none.WaitReady(0.3));
  EXPECT_FALSE(none.Take(1.0, 0.1));
  EXPECT_EQ(none.counts().missed, 1);
  EXPECT_EQ(ClassifySource("/dev/video0"), SourceKind::kV4l2);
  EXPECT_EQ(ClassifySource("rtsp://127.0.0.1:8554/hand"), SourceKind::kRtsp);
}

}  // namespace
}  // namespace interceptor::devices
