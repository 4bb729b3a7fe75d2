#include <gtest/gtest.h>

#include <cstring>

#include "vehicle/mavlink_frame.h"
#include "vehicle/mavlink_messages.h"

namespace interceptor::mavlink {
namespace {

// The check value of CRC-16/MCRF4XX over "123456789" (the CRC catalogue's).
TEST(MavlinkCrc, IsX25) { EXPECT_EQ(CrcAccumulate(std::string_view("123456789"), kCrcInit), 0x6F91); }

// CRC_EXTRA and lengths as MAVLink's own generator (mavgen) prints them for these messages.
TEST(MavlinkCodec, CrcExtraAndLengthsFollowTheDefinitions) {
  static_assert(CrcExtra<Heartbeat>() == 50);
  static_assert(CrcExtra<SysStatus>() == 124);
  static_assert(CrcExtra<AttitudeQuaternion>() == 246);
  static_assert(CrcExtra<LocalPositionNed>() == 185);
  static_assert(CrcExtra<CommandLong>() == 152);
  static_assert(CrcExtra<CommandAck>() == 143);
  static_assert(CrcExtra<SetPositionTargetLocalNed>() == 143);
  static_assert(CrcExtra<ExtendedSysState>() == 130);
  static_assert(CrcExtra<StatusText>() == 83);
  EXPECT_EQ(PayloadLength<Heartbeat>(), 9u);
  EXPECT_EQ(BaseLength<SysStatus>(), 31u);
  EXPECT_EQ(PayloadLength<SysStatus>(), 43u);
  EXPECT_EQ(BaseLength<AttitudeQuaternion>(), 32u);
  EXPECT_EQ(PayloadLength<AttitudeQuaternion>(), 48u);
  EXPECT_EQ(PayloadLength<CommandLong>(), 33u);
  EXPECT_EQ(BaseLength<CommandAck>(), 3u);
  EXPECT_EQ(PayloadLength<CommandAck>(), 10u);
  EXPECT_EQ(PayloadLength<SetPositionTargetLocalNed>(), 53u);
  EXPECT_EQ(PayloadLength<StatusText>(), 54u);
  ASSERT_TRUE(FindMessage(84).has_value());
  EXPECT_EQ(FindMessage(84)->crc_extra, 143);
  EXPECT_FALSE(FindMessage(9999).has_value());
}

TEST(MavlinkCodec, LaysFieldsOutLargestFirstThenExtensions) {
  Heartbeat hb;
  hb.type = 2;
  hb.custom_mode = 0x01020304;
  hb.mavlink_version = 3;
  const auto payload = PackPayload(hb);
  ASSERT_EQ(payload.size(), 9u);
  EXPECT_EQ(payload[0], 0x04);  // custom_mode first, little-endian
  EXPECT_EQ(payload[3], 0x01);
  EXPECT_EQ(payload[4], 2);  // then type
  EXPECT_EQ(payload[8], 3);  // mavlink_version last

  CommandAck ack;
  ack.command = 400;
  ack.result = kMavResultDenied;
  ack.target_system = 7;
  const auto bytes = PackPayload(ack);
  EXPECT_EQ(bytes[0] | (bytes[1] << 8), 400);
  EXPECT_EQ(bytes[2], kMavResultDenied);
  EXPECT_EQ(bytes[8], 7);  // extensions in XML order: progress, result_param2, target_system
}

TEST(MavlinkCodec, RoundTripsEveryFieldThroughAFrame) {
  SetPositionTargetLocalNed sp;
  sp.time_boot_ms = 123456;
  sp.target_system = 2;
  sp.target_component = 1;
  sp.coordinate_frame = kMavFrameLocalNed;
  sp.type_mask = kVelocityYawRateMask;
  sp.vx = 1.5f;
  sp.vy = -2.25f;
  sp.vz = -0.5f;
  sp.yaw_rate = 0.3f;
  Encoder encoder(255, kMavCompIdOnboardComputer);
  const auto wire = encoder.Encode(sp, 0);
  Parser parser;
  std::vector<Frame> frames;
  parser.Feed(wire, frames);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].sysid, 255);
  EXPECT_EQ(frames[0].compid, kMavCompIdOnboardComputer);
  const auto back = Decode<SetPositionTargetLocalNed>(frames[0]);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->time_boot_ms, 123456u);
  EXPECT_EQ(back->type_mask, kVelocityYawRateMask);
  EXPECT_FLOAT_EQ(back->vx, 1.5f);
  EXPECT_FLOAT_EQ(back->vy, -2.25f);
  EXPECT_FLOAT_EQ(back->vz, -0.5f);
  EXPECT_FLOAT_EQ(back->yaw_rate, 0.3f);
  EXPECT_FALSE(Decode<Heartbeat>(frames[0]).has_value());
}

