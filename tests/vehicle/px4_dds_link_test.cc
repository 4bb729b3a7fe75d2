// Two ends of a vehicle's link over PX4's DDS topics, on loopback in one process: what the
// companion sends reaches the autopilot as the MAVLink messages PX4 makes of it, what the
// autopilot sends reaches the companion likewise, each end's byte count is the other's (a
// lockstep's stated count), and a plain DDS reader of PX4's type on PX4's topic name reads the
// set-point as PX4 would.
#include "vehicle/px4_dds_link.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "vehicle/mavlink_vehicle.h"
#include "vehicle/px4_dds.h"

namespace interceptor::vehicle {
namespace {

namespace mav = interceptor::mavlink;

class Px4DdsLinkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setenv("CYCLONEDDS_URI",
           ("file://" + std::string(INTERCEPTOR_SOURCE_DIR) + "/config/dds/cyclonedds-loopback.xml").c_str(), 1);
  }
  void SetUp() override {
    // Domains 200 and up, one a test: none of the other suites' (comms 100-199, distributed 10 + index).
    const int domain = 200 + Offset();
    companion_pp_ = dds_create_participant(domain, nullptr, nullptr);
    autopilot_pp_ = dds_create_participant(domain, nullptr, nullptr);
    ASSERT_GT(companion_pp_, 0);
    ASSERT_GT(autopilot_pp_, 0);
  }
  void TearDown() override {
    dds_delete(companion_pp_);
    dds_delete(autopilot_pp_);
  }
  virtual int Offset() const { return 0; }
  // The frames `link` receives until it has `total` bytes, decoded.
  static std::vector<mav::Frame> ReceiveFrames(ByteLink& link, std::uint64_t total) {
    std::vector<std::uint8_t> bytes;
    EXPECT_TRUE(link.ReceiveUntil(bytes, total, 5.0)) << link.bytes_received() << " of " << total;
    std::vector<mav::Frame> frames;
    mav::Parser().Feed(bytes, frames);
    return frames;
  }
  dds_entity_t companion_pp_ = 0, autopilot_pp_ = 0;
};

TEST_F(Px4DdsLinkTest, SetpointsAndCommandsReachTheAutopilotAsPx4MakesThem) {
  Px4DdsLink autopilot(autopilot_pp_, "px4_1", Px4DdsSide::kAutopilot, 2);
  Px4DdsLink companion(companion_pp_, "px4_1", Px4DdsSide::kCompanion, 2);
  // A plain reader of PX4's type on PX4's name, as PX4's bridge (or a ROS 2 node) has one.
  const dds_entity_t topic = dds_create_topic(companion_pp_, &px4_msgs_msg_dds__TrajectorySetpoint__desc,
                                              "rt/px4_1/fmu/in/trajectory_setpoint", nullptr, nullptr);
  const dds_entity_t plain = dds_create_reader(companion_pp_, topic, nullptr, nullptr);
  ASSERT_GT(plain, 0);
  dds_sleepfor(DDS_MSECS(300));  // discovery

  mav::Encoder enc(2, mav::kMavCompIdOnboardComputer);
  const mav::SetPositionTargetLocalNed sp = VelocitySetpoint(2, Vec3(1, 2, 3), 0.25, 4.0);
  mav::CommandLong arm;
  arm.target_system = 2;
  arm.target_component = mav::kMavCompIdAutopilot1;
  arm.command = mav::kMavCmdComponentArmDisarm;
  arm.param1 = 1;
  mav::Heartbeat hb;  // the companion's: no DDS twin
  std::vector<std::uint8_t> out = enc.Encode(hb, 0);
  for (const auto& f : {enc.Encode(sp, 0), enc.Encode(arm, 0)}) out.insert(out.end(), f.begin(), f.end());
  companion.Send(out);

  const std::vector<mav::Frame> frames = ReceiveFrames(autopilot, companion.bytes_sent());
  ASSERT_EQ(frames.size(), 2u);
  const auto sp2 = mav::Decode<mav::SetPositionTargetLocalNed>(frames[0]);
  ASSERT_TRUE(sp2);
  EXPECT_EQ(sp2->type_mask, mav::kVelocityYawRateMask);
  EXPECT_FLOAT_EQ(sp2->vx, sp.vx);
  EXPECT_FLOAT_EQ(sp2->vz, sp.vz);
  EXPECT_FLOAT_EQ(sp2->yaw_rate, sp.yaw_rate);
  EXPECT_EQ(frames[0].sysid, 2);
  EXPECT_EQ(frames[0].compid, mav::kMavCompIdOnboardComputer);
  const auto arm2 = mav::Decode<mav::CommandLong>(frames[1]);
  ASSERT_TRUE(arm2);
  EXPECT_EQ(arm2->command, mav::kMavCmdComponentArmDisarm);
  EXPECT_FLOAT_EQ(arm2->param1, 1);
  EXPECT_EQ(autopilot.bytes_received(), companion.bytes_sent());

  // The plain reader saw PX4's set-point: velocity NED (north 2, east 1, down -3), the rest NaN.
  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  ASSERT_EQ(dds_take(plain, samples, &info, 1, 1), 1);
  const auto* t = static_cast<const px4::TrajectorySetpoint*>(samples[0]);
  EXPECT_FLOAT_EQ(t->velocity[0], 2);
  EXPECT_FLOAT_EQ(t->velocity[1], 1);
  EXPECT_FLOAT_EQ(t->velocity[2], -3);
  EXPECT_TRUE(std::isnan(t->position[0]));
  EXPECT_EQ(t->timestamp, 4'000'000u);
  dds_return_loan(plain, samples, 1);
}

