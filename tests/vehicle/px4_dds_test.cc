// PX4's DDS interface (v1.15.4): the names and QoS PX4's bridge uses, and the bridge between its
// uORB messages and the MAVLink messages, both ways, with the frames checked end to end.
#include "vehicle/px4_dds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/frames.h"
#include "vehicle/mavlink_vehicle.h"

namespace interceptor::vehicle::px4 {
namespace {

namespace mav = interceptor::mavlink;

TEST(Px4Dds, TopicsAreNamedAsPx4AndRos2NameThem) {
  EXPECT_EQ(DdsTopicName(Topic::kTrajectorySetpoint, ""), "rt/fmu/in/trajectory_setpoint");
  EXPECT_EQ(DdsTopicName(Topic::kVehicleOdometry, "px4_1"), "rt/px4_1/fmu/out/vehicle_odometry");
  EXPECT_STREQ(DdsTypeName(Topic::kVehicleStatus), "px4_msgs::msg::dds_::VehicleStatus_");
  // The generated types carry the same names.
  EXPECT_STREQ(px4_msgs_msg_dds__OffboardControlMode__desc.m_typename, DdsTypeName(Topic::kOffboardControlMode));
  EXPECT_STREQ(px4_msgs_msg_dds__TrajectorySetpoint__desc.m_typename, DdsTypeName(Topic::kTrajectorySetpoint));
  EXPECT_STREQ(px4_msgs_msg_dds__VehicleCommand__desc.m_typename, DdsTypeName(Topic::kVehicleCommand));
  EXPECT_STREQ(px4_msgs_msg_dds__VehicleCommandAck__desc.m_typename, DdsTypeName(Topic::kVehicleCommandAck));
  EXPECT_STREQ(px4_msgs_msg_dds__VehicleOdometry__desc.m_typename, DdsTypeName(Topic::kVehicleOdometry));
  EXPECT_STREQ(px4_msgs_msg_dds__VehicleStatus__desc.m_typename, DdsTypeName(Topic::kVehicleStatus));
  EXPECT_STREQ(px4_msgs_msg_dds__VehicleLandDetected__desc.m_typename, DdsTypeName(Topic::kVehicleLandDetected));
  int in = 0;
  for (Topic t : kTopics) {
    const std::string name = DdsTopicName(t, "");
    EXPECT_EQ(ToAutopilot(t), name.rfind("rt/fmu/in/", 0) == 0) << name;
    in += ToAutopilot(t);
  }
  EXPECT_EQ(in, 3);
}

// PX4's multi-vehicle convention: instance N is system N + 1 under px4_N, instance 0 has none.
TEST(Px4Dds, InstancesAreNamespacedAndNumberedAsPx4Does) {
  EXPECT_EQ(NamespaceOfInstance(0), "");
  EXPECT_EQ(NamespaceOfInstance(2), "px4_2");
  EXPECT_EQ(SystemIdOfNamespace(""), 1);
  EXPECT_EQ(SystemIdOfNamespace("px4_1"), 2);
  EXPECT_EQ(SystemIdOfNamespace("px4_12"), 13);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(SystemIdOfNamespace(NamespaceOfInstance(i)), i + 1);
  for (const char* other : {"px4_", "px4_x", "drone7", "px4_9999"}) EXPECT_EQ(SystemIdOfNamespace(other), 1) << other;
}

// DDS matches a writer to a reader only when the writer offers at least what the reader asks:
// reliable >= best effort, transient local >= volatile.
bool Compatible(const Qos& writer, const Qos& reader) {
  return (writer.reliable || !reader.reliable) && (writer.transient_local || !reader.transient_local);
}

TEST(Px4Dds, EveryWriterMatchesEveryReaderItMeets) {
  for (Topic t : kTopics) {
    const Qos writer = ToAutopilot(t) ? CompanionQos(t) : AutopilotQos(t);
    const Qos reader = ToAutopilot(t) ? AutopilotQos(t) : CompanionQos(t);
    EXPECT_TRUE(Compatible(writer, reader)) << DdsTopicName(t, "");
    // PX4's fmu/out is best effort: a reader asking for reliable would never match.
    if (!ToAutopilot(t)) {
      EXPECT_FALSE(CompanionQos(t).reliable) << DdsTopicName(t, "");
    }
  }
}

// Commanded north, east and up in W: PX4 is told north, east and down in NED, nothing else.
TEST(Px4Dds, AVelocityInWIsPx4sNedVelocityAndTheRestNaN) {
  const Vec3 v_W(/*east=*/1.0, /*north=*/2.0, /*up=*/3.0);
  const mav::SetPositionTargetLocalNed sp = VelocitySetpoint(1, v_W, /*yaw_rate=*/0.5, 12.0);
  const TrajectorySetpoint t = ToTrajectorySetpoint(sp, 12'000'000);
  EXPECT_EQ(t.timestamp, 12'000'000u);
  EXPECT_FLOAT_EQ(t.velocity[0], 2.0F);   // north
  EXPECT_FLOAT_EQ(t.velocity[1], 1.0F);   // east
  EXPECT_FLOAT_EQ(t.velocity[2], -3.0F);  // down
  EXPECT_FLOAT_EQ(t.yawspeed, static_cast<float>(YawRateEnuToNed(0.5)));
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isnan(t.position[i]));
    EXPECT_TRUE(std::isnan(t.acceleration[i]));
    EXPECT_TRUE(std::isnan(t.jerk[i]));
  }
  EXPECT_TRUE(std::isnan(t.yaw));
  const OffboardControlMode m = VelocityControlMode(12'000'000);
  EXPECT_TRUE(m.velocity);
  EXPECT_FALSE(m.position || m.acceleration || m.attitude || m.body_rate || m.thrust_and_torque || m.direct_actuator);
  // And PX4's reading of it is the set-point the emulated autopilot flies.
  const mav::SetPositionTargetLocalNed back = FromTrajectorySetpoint(t, 1);
  EXPECT_EQ(back.type_mask, mav::kVelocityYawRateMask);
  EXPECT_EQ(back.coordinate_frame, mav::kMavFrameLocalNed);
  EXPECT_FLOAT_EQ(back.vx, sp.vx);
  EXPECT_FLOAT_EQ(back.vy, sp.vy);
  EXPECT_FLOAT_EQ(back.vz, sp.vz);
  EXPECT_FLOAT_EQ(back.yaw_rate, sp.yaw_rate);
  EXPECT_EQ(back.time_boot_ms, 12000u);
}

