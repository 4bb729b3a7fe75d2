// The stamp a camera embeds in its own frames (as machine-vision cameras embed a frame counter
// and a timestamp in their first pixels): the frame's sequence number, its capture time on the
// camera's clock and when it was emitted on the host's wall clock. It survives any lossless
// transport of the pixels (a video stream, a file), so the receiver knows when each frame was
// taken and which ones it missed, whatever the transport did to the timing.
//
// Layout, in the first kFrameStampBytes bytes of row 0 (the first 8 pixels of an 8-bit BGR
// frame), integers little-endian:
//   0-1 'I' 'S'   2 version (1)   3-6 sequence (u32)   7-14 capture time [us] (i64)
//   15-22 emitted, wall clock [us since the epoch] (i64)   23 XOR of bytes 0-22
// Guarded by frame_stamp_test.cc (a round trip; a frame without a stamp, a damaged one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

namespace interceptor {

inline constexpr std::size_t kFrameStampBytes = 24;
// The sequence number of a keep-alive frame: a stream's sender shows it is up before it has
// anything to capture (no picture, no capture time; outside the sequence of captures).
inline constexpr std::uint32_t kKeepAliveSequence = 0xFFFFFFFFu;

struct FrameStamp {
  std::uint32_t sequence = 0;
  std::int64_t t_capture_us = 0;  // [us] on the camera's clock (the simulator's: simulated time)
  std::int64_t t_emitted_us = 0;  // [us] the emitting host's wall clock (CLOCK_REALTIME)
};

// Writes the stamp over the first kFrameStampBytes of `row0`; false (nothing written) when the
// row is shorter.
bool WriteFrameStamp(std::uint8_t* row0, std::size_t row_bytes, const FrameStamp& s);
// The stamp, or none when the row carries no intact one.
std::optional<FrameStamp> ReadFrameStamp(const std::uint8_t* row0, std::size_t row_bytes);

// The wall clock now [us since the epoch], as the stamp's t_emitted_us counts it.
std::int64_t WallClockMicros();

}  // namespace interceptor
