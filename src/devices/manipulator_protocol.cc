#include "devices/manipulator_protocol.h"

#include <cstdio>

namespace interceptor::devices {

namespace {
std::uint8_t Checksum(std::string_view body) {
  std::uint8_t x = 0;
  for (const char c : body) x ^= static_cast<std::uint8_t>(c);
  return x;
}
int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}
}  // namespace

std::string EncodeLine(std::string_view body) {
  char hh[3];
  std::snprintf(hh, sizeof hh, "%02X", Checksum(body));
  std::string line = "$";
  line.append(body);
  line += '*';
  line += hh;
  line += "\r\n";
  return line;
}

const char* ToString(LineFault f) {
  switch (f) {
    case LineFault::kTooLong: return "too_long";
    case LineFault::kNoStart: return "no_start";
    case LineFault::kNoChecksum: return "no_checksum";
    case LineFault::kBadChecksum: return "bad_checksum";
  }
  return "?";
}

std::optional<std::string> LineParser::Body(const std::string& line) {
  const auto fault = [&](LineFault f) -> std::optional<std::string> {
    ++rejected_;
    last_fault_ = f;
    return std::nullopt;
  };
  if (line.empty() || line[0] != '$') return fault(LineFault::kNoStart);
  const auto star = line.rfind('*');
  if (star == std::string::npos || star + 3 != line.size()) return fault(LineFault::kNoChecksum);
  const int hi = HexDigit(line[star + 1]), lo = HexDigit(line[star + 2]);
  const std::string_view body(line.data() + 1, star - 1);
  if (hi < 0 || lo < 0 || Checksum(body) != hi * 16 + lo) return fault(LineFault::kBadChecksum);
  return std::string(body);
}

void LineParser::Feed(std::string_view bytes, std::vector<std::string>& bodies) {
  for (const char c : bytes) {
    if (c == '\n') {
      if (!line_.empty() && line_.back() == '\r') line_.pop_back();
      if (overflow_) {
        ++rejected_;
        last_fault_ = LineFault::kTooLong;
      } else if (!line_.empty()) {
        if (auto b = Body(line_)) bodies.push_back(std::move(*b));
      }
      line_.clear();
      overflow_ = false;
    } else if (line_.size() >= kMaxLineLength) {
      overflow_ = true;  // the rest of this line is dropped with it
    } else {
      line_ += c;
    }
  }
}

std::vector<std::string> Fields(std::string_view body) {
  std::vector<std::string> out(1);
  for (const char c : body) {
    if (c == ',')
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

bool ParseField(std::string_view s, int lo, int hi, int& out) {
  if (s.empty() || s.size() > 6) return false;
  int v = 0;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  if (v < lo || v > hi) return false;
  out = v;
  return true;
}

}  // namespace interceptor::devices
