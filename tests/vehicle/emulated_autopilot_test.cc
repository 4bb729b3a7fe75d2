#include <gtest/gtest.h>

#include "tests/vehicle/vehicle_bench.h"

namespace interceptor::vehicle {
namespace {
namespace mav = mavlink;

// A ground station's end written by hand: raw frames to the emulated autopilot, its answers read back.
struct Station {
  EmulatedAutopilot ap;
  mav::Encoder encoder;
  mav::Parser parser;
  VehicleState body;
  double t = 0;
  std::vector<mav::CommandAck> acks;

  explicit Station(Autopilot a, std::optional<mav::SigningKey> ap_key = std::nullopt,
                   std::optional<mav::SigningKey> our_key = std::nullopt)
      : ap(a, 1, Vec3::Zero(), ap_key), encoder(1, mav::kMavCompIdOnboardComputer, our_key), parser(ap_key) {}
  template <class M>
  void Send(const M& m) {
    ap.Receive(encoder.Encode(m, 1'767'225'600'000'000ULL + static_cast<std::uint64_t>(t * 1e6)), t);
  }
  VehicleCommand Tick() {
    t += 0.02;
    const VehicleCommand c = ap.Update(t, body);
    std::vector<mav::Frame> frames;
    parser.Feed(ap.Publish(t, body), frames);
    for (const auto& f : frames)
      if (auto a = mav::Decode<mav::CommandAck>(f)) acks.push_back(*a);
    return c;
  }
  std::uint8_t Ack(const mav::CommandLong& c) {
    acks.clear();
    Send(c);
    Tick();
    EXPECT_EQ(acks.size(), 1u);
    return acks.empty() ? 255 : acks.back().result;
  }
  void Setpoint(const Vec3& v_W) { Send(VelocitySetpoint(1, v_W, 0, t)); }
  // In the air, armed, in `m` (set up through the autopilot's own commands).
  void Airborne(Autopilot a) {
    if (a == Autopilot::kArduPilot) {
      EXPECT_EQ(Ack(SetModeCommand(a, AutopilotMode::kOffboard, 1)), mav::kMavResultAccepted);
    }
    EXPECT_EQ(Ack(Arm(true)), mav::kMavResultAccepted);
    body.armed = true;
    mav::CommandLong takeoff;
    takeoff.target_system = 1;
    takeoff.command = mav::kMavCmdNavTakeoff;
    takeoff.param7 = 3;
    EXPECT_EQ(Ack(takeoff), mav::kMavResultAccepted);
    body.airborne = true;
    body.p_W.z() = 3;
    Tick();  // take-off reached
  }
  static mav::CommandLong Arm(bool arm) {
    mav::CommandLong c;
    c.target_system = 1;
    c.command = mav::kMavCmdComponentArmDisarm;
    c.param1 = arm ? 1.0f : 0.0f;
    return c;
  }
};

TEST(EmulatedPx4, RefusesOffboardWithoutAPriorSetpointStream) {
  Station s(Autopilot::kPx4);
  s.Airborne(Autopilot::kPx4);
  ASSERT_EQ(s.ap.mode(), AutopilotMode::kHold);
  EXPECT_EQ(s.Ack(SetModeCommand(Autopilot::kPx4, AutopilotMode::kOffboard, 1)), mav::kMavResultTemporarilyRejected);
  // Two set-points in a second are not "more than 2 Hz".
  s.Setpoint(Vec3(1, 0, 0));
  for (int i = 0; i < 25; ++i) s.Tick();
  s.Setpoint(Vec3(1, 0, 0));
  EXPECT_EQ(s.Ack(SetModeCommand(Autopilot::kPx4, AutopilotMode::kOffboard, 1)), mav::kMavResultTemporarilyRejected);
  for (int i = 0; i < 60; ++i) {
    s.Setpoint(Vec3(1, 0, 0));
    s.Tick();
  }
  EXPECT_EQ(s.Ack(SetModeCommand(Autopilot::kPx4, AutopilotMode::kOffboard, 1)), mav::kMavResultAccepted);
  s.Setpoint(Vec3(1, 0, 0));
  const VehicleCommand c = s.Tick();
  EXPECT_EQ(c.mode, FlightMode::kVelocity);
  EXPECT_NEAR(c.v_W.x(), 1.0, 1e-6);
}

TEST(EmulatedPx4, AStoppedStreamHoldsThenLands) {
  Station s(Autopilot::kPx4);
  s.Airborne(Autopilot::kPx4);
  for (int i = 0; i < 60; ++i) {
    s.Setpoint(Vec3(0, 1, 0));
    s.Tick();
  }
  const double last = s.t - 0.02;  // the last set-point's arrival
  ASSERT_EQ(s.Ack(SetModeCommand(Autopilot::kPx4, AutopilotMode::kOffboard, 1)), mav::kMavResultAccepted);
  while (s.ap.mode() == AutopilotMode::kOffboard && s.t < last + 3) s.Tick();
  EXPECT_NEAR(s.t - last, 1.0, 0.03);  // COM_OF_LOSS_T
  EXPECT_EQ(s.Tick().mode, FlightMode::kHold);
  while (s.ap.mode() == AutopilotMode::kHold && s.t < last + 10) s.Tick();
  EXPECT_NEAR(s.t - last, 6.0, 0.05);  // then COM_FAIL_ACT_T
  EXPECT_EQ(s.Tick().mode, FlightMode::kLand);
  EXPECT_EQ(s.ap.stats().offboard_losses, 1u);
}

TEST(EmulatedArduPilot, GuidedSetpointsExpire) {
  Station s(Autopilot::kArduPilot);
  s.Airborne(Autopilot::kArduPilot);
  s.Setpoint(Vec3(2, 0, 0));
  EXPECT_EQ(s.Tick().mode, FlightMode::kVelocity);
  const double last = s.t;
  while (s.Tick().mode == FlightMode::kVelocity && s.t < last + 5) {
  }
  EXPECT_NEAR(s.t - last, 3.0, 0.03);                // GUIDED_POSVEL_TIMEOUT_MS
  EXPECT_EQ(s.ap.mode(), AutopilotMode::kOffboard);  // it stops, still in GUIDED
  EXPECT_EQ(s.ap.stats().guided_timeouts, 1u);
  s.Setpoint(Vec3(2, 0, 0));
  EXPECT_EQ(s.Tick().mode, FlightMode::kVelocity);
}

TEST(EmulatedAutopilot, RefusesToArmInTheAirAndToDisarmThere) {
  for (Autopilot a : {Autopilot::kPx4, Autopilot::kArduPilot}) {
    SCOPED_TRACE(ToString(a));
    Station s(a);
    if (a == Autopilot::kArduPilot) {
      // ArduPilot arms in GUIDED only.
      EXPECT_EQ(s.Ack(Station::Arm(true)), mav::kMavResultFailed);
    }
    s.Airborne(a);
    EXPECT_EQ(s.Ack(Station::Arm(true)), mav::kMavResultDenied);
    EXPECT_EQ(s.Ack(Station::Arm(false)), mav::kMavResultDenied);
    EXPECT_TRUE(s.ap.armed());
  }
  // A vehicle armed on the ground and left there disarms itself.
  Station idle(Autopilot::kPx4);
  EXPECT_EQ(idle.Ack(Station::Arm(true)), mav::kMavResultAccepted);
  for (int i = 0; i < 520; ++i) idle.Tick();
  EXPECT_FALSE(idle.ap.armed());
}

TEST(EmulatedAutopilot, ASignedLinkRefusesUnsignedAndWronglySignedCommands) {
  mav::SigningKey key;
  key.secret.fill(0x33);
  mav::SigningKey wrong = key;
  wrong.secret[5] ^= 1;
  Station unsigned_gcs(Autopilot::kPx4, key, std::nullopt);
  unsigned_gcs.Send(Station::Arm(true));
  unsigned_gcs.Tick();
  EXPECT_FALSE(unsigned_gcs.ap.armed());
  EXPECT_EQ(unsigned_gcs.ap.parser_stats().unsigned_rejected, 1u);

  Station impostor(Autopilot::kPx4, key, wrong);
  impostor.Send(Station::Arm(true));
  impostor.Tick();
  EXPECT_FALSE(impostor.ap.armed());
  EXPECT_EQ(impostor.ap.parser_stats().bad_signature, 1u);

  Station owner(Autopilot::kPx4, key, key);
  EXPECT_EQ(owner.Ack(Station::Arm(true)), mav::kMavResultAccepted);
  EXPECT_TRUE(owner.ap.armed());
}

}  // namespace
}  // namespace interceptor::vehicle