class Px4DdsLinkOtherDomain : public Px4DdsLinkTest {
  int Offset() const override { return 1; }
};

TEST_F(Px4DdsLinkOtherDomain, StateAndAcksReachTheCompanionAsPx4ReportsThem) {
  Px4DdsLink autopilot(autopilot_pp_, "", Px4DdsSide::kAutopilot, 1);
  Px4DdsLink companion(companion_pp_, "", Px4DdsSide::kCompanion, 1);
  dds_sleepfor(DDS_MSECS(300));
  mav::Encoder enc(1, mav::kMavCompIdAutopilot1);
  mav::Heartbeat hb;
  hb.base_mode = mav::kMavModeFlagCustomModeEnabled | mav::kMavModeFlagSafetyArmed;
  hb.custom_mode = CustomMode(Autopilot::kPx4, AutopilotMode::kOffboard);
  mav::AttitudeQuaternion q;
  q.time_boot_ms = 900;
  q.q1 = 0.5F, q.q2 = 0.5F, q.q3 = 0.5F, q.q4 = 0.5F;
  mav::LocalPositionNed p;
  p.time_boot_ms = 1000;
  p.x = 5, p.y = -1, p.z = -2;
  mav::ExtendedSysState es;
  es.landed_state = mav::kMavLandedStateInAir;
  mav::CommandAck ack;
  ack.command = mav::kMavCmdComponentArmDisarm;
  ack.result = mav::kMavResultAccepted;
  std::vector<std::uint8_t> out;
  for (const auto& f : {enc.Encode(hb, 0), enc.Encode(q, 0), enc.Encode(p, 0), enc.Encode(es, 0), enc.Encode(ack, 0)})
    out.insert(out.end(), f.begin(), f.end());
  autopilot.Send(out);

  const std::vector<mav::Frame> frames = ReceiveFrames(companion, autopilot.bytes_sent());
  std::optional<mav::Heartbeat> hb2;
  std::optional<mav::LocalPositionNed> p2;
  std::optional<mav::AttitudeQuaternion> q2;
  std::optional<mav::ExtendedSysState> es2;
  std::optional<mav::CommandAck> ack2;
  for (const mav::Frame& f : frames) {
    EXPECT_EQ(f.sysid, 1);
    EXPECT_EQ(f.compid, mav::kMavCompIdAutopilot1);
    if (auto m = mav::Decode<mav::Heartbeat>(f)) hb2 = m;
    if (auto m = mav::Decode<mav::LocalPositionNed>(f)) p2 = m;
    if (auto m = mav::Decode<mav::AttitudeQuaternion>(f)) q2 = m;
    if (auto m = mav::Decode<mav::ExtendedSysState>(f)) es2 = m;
    if (auto m = mav::Decode<mav::CommandAck>(f)) ack2 = m;
  }
  ASSERT_TRUE(hb2 && p2 && q2 && es2 && ack2) << frames.size() << " frames";
  EXPECT_EQ(ModeOf(Autopilot::kPx4, hb2->custom_mode), AutopilotMode::kOffboard);
  EXPECT_TRUE(hb2->base_mode & mav::kMavModeFlagSafetyArmed);
  EXPECT_EQ(hb2->autopilot, mav::kMavAutopilotPx4);
  EXPECT_FLOAT_EQ(p2->x, 5);
  EXPECT_FLOAT_EQ(p2->z, -2);
  EXPECT_EQ(p2->time_boot_ms, 1000u);
  EXPECT_FLOAT_EQ(q2->q3, 0.5F);  // the attitude that came before the position
  EXPECT_EQ(es2->landed_state, mav::kMavLandedStateInAir);
  EXPECT_EQ(ack2->result, mav::kMavResultAccepted);
  EXPECT_EQ(companion.bytes_received(), autopilot.bytes_sent());
  EXPECT_EQ(companion.Describe(), "px4:dds (companion)");
}

}  // namespace
}  // namespace interceptor::vehicle
