#include <gtest/gtest.h>

#include <cstdlib>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include "tests/vehicle/vehicle_bench.h"
#include "vehicle/byte_link.h"
#include "vehicle/px4_dds_link.h"

namespace interceptor::vehicle {
namespace {
using testing::Bench;
using testing::Mode;
using testing::Takeoff;
using testing::Velocity;

const Vec3 kStart(4, -2, 0.25);  // the centre rests 0.25 m above the ground: home

// Take off, fly north-east-up in W, hold, land and disarm: through each autopilot's own sequence.
void FliesAWholeFlight(Bench& b, Autopilot a) {
  SCOPED_TRACE(ToString(a));
  double asked_of_physics = 0;  // the take-off height the autopilot gave the vehicle, above home
  ASSERT_TRUE(b.FlyUntil(Takeoff(3), 20,
                         [&] {
                           if (b.physics.mode == FlightMode::kTakeoff) asked_of_physics = b.physics.takeoff_altitude;
                           const VehicleState s = b.companion.State(b.t);
                           return s.airborne && std::abs(s.p_W.z() - kStart.z() - 3) < 0.2;
                         }))
      << "take-off not done: mode " << ToString(b.autopilot.mode()) << ", z " << b.body.s.p_W.z();
  EXPECT_TRUE(b.autopilot.armed());
  // ArduPilot climbs to the asked height; PX4 to MIS_TAKEOFF_ALT, then by set-points.
  EXPECT_DOUBLE_EQ(asked_of_physics, a == Autopilot::kArduPilot ? 3.0 : 2.5);
  b.Fly(Takeoff(3), 3.0);
  EXPECT_NEAR(b.body.s.p_W.z() - kStart.z(), 3.0, 0.16);  // within the take-off's tolerance

  // North-east-up in W (ENU: +y north, +x east, +z up) is x>0, y>0, z<0 in the autopilot's NED.
  const Vec3 v_W(1.0, 2.0, 0.5);
  b.Fly(Velocity(v_W, 0.3), 2.0);
  EXPECT_EQ(b.autopilot.mode(), AutopilotMode::kOffboard);
  EXPECT_EQ(b.physics.mode, FlightMode::kVelocity);
  EXPECT_NEAR((b.physics.v_W - v_W).norm(), 0, 1e-6);
  EXPECT_NEAR(b.physics.yaw_rate, 0.3, 1e-6);
  const Vec3 p_N = EnuToNed(b.body.s.p_W - kStart);
  EXPECT_GT(p_N.x(), 2.0);   // north
  EXPECT_GT(p_N.y(), 1.0);   // east
  EXPECT_LT(p_N.z(), -3.5);  // up: above the take-off altitude
  // The companion reads the same place back in W, origin and all.
  EXPECT_LT((b.companion.State(b.t).p_W - b.body.s.p_W).norm(), 0.05);
  EXPECT_NEAR(b.companion.State(b.t).yaw, b.body.s.yaw, 1e-3);

  b.Fly(Mode(FlightMode::kHold), 1.0);
  EXPECT_EQ(b.autopilot.mode(), AutopilotMode::kHold);
  EXPECT_EQ(b.physics.mode, FlightMode::kHold);

  ASSERT_TRUE(b.FlyUntil(Mode(FlightMode::kLand), 20, [&] {
    const VehicleState s = b.companion.State(b.t);
    return !s.armed && !s.airborne;
  })) << "not landed and disarmed";
  EXPECT_EQ(b.companion.parser_stats().bad_checksum, 0u);
  EXPECT_GT(b.companion.bytes_sent(), 0u);
}

void FliesAWholeFlight(Autopilot a) {
  Bench b(a, kStart);
  FliesAWholeFlight(b, a);
}

TEST(MavlinkVehicle, FliesAWholeFlightOnPx4) { FliesAWholeFlight(Autopilot::kPx4); }
TEST(MavlinkVehicle, FliesAWholeFlightOnArduPilot) { FliesAWholeFlight(Autopilot::kArduPilot); }

TEST(MavlinkVehicle, SendsNoSetpointFromAStaleStateAndPx4HoldsThenLands) {
  Bench b(Autopilot::kPx4, kStart);
  ASSERT_TRUE(
      b.FlyUntil(Takeoff(3), 20, [&] { return std::abs(b.companion.State(b.t).p_W.z() - kStart.z() - 3) < 0.2; }));
  b.Fly(Velocity(Vec3(1, 0, 0)), 1.0);
  ASSERT_EQ(b.autopilot.mode(), AutopilotMode::kOffboard);
  const auto setpoints = b.autopilot.stats().setpoints;
  b.downlink = false;  // the companion hears nothing more
  const double cut_at = b.t;
  b.Fly(Velocity(Vec3(1, 0, 0)), 0.5);
  EXPECT_EQ(b.companion.Health(b.t), LinkHealth::kStale);
  EXPECT_LE(b.autopilot.stats().setpoints - setpoints, 12u);  // only until the state is 0.2 s old
  ASSERT_TRUE(b.FlyUntil(Velocity(Vec3(1, 0, 0)), 3, [&] { return b.autopilot.mode() == AutopilotMode::kHold; }));
  const double to_hold = b.t - cut_at;
  EXPECT_GT(to_hold, 1.0);  // COM_OF_LOSS_T after the last set-point (0.2 s after the cut)
  EXPECT_LT(to_hold, 1.4);
  EXPECT_EQ(b.physics.mode, FlightMode::kHold);
  ASSERT_TRUE(b.FlyUntil(Velocity(Vec3(1, 0, 0)), 7, [&] { return b.autopilot.mode() == AutopilotMode::kLand; }));
  EXPECT_NEAR(b.t - cut_at - to_hold, 5.0, 0.1);  // COM_FAIL_ACT_T
  EXPECT_EQ(b.companion.Health(b.t), LinkHealth::kLost);
}

TEST(MavlinkVehicle, ALostLinkStopsArduPilotAfterGuidedTimeout) {
  Bench b(Autopilot::kArduPilot, kStart);
  ASSERT_TRUE(
      b.FlyUntil(Takeoff(3), 20, [&] { return std::abs(b.companion.State(b.t).p_W.z() - kStart.z() - 3) < 0.2; }));
  b.Fly(Velocity(Vec3(1, 0, 0)), 1.0);
  ASSERT_EQ(b.physics.mode, FlightMode::kVelocity);
  b.downlink = false;
  const double cut_at = b.t;
  ASSERT_TRUE(b.FlyUntil(Velocity(Vec3(1, 0, 0)), 5, [&] { return b.physics.mode == FlightMode::kHold; }));
  EXPECT_NEAR(b.t - cut_at, 3.2, 0.05);  // the state's 0.2 s, then GUIDED_POSVEL_TIMEOUT_MS
  EXPECT_EQ(b.autopilot.mode(), AutopilotMode::kOffboard);
  EXPECT_EQ(b.autopilot.stats().guided_timeouts, 1u);
}

TEST(MavlinkVehicle, RefusesToArmOutsideTheFenceOrWithoutAFreshState) {
  MavlinkVehicleOptions o = Bench::Options(Autopilot::kPx4, kStart, std::nullopt);
  MavlinkVehicle never_heard(o);
  EXPECT_NE(never_heard.ArmRefusal(0).find("not fresh"), std::string::npos);

  Bench b(Autopilot::kPx4, kStart);
  b.Fly(Mode(FlightMode::kHold), 0.5);
  EXPECT_EQ(b.companion.ArmRefusal(b.t), "");
  Bench outside(Autopilot::kPx4, kStart);
  outside.companion = MavlinkVehicle([&] {
    MavlinkVehicleOptions f = Bench::Options(Autopilot::kPx4, kStart, std::nullopt);
    f.position_allowed = [](const Vec3& p_W) { return p_W.x() < 0; };
    return f;
  }());
  outside.Fly(Takeoff(3), 2.0);
  EXPECT_NE(outside.companion.ArmRefusal(outside.t).find("geo-fence"), std::string::npos);
  EXPECT_FALSE(outside.autopilot.armed());
}

TEST(MavlinkVehicle, ASignedLinkFlies) {
  mavlink::SigningKey key;
  key.secret.fill(0x42);
  key.link_id = 1;
  Bench b(Autopilot::kArduPilot, kStart, key);
  EXPECT_TRUE(b.FlyUntil(Takeoff(3), 20, [&] { return std::abs(b.body.s.p_W.z() - kStart.z() - 3) < 0.2; }));
  EXPECT_EQ(b.autopilot.parser_stats().bad_signature, 0u);
  EXPECT_GT(b.autopilot.parser_stats().frames, 0u);
}

// Bytes one way through a transport: sent on `from`, all of them received on `to` (loopback and a
// pseudo-terminal lose nothing; a lockstep waits the same way for the count its peer stated).
Bench::Pipe Through(ByteLink& from, ByteLink& to) {
  return [&from, &to](const std::vector<std::uint8_t>& bytes) {
    from.Send(bytes);
    std::vector<std::uint8_t> got;
    EXPECT_TRUE(to.ReceiveUntil(got, from.bytes_sent(), 2.0)) << from.Describe() << " -> " << to.Describe();
    return got;
  };
}

// The whole flight over UDP on loopback, each end as a user would name it: the companion listens
// (mavlink:udpin://127.0.0.1:PORT, as for PX4 SITL's 14540) and the autopilot sends to it.
void FliesAWholeFlightOverUdp(Autopilot a) {
  UdpLink companion_end({"127.0.0.1", 0, "", 0});
  UdpLink autopilot_end({"127.0.0.1", 0, "127.0.0.1", companion_end.local_port()});
  Bench b(a, kStart);
  b.down_pipe = Through(autopilot_end, companion_end);
  b.up_pipe = Through(companion_end, autopilot_end);
  FliesAWholeFlight(b, a);
  EXPECT_EQ(companion_end.bytes_received(), autopilot_end.bytes_sent());
  // Until the autopilot is heard the companion has no one to answer: what it said is dropped.
  EXPECT_EQ(companion_end.bytes_sent() + companion_end.bytes_dropped(), b.companion.bytes_sent());
}
TEST(MavlinkVehicle, FliesAWholeFlightOverUdpOnPx4) { FliesAWholeFlightOverUdp(Autopilot::kPx4); }

// The whole flight on PX4 over its DDS topics on loopback (two participants of one domain): the
// companion's state machine and PX4's rules as over MAVLink, the wire PX4's.
TEST(MavlinkVehicle, FliesAWholeFlightOverPx4DdsTopics) {
  setenv("CYCLONEDDS_URI",
         ("file://" + std::string(INTERCEPTOR_SOURCE_DIR) + "/config/dds/cyclonedds-loopback.xml").c_str(), 1);
  const dds_entity_t companion_pp = dds_create_participant(202, nullptr, nullptr);
  const dds_entity_t autopilot_pp = dds_create_participant(202, nullptr, nullptr);
  ASSERT_GT(companion_pp, 0);
  ASSERT_GT(autopilot_pp, 0);
  {
    Px4DdsLink companion_end(companion_pp, "", Px4DdsSide::kCompanion, 1);
    Px4DdsLink autopilot_end(autopilot_pp, "", Px4DdsSide::kAutopilot, 1);
    dds_sleepfor(DDS_MSECS(300));  // discovery
    Bench b(Autopilot::kPx4, kStart);
    b.down_pipe = Through(autopilot_end, companion_end);
    b.up_pipe = Through(companion_end, autopilot_end);
    FliesAWholeFlight(b, Autopilot::kPx4);
    EXPECT_EQ(companion_end.bytes_received(), autopilot_end.bytes_sent());
    EXPECT_EQ(autopilot_end.bytes_received(), companion_end.bytes_sent());
  }
  dds_delete(companion_pp);
  dds_delete(autopilot_pp);
}
TEST(MavlinkVehicle, FliesAWholeFlightOverUdpOnArduPilot) { FliesAWholeFlightOverUdp(Autopilot::kArduPilot); }

// A pseudo-terminal's controlling side as a ByteLink: the autopilot's end of the serial line.
class SerialFd final : public ByteLink {
 public:
  explicit SerialFd(int fd) : fd_(fd) {}
  ~SerialFd() override { close(fd_); }
  SerialFd(const SerialFd&) = delete;
  SerialFd& operator=(const SerialFd&) = delete;
  void Send(std::span<const std::uint8_t> bytes) override {
    for (std::size_t at = 0; at < bytes.size();) {
      const ssize_t n = write(fd_, bytes.data() + at, bytes.size() - at);
      ASSERT_GT(n, 0);
      at += static_cast<std::size_t>(n);
    }
    bytes_sent_ += bytes.size();
  }
  std::size_t Receive(std::vector<std::uint8_t>& out, double timeout_s) override {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(timeout_s * 1000)) <= 0) return 0;
    std::uint8_t buf[4096];
    const ssize_t n = read(fd_, buf, sizeof buf);
    if (n <= 0) return 0;
    out.insert(out.end(), buf, buf + n);
    bytes_received_ += static_cast<std::uint64_t>(n);
    return static_cast<std::size_t>(n);
  }
  std::string Describe() const override { return "pty"; }

 private:
  int fd_;
};

// The whole flight over a serial line at 921600 baud: the companion opens the pseudo-terminal's
// device as it would /dev/ttyUSB0; the autopilot's end is the terminal's other side.
TEST(MavlinkVehicle, FliesAWholeFlightOverASerialLine) {
  int autopilot_fd = -1, device_fd = -1;
  char name[256] = {};
  ASSERT_EQ(openpty(&autopilot_fd, &device_fd, name, nullptr, nullptr), 0);
  {
    const VehicleEndpoint e = ParseVehicleEndpoint(std::string("mavlink:serial:") + name + ":921600");
    const std::unique_ptr<ByteLink> companion_end = OpenByteLink(e);
    close(device_fd);  // the link holds its own descriptor of the device
    SerialFd autopilot_end(autopilot_fd);
    Bench b(Autopilot::kArduPilot, kStart);
    b.down_pipe = Through(autopilot_end, *companion_end);
    b.up_pipe = Through(*companion_end, autopilot_end);
    FliesAWholeFlight(b, Autopilot::kArduPilot);
    EXPECT_EQ(companion_end->bytes_dropped(), 0u);
  }
}

}  // namespace
}  // namespace interceptor::vehicle
