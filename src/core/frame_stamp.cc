#include "core/frame_stamp.h"

#include <chrono>

namespace interceptor {

namespace {
constexpr std::uint8_t kMagic0 = 'I', kMagic1 = 'S', kVersion = 1;

void Put(std::uint8_t* at, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) at[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t Get(const std::uint8_t* at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(at[i]) << (8 * i);
  return v;
}
std::uint8_t Xor(const std::uint8_t* at, std::size_t n) {
  std::uint8_t x = 0;
  for (std::size_t i = 0; i < n; ++i) x ^= at[i];
  return x;
}
}  // namespace

bool WriteFrameStamp(std::uint8_t* row0, std::size_t row_bytes, const FrameStamp& s) {
  if (row_bytes < kFrameStampBytes) return false;
  row0[0] = kMagic0, row0[1] = kMagic1, row0[2] = kVersion;
  Put(row0 + 3, s.sequence, 4);
  Put(row0 + 7, static_cast<std::uint64_t>(s.t_capture_us), 8);
  Put(row0 + 15, static_cast<std::uint64_t>(s.t_emitted_us), 8);
  row0[23] = Xor(row0, 23);
  return true;
}

std::optional<FrameStamp> ReadFrameStamp(const std::uint8_t* row0, std::size_t row_bytes) {
  if (row_bytes < kFrameStampBytes || row0[0] != kMagic0 || row0[1] != kMagic1 || row0[2] != kVersion ||
      row0[23] != Xor(row0, 23))
    return std::nullopt;
  FrameStamp s;
  s.sequence = static_cast<std::uint32_t>(Get(row0 + 3, 4));
  s.t_capture_us = static_cast<std::int64_t>(Get(row0 + 7, 8));
  s.t_emitted_us = static_cast<std::int64_t>(Get(row0 + 15, 8));
  return s;
}

std::int64_t WallClockMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace interceptor
