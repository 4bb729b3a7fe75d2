// MAVLink 2 framing and message signing (mavlink.io/en/guide/serialization.html and
// mavlink.io/en/guide/message_signing.html).
//
//   0xFD len incompat compat seq sysid compid msgid[3] payload[len] crc[2] (signature[13])
//
// The checksum is the X.25 CRC of every byte after the 0xFD up to the payload's end, then the
// message's CRC_EXTRA. A signed frame (incompat bit 0x01) ends with link id (1 byte), timestamp
// (6 bytes, units of 10 us since 2015-01-01 00:00 UTC) and the first 6 bytes of
// SHA-256(secret key[32] + header + payload + crc + link id + timestamp).
//
// The encoder trims the payload's trailing zero bytes (keeping one), as MAVLink 2 senders do;
// the parser zero-extends (UnpackPayload). The parser resynchronises on a bad frame by dropping
// one byte and scanning for the next 0xFD, so a corrupted stream costs the frames it touched only.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "vehicle/mavlink_messages.h"

namespace interceptor::mavlink {

inline constexpr std::uint8_t kStx = 0xFD;
inline constexpr std::size_t kHeaderLength = 10;  // with the STX
inline constexpr std::size_t kChecksumLength = 2;
inline constexpr std::size_t kSignatureLength = 13;
inline constexpr std::uint8_t kIncompatSigned = 0x01;
// 2015-01-01 00:00:00 UTC in Unix seconds: the signing timestamp's epoch.
inline constexpr std::uint64_t kSigningEpochUnix_s = 1420070400;

// A link's signing secret (32 bytes) and the link id this end signs with.
struct SigningKey {
  std::array<std::uint8_t, 32> secret{};
  std::uint8_t link_id = 0;
};
// Reads a key file: 64 hexadecimal digits (whitespace ignored), as MAVProxy's and QGroundControl's
// 32-byte secrets are usually written. Throws InputError on anything else.
SigningKey ReadSigningKeyFile(const std::string& path, std::uint8_t link_id);
// The signing timestamp of a Unix time [10 us since 2015-01-01].
std::uint64_t SigningTimestamp(std::uint64_t unix_us);

// One frame as received.
struct Frame {
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;
  std::vector<std::uint8_t> payload;  // as on the wire (trimmed)
  bool is_signed = false;
  std::uint8_t link_id = 0;
  std::uint64_t timestamp = 0;  // signing timestamp
};

template <class M>
std::optional<M> Decode(const Frame& f) {
  if (f.msgid != M::kId) return std::nullopt;
  return UnpackPayload<M>(f.payload);
}

// Writes frames for one system and component: numbers them, trims, checksums and, with a key,
// signs them. A signed frame's timestamp is the caller's clock, raised to one above the last
// when that clock has not moved (the spec's rule: strictly increasing per link).
class Encoder {
 public:
  Encoder(std::uint8_t sysid, std::uint8_t compid, std::optional<SigningKey> key = std::nullopt)
      : sysid_(sysid), compid_(compid), key_(key) {}

  template <class M>
  std::vector<std::uint8_t> Encode(const M& msg, std::uint64_t unix_us) {
    return EncodePayload(M::kId, CrcExtra<M>(), PackPayload(msg), unix_us);
  }
  std::vector<std::uint8_t> EncodePayload(std::uint32_t msgid, std::uint8_t crc_extra,
                                          std::vector<std::uint8_t> payload, std::uint64_t unix_us);
  bool signing() const { return key_.has_value(); }

 private:
  std::uint8_t sysid_, compid_;
  std::uint8_t seq_ = 0;
  std::optional<SigningKey> key_;
  std::uint64_t last_timestamp_ = 0;
};

enum class ParseResult {
  kOk,
  kBadFlags,
  kBadChecksum,
  kUnknownMessage,
  kBadLength,
  kUnsigned,
  kBadSignature,
  kReplayed
};
const char* ToString(ParseResult r);

struct ParserStats {
  std::uint64_t frames = 0;     // accepted
  std::uint64_t bad_flags = 0;  // incompatibility flags other than signing
  std::uint64_t bad_checksum = 0;
  std::uint64_t unknown_message = 0;
  std::uint64_t bad_length = 0;
  std::uint64_t unsigned_rejected = 0;
  std::uint64_t bad_signature = 0;
  std::uint64_t replayed = 0;
  std::uint64_t bytes_skipped = 0;
};

// A byte stream in, frames out. With a key it accepts only frames signed with that secret whose
// timestamp is newer than the last accepted from the same (sysid, compid, link id); without one
// it accepts signed and unsigned frames alike and checks no signature.
class Parser {
 public:
  explicit Parser(std::optional<SigningKey> key = std::nullopt) : key_(key) {}

  // Appends bytes; the complete frames found are appended to `out`.
  void Feed(std::span<const std::uint8_t> bytes, std::vector<Frame>& out);
  const ParserStats& stats() const { return stats_; }

 private:
  // The frame at the buffer's start: kOk with its length, or why it is refused; nullopt: more bytes needed.
  std::optional<std::pair<ParseResult, std::size_t>> TryFrame(Frame& frame);
  void Count(ParseResult r);

  std::optional<SigningKey> key_;
  std::vector<std::uint8_t> buffer_;
  std::map<std::tuple<std::uint8_t, std::uint8_t, std::uint8_t>, std::uint64_t> last_timestamp_;
  ParserStats stats_;
};

}  // namespace interceptor::mavlink