TEST(MavlinkFrame, TrimsTrailingZerosAndReadsThemBack) {
  CommandAck ack;
  ack.command = 400;  // result 0 and every extension 0: only the command's two bytes stay
  Encoder encoder(1, 1);
  const auto wire = encoder.Encode(ack, 0);
  EXPECT_EQ(wire[1], 2);
  EXPECT_EQ(wire.size(), kHeaderLength + 2 + kChecksumLength);
  Parser parser;
  std::vector<Frame> frames;
  parser.Feed(wire, frames);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(Decode<CommandAck>(frames[0])->command, 400);
  EXPECT_EQ(Decode<CommandAck>(frames[0])->result, 0);
}

TEST(MavlinkFrame, ResynchronisesAfterNoiseAndACorruptFrame) {
  Encoder encoder(1, 1);
  Heartbeat hb;
  hb.custom_mode = 42;
  auto good = encoder.Encode(hb, 0);
  auto bad = encoder.Encode(hb, 0);
  bad[12] ^= 0x40;  // a payload bit flipped
  std::vector<std::uint8_t> stream = {0x00, kStx, 0x13, 0x55};
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), good.begin(), good.end());
  Parser parser;
  std::vector<Frame> frames;
  // Byte by byte, as a serial port delivers them.
  for (std::uint8_t b : stream) parser.Feed(std::span(&b, 1), frames);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(Decode<Heartbeat>(frames[0])->custom_mode, 42u);
  EXPECT_GE(parser.stats().bad_checksum, 1u);
}

SigningKey TestKey(std::uint8_t fill, std::uint8_t link_id) {
  SigningKey key;
  key.secret.fill(fill);
  key.link_id = link_id;
  return key;
}

TEST(MavlinkSigning, ASignedLinkTakesOnlyFramesSignedWithItsKeyAndNewer) {
  const auto key = TestKey(0x5A, 3);
  Encoder signer(1, 1, key);
  Encoder stranger(1, 1, TestKey(0x11, 3));
  Encoder plain(1, 1);
  CommandLong arm;
  arm.command = kMavCmdComponentArmDisarm;
  arm.param1 = 1;
  const std::uint64_t t_us = (kSigningEpochUnix_s + 1000) * 1000000ULL;
  const auto signed_frame = signer.Encode(arm, t_us);
  EXPECT_EQ(signed_frame[2], kIncompatSigned);
  EXPECT_EQ(signed_frame.size(), kHeaderLength + signed_frame[1] + kChecksumLength + kSignatureLength);

  Parser parser(key);
  std::vector<Frame> frames;
  parser.Feed(signed_frame, frames);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(frames[0].is_signed);
  EXPECT_EQ(frames[0].link_id, 3);
  EXPECT_EQ(frames[0].timestamp, 1000u * 100000u);

  parser.Feed(signed_frame, frames);  // the same frame again: a replay
  parser.Feed(plain.Encode(arm, t_us), frames);
  parser.Feed(stranger.Encode(arm, t_us), frames);
  auto tampered = signer.Encode(arm, t_us + 10);
  tampered[kHeaderLength + 2] ^= 1;  // payload changed, CRC fixed up: only the signature can tell
  const std::uint16_t crc =
      CrcAccumulate(CrcExtra<CommandLong>(),
                    CrcAccumulate(std::span(tampered).subspan(1, kHeaderLength - 1 + tampered[1]), kCrcInit));
  tampered[kHeaderLength + tampered[1]] = static_cast<std::uint8_t>(crc & 0xFF);
  tampered[kHeaderLength + tampered[1] + 1] = static_cast<std::uint8_t>(crc >> 8);
  parser.Feed(tampered, frames);
  EXPECT_EQ(frames.size(), 1u);
  EXPECT_EQ(parser.stats().replayed, 1u);
  EXPECT_EQ(parser.stats().unsigned_rejected, 1u);
  EXPECT_EQ(parser.stats().bad_signature, 2u);

  // The signer's clock standing still still gives increasing timestamps.
  parser.Feed(signer.Encode(arm, t_us), frames);
  EXPECT_EQ(frames.size(), 2u);
}

TEST(MavlinkSigning, AParserWithoutAKeyTakesSignedFramesToo) {
  Encoder signer(1, 1, TestKey(0x5A, 0));
  Parser parser;
  std::vector<Frame> frames;
  parser.Feed(signer.Encode(Heartbeat{}, 0), frames);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(frames[0].is_signed);
}

}  // namespace
}  // namespace interceptor::mavlink
