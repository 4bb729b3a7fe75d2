// libFuzzer target for the MAVLink 2 parser (vehicle/mavlink_frame.h), the bytes a vehicle link
// takes off a serial line or a UDP port. The fuzzer's bytes make a stream of frames, each a known
// message with a payload of fuzzed bytes, signed or not, framed by our Encoder, then corrupt it
// (bytes flipped, cut, garbage put between frames). Parsed with and without the key, whole and in
// fuzzed chunks:
//   - nothing crashes, and every accepted frame decodes as every known message without fault;
//   - the chunks do not matter: fed in pieces, the parser accepts the same frames as fed whole;
//   - an uncorrupted stream is accepted whole, frame for frame;
//   - with the key, only signed frames pass, never more than were signed.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <tuple>
#include <vector>

#include "vehicle/mavlink_frame.h"

namespace {

using namespace interceptor::mavlink;

void Require(bool ok) {
  if (!ok) __builtin_trap();
}

constexpr std::uint32_t kIds[] = {0, 1, 31, 32, 76, 77, 84, 245, 253};

bool Same(const Frame& a, const Frame& b) {
  return a.seq == b.seq && a.sysid == b.sysid && a.compid == b.compid && a.msgid == b.msgid && a.payload == b.payload &&
         a.is_signed == b.is_signed && a.link_id == b.link_id && a.timestamp == b.timestamp;
}

std::vector<Frame> ParseWhole(const std::vector<std::uint8_t>& bytes, const std::optional<SigningKey>& key) {
  Parser p(key);
  std::vector<Frame> out;
  p.Feed(bytes, out);
  return out;
}

std::vector<Frame> ParseInChunks(const std::vector<std::uint8_t>& bytes, const std::optional<SigningKey>& key,
                                 const std::vector<std::size_t>& cuts) {
  Parser p(key);
  std::vector<Frame> out;
  std::size_t at = 0;
  for (const std::size_t n : cuts) {
    const std::size_t len = std::min(n, bytes.size() - at);
    p.Feed(std::span(bytes).subspan(at, len), out);
    at += len;
  }
  p.Feed(std::span(bytes).subspan(at), out);
  return out;
}

// Decoding every frame as every known message: each zero-extends or refuses, nothing faults.
void DecodeAll(const Frame& f) {
  std::apply([&](auto... m) { (static_cast<void>(Decode<decltype(m)>(f)), ...); }, KnownMessages{});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  SigningKey key;
  key.secret.fill(in.ConsumeIntegral<std::uint8_t>());
  key.link_id = in.ConsumeIntegral<std::uint8_t>();
  Encoder plain(1, 1), signer(1, 1, key);
  std::vector<std::uint8_t> stream;
  int frames = 0, signed_frames = 0;
  std::uint64_t clock_us = 1'700'000'000'000'000ULL;
  for (int i = in.ConsumeIntegralInRange(0, 8); i > 0; --i) {
    const std::uint32_t id = in.PickValueInArray(kIds);
    const std::optional<MessageInfo> info = FindMessage(id);
    Require(info.has_value());
    std::vector<std::uint8_t> payload =
        in.ConsumeBytes<std::uint8_t>(in.ConsumeIntegralInRange<std::size_t>(0, info->full_length));
    const bool sign = in.ConsumeBool();
    clock_us += in.ConsumeIntegralInRange<std::uint64_t>(0, 100'000);
    const auto bytes = (sign ? signer : plain).EncodePayload(id, info->crc_extra, std::move(payload), clock_us);
    stream.insert(stream.end(), bytes.begin(), bytes.end());
    ++frames;
    signed_frames += sign;
  }
  const std::vector<std::uint8_t> clean = stream;
  const std::optional<SigningKey> no_key;
  Require(static_cast<int>(ParseWhole(clean, no_key).size()) == frames);
  Require(static_cast<int>(ParseWhole(clean, key).size()) == signed_frames);

  // Corruptions: flipped bytes, a cut, garbage between frames.
  for (int i = in.ConsumeIntegralInRange(0, 6); i > 0 && !stream.empty(); --i) {
    switch (in.ConsumeIntegralInRange(0, 2)) {
      case 0:
        stream[in.ConsumeIntegralInRange<std::size_t>(0, stream.size() - 1)] ^= in.ConsumeIntegral<std::uint8_t>();
        break;
      case 1: stream.resize(in.ConsumeIntegralInRange<std::size_t>(0, stream.size())); break;
      default: {
        const auto garbage = in.ConsumeBytes<std::uint8_t>(in.ConsumeIntegralInRange(0, 32));
        stream.insert(
            stream.begin() + static_cast<std::ptrdiff_t>(in.ConsumeIntegralInRange<std::size_t>(0, stream.size())),
            garbage.begin(), garbage.end());
      }
    }
  }
  std::vector<std::size_t> cuts;
  while (in.remaining_bytes() > 0 && cuts.size() < 16) cuts.push_back(in.ConsumeIntegralInRange<std::size_t>(0, 64));
  for (const auto& k : {no_key, std::optional<SigningKey>(key)}) {
    const std::vector<Frame> whole = ParseWhole(stream, k), chunked = ParseInChunks(stream, k, cuts);
    Require(whole.size() == chunked.size());
    for (std::size_t i = 0; i < whole.size(); ++i) {
      Require(Same(whole[i], chunked[i]));
      Require(!k || whole[i].is_signed);
      DecodeAll(whole[i]);
    }
  }
  return 0;
}
