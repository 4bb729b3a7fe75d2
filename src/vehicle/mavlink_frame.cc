#include "vehicle/mavlink_frame.h"

#include <openssl/evp.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace interceptor::mavlink {
namespace {

// The 6 signature bytes of a frame whose bytes up to the timestamp are `signed_part`.
std::array<std::uint8_t, 6> Signature(const SigningKey& key, std::span<const std::uint8_t> signed_part) {
  std::vector<std::uint8_t> input(key.secret.begin(), key.secret.end());
  input.insert(input.end(), signed_part.begin(), signed_part.end());
  std::array<std::uint8_t, EVP_MAX_MD_SIZE> digest{};
  unsigned int digest_length = 0;
  const int ok = EVP_Digest(input.data(), input.size(), digest.data(), &digest_length, EVP_sha256(), nullptr);
  INTERCEPTOR_CHECK(ok == 1 && digest_length == 32, "SHA-256 failed");
  std::array<std::uint8_t, 6> out{};
  std::copy_n(digest.begin(), out.size(), out.begin());
  return out;
}

template <std::size_t N>
void PutUnsigned(std::uint64_t value, std::vector<std::uint8_t>& out) {
  for (std::size_t i = 0; i < N; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

}  // namespace

SigningKey ReadSigningKeyFile(const std::string& path, std::uint8_t link_id) {
  std::ifstream in(path);
  if (!in) throw InputError("signing key " + path + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  std::string hex;
  for (char c : text.str()) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if (!std::isxdigit(static_cast<unsigned char>(c)))
      throw InputError("signing key " + path + ": not hexadecimal (expected 64 hex digits, a 32-byte secret)");
    hex.push_back(c);
  }
  if (hex.size() != 64)
    throw InputError("signing key " + path + ": " + std::to_string(hex.size()) +
                     " hex digits, expected 64 (a 32-byte secret)");
  SigningKey key;
  key.link_id = link_id;
  for (std::size_t i = 0; i < 32; ++i)
    key.secret[i] = static_cast<std::uint8_t>(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
  return key;
}

std::uint64_t SigningTimestamp(std::uint64_t unix_us) {
  const std::uint64_t epoch_us = kSigningEpochUnix_s * 1000000;
  return unix_us > epoch_us ? (unix_us - epoch_us) / 10 : 0;
}

std::vector<std::uint8_t> Encoder::EncodePayload(std::uint32_t msgid, std::uint8_t crc_extra,
                                                 std::vector<std::uint8_t> payload, std::uint64_t unix_us) {
  while (payload.size() > 1 && payload.back() == 0) payload.pop_back();
  if (payload.empty()) payload.push_back(0);
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderLength + payload.size() + kChecksumLength + kSignatureLength);
  out.push_back(kStx);
  out.push_back(static_cast<std::uint8_t>(payload.size()));
  out.push_back(key_ ? kIncompatSigned : 0);
  out.push_back(0);  // compat flags
  out.push_back(seq_++);
  out.push_back(sysid_);
  out.push_back(compid_);
  PutUnsigned<3>(msgid, out);
  out.insert(out.end(), payload.begin(), payload.end());
  std::uint16_t crc = CrcAccumulate(std::span<const std::uint8_t>(out).subspan(1), kCrcInit);
  crc = CrcAccumulate(crc_extra, crc);
  PutUnsigned<2>(crc, out);
  if (key_) {
    const std::uint64_t timestamp = std::max(SigningTimestamp(unix_us), last_timestamp_ + 1);
    last_timestamp_ = timestamp;
    out.push_back(key_->link_id);
    PutUnsigned<6>(timestamp, out);
    const auto signature = Signature(*key_, out);
    out.insert(out.end(), signature.begin(), signature.end());
  }
  return out;
}

const char* ToString(ParseResult r) {
  switch (r) {
    case ParseResult::kOk: return "ok";
    case ParseResult::kBadFlags: return "bad_flags";
    case ParseResult::kBadChecksum: return "bad_checksum";
    case ParseResult::kUnknownMessage: return "unknown_message";
    case ParseResult::kBadLength: return "bad_length";
    case ParseResult::kUnsigned: return "unsigned";
    case ParseResult::kBadSignature: return "bad_signature";
    case ParseResult::kReplayed: return "replayed";
  }
  return "?";
}

void Parser::Count(ParseResult r) {
  switch (r) {
    case ParseResult::kOk: ++stats_.frames; break;
    case ParseResult::kBadFlags: ++stats_.bad_flags; break;
    case ParseResult::kBadChecksum: ++stats_.bad_checksum; break;
    case ParseResult::kUnknownMessage: ++stats_.unknown_message; break;
    case ParseResult::kBadLength: ++stats_.bad_length; break;
    case ParseResult::kUnsigned: ++stats_.unsigned_rejected; break;
    case ParseResult::kBadSignature: ++stats_.bad_signature; break;
    case ParseResult::kReplayed: ++stats_.replayed; break;
  }
}

std::optional<std::pair<ParseResult, std::size_t>> Parser::TryFrame(Frame& frame) {
  if (buffer_.size() < kHeaderLength) return std::nullopt;
  const std::size_t length = buffer_[1];
  const std::uint8_t incompat = buffer_[2];
  if ((incompat & ~kIncompatSigned) != 0) return std::pair{ParseResult::kBadFlags, std::size_t{1}};
  const bool is_signed = (incompat & kIncompatSigned) != 0;
  const std::size_t total = kHeaderLength + length + kChecksumLength + (is_signed ? kSignatureLength : 0);
  if (buffer_.size() < total) return std::nullopt;

  frame.seq = buffer_[4];
  frame.sysid = buffer_[5];
  frame.compid = buffer_[6];
  frame.msgid = std::uint32_t(buffer_[7]) | (std::uint32_t(buffer_[8]) << 8) | (std::uint32_t(buffer_[9]) << 16);
  const auto info = FindMessage(frame.msgid);
  if (!info) return std::pair{ParseResult::kUnknownMessage, std::size_t{1}};
  if (length > info->full_length) return std::pair{ParseResult::kBadLength, std::size_t{1}};
  const std::span<const std::uint8_t> bytes(buffer_.data(), total);
  std::uint16_t crc = CrcAccumulate(bytes.subspan(1, kHeaderLength - 1 + length), kCrcInit);
  crc = CrcAccumulate(info->crc_extra, crc);
  const std::size_t crc_at = kHeaderLength + length;
  if ((crc & 0xFF) != bytes[crc_at] || (crc >> 8) != bytes[crc_at + 1])
    return std::pair{ParseResult::kBadChecksum, std::size_t{1}};
  frame.payload.assign(bytes.begin() + kHeaderLength, bytes.begin() + static_cast<std::ptrdiff_t>(crc_at));
  frame.is_signed = is_signed;
  frame.link_id = 0;
  frame.timestamp = 0;
  if (is_signed) {
    const std::size_t at = crc_at + kChecksumLength;
    frame.link_id = bytes[at];
    for (std::size_t i = 0; i < 6; ++i) frame.timestamp |= std::uint64_t(bytes[at + 1 + i]) << (8 * i);
  }
  if (key_) {
    if (!is_signed) return std::pair{ParseResult::kUnsigned, total};
    const auto expected = Signature(*key_, bytes.first(total - 6));
    if (!std::equal(expected.begin(), expected.end(), bytes.end() - 6))
      return std::pair{ParseResult::kBadSignature, total};
    auto& last = last_timestamp_[{frame.sysid, frame.compid, frame.link_id}];
    if (frame.timestamp <= last) return std::pair{ParseResult::kReplayed, total};
    last = frame.timestamp;
  }
  return std::pair{ParseResult::kOk, total};
}

void Parser::Feed(std::span<const std::uint8_t> bytes, std::vector<Frame>& out) {
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  std::size_t start = 0;
  while (true) {
    // Skip to the next start byte.
    const auto stx = std::find(buffer_.begin() + static_cast<std::ptrdiff_t>(start), buffer_.end(), kStx);
    const auto skipped = static_cast<std::size_t>(stx - buffer_.begin()) - start;
    stats_.bytes_skipped += skipped;
    start += skipped;
    if (stx == buffer_.end()) break;
    // TryFrame reads from the buffer's front: move the candidate there.
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start));
    start = 0;
    Frame frame;
    const auto result = TryFrame(frame);
    if (!result) break;
    Count(result->first);
    if (result->first == ParseResult::kOk) out.push_back(std::move(frame));
    if (result->first != ParseResult::kOk && result->second == 1) ++stats_.bytes_skipped;
    start = result->second;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start));
}

}  // namespace interceptor::mavlink