TEST(Px4Dds, CommandsKeepTheirNumberParametersAndSender) {
  mav::CommandLong c;
  c.target_system = 2;
  c.target_component = 1;
  c.command = mav::kMavCmdNavTakeoff;
  c.confirmation = 1;
  c.param7 = 3.5F;
  c.param5 = 47.25F;
  const VehicleCommand v = ToVehicleCommand(c, 5'000'000, 2, mav::kMavCompIdOnboardComputer);
  EXPECT_EQ(v.command, 22u);
  EXPECT_EQ(v.source_system, 2);
  EXPECT_EQ(v.source_component, mav::kMavCompIdOnboardComputer);
  EXPECT_TRUE(v.from_external);
  EXPECT_DOUBLE_EQ(v.param5, 47.25);
  const mav::CommandLong back = FromVehicleCommand(v);
  EXPECT_EQ(back.command, c.command);
  EXPECT_EQ(back.target_system, c.target_system);
  EXPECT_EQ(back.confirmation, c.confirmation);
  EXPECT_FLOAT_EQ(back.param7, 3.5F);
  mav::CommandAck a;
  a.command = mav::kMavCmdDoSetMode;
  a.result = mav::kMavResultTemporarilyRejected;
  a.target_system = 2;
  a.target_component = mav::kMavCompIdOnboardComputer;
  const mav::CommandAck a2 = FromAck(ToAck(a, 1));
  EXPECT_EQ(a2.command, a.command);
  EXPECT_EQ(a2.result, a.result);
  EXPECT_EQ(a2.target_component, a.target_component);
}

TEST(Px4Dds, EveryModeAndArmingStateSurvivesVehicleStatus) {
  for (AutopilotMode m : {AutopilotMode::kOffboard, AutopilotMode::kTakeoff, AutopilotMode::kHold, AutopilotMode::kLand,
                          AutopilotMode::kManual})
    for (bool armed : {false, true}) {
      mav::Heartbeat hb;
      hb.base_mode =
          static_cast<std::uint8_t>(mav::kMavModeFlagCustomModeEnabled | (armed ? mav::kMavModeFlagSafetyArmed : 0));
      hb.custom_mode = CustomMode(Autopilot::kPx4, m);
      const VehicleStatus s = ToStatus(hb, 3, 7);
      EXPECT_EQ(s.system_id, 3);
      EXPECT_EQ(s.arming_state, armed ? kArmingStateArmed : kArmingStateDisarmed);
      EXPECT_EQ(ModeOfNavState(s.nav_state), m) << ToString(m);
      const mav::Heartbeat back = FromStatus(s);
      EXPECT_EQ(ModeOf(Autopilot::kPx4, back.custom_mode), m) << ToString(m);
      EXPECT_EQ((back.base_mode & mav::kMavModeFlagSafetyArmed) != 0, armed);
    }
  EXPECT_EQ(NavStateOf(AutopilotMode::kOffboard), 14);
  EXPECT_EQ(NavStateOf(AutopilotMode::kLand), 18);
  mav::Heartbeat dead;
  dead.system_status = mav::kMavStateFlightTermination;
  EXPECT_EQ(FromStatus(ToStatus(dead, 1, 0)).system_status, mav::kMavStateFlightTermination);
}

TEST(Px4Dds, OdometryAndLandingCarryTheStateBothWays) {
  mav::LocalPositionNed p;
  p.x = 1, p.y = -2, p.z = -3.5F, p.vx = 0.5F, p.vy = 0.25F, p.vz = -1;
  mav::AttitudeQuaternion q;
  q.q1 = 0.5F, q.q2 = 0.5F, q.q3 = -0.5F, q.q4 = 0.5F;
  q.rollspeed = 0.1F, q.pitchspeed = -0.2F, q.yawspeed = 0.3F;
  const VehicleOdometry o = ToOdometry(p, q, 2'500'000);
  EXPECT_EQ(o.pose_frame, kPoseFrameNed);
  EXPECT_EQ(o.velocity_frame, kVelocityFrameNed);
  EXPECT_EQ(o.timestamp_sample, 2'500'000u);
  const auto [p2, q2] = FromOdometry(o);
  EXPECT_EQ(std::memcmp(&p2.x, &p.x, 6 * sizeof(float)), 0);
  EXPECT_EQ(p2.time_boot_ms, 2500u);
  EXPECT_FLOAT_EQ(q2.q1, q.q1);
  EXPECT_FLOAT_EQ(q2.q4, q.q4);
  EXPECT_FLOAT_EQ(q2.yawspeed, q.yawspeed);
  for (std::uint8_t state : {mav::kMavLandedStateOnGround, mav::kMavLandedStateInAir}) {
    mav::ExtendedSysState es;
    es.landed_state = state;
    EXPECT_EQ(FromLandDetected(ToLandDetected(es, 1)).landed_state, state);
  }
}

}  // namespace
}  // namespace interceptor::vehicle::px4
