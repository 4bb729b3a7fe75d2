// PX4's DDS topics across DDS vendors, on loopback: our backend's companion end (Px4DdsLink on
// Cyclone DDS, types by idlc) against a PX4 stand-in on eProsima Fast DDS, the middleware of
// PX4's uXRCE-DDS agent, whose types fastddsgen generated from the same idl/px4_msgs.idl
// (fastdds_px4_peer.cc). The peer reads our trajectory_setpoint, offboard_control_mode and
// vehicle_command and writes a vehicle_odometry whose velocity is the set-point it read; our
// backend reads that odometry. Both directions, every field compared: the wire (RTPS, XCDR1 of
// final types), the type names and the QoS of PX4's bridge agree between the two vendors.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "vehicle/mavlink_vehicle.h"
#include "vehicle/px4_dds_link.h"

extern char** environ;

namespace interceptor::vehicle {
namespace {

namespace mav = interceptor::mavlink;
using Clock = std::chrono::steady_clock;

constexpr int kDomain = 204;                // the px4 suites' range (200 and up)
constexpr double kPeerSeconds = 20.0;       // the peer's own bound on its loop
constexpr double kDiscoverySeconds = 15.0;  // [s] wall: the most the test waits for the odometry

// The Fast DDS peer as a child process, stopped by its id.
class Peer {
 public:
  explicit Peer(const std::string& dir) : out_(dir + "/peer.jsonl") {
    std::vector<std::string> args = {FASTDDS_PX4_PEER, std::to_string(kDomain), "px4_1", std::to_string(kPeerSeconds)};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const std::string err = dir + "/peer.err";
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    started_ = posix_spawn(&pid_, FASTDDS_PX4_PEER, &fa, nullptr, argv.data(), environ) == 0;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Peer() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;
  bool started() const { return started_; }
  // Its exit status once it has exited, or nullopt while it runs.
  std::optional<int> Exited() {
    int status = 0;
    if (pid_ <= 0 || waitpid(pid_, &status, WNOHANG) != pid_) return std::nullopt;
    pid_ = 0;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  // What it printed: one JSON object a sample it read.
  std::vector<nlohmann::json> Samples() const {
    std::vector<nlohmann::json> out;
    std::ifstream in(out_);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) out.push_back(nlohmann::json::parse(line));
    return out;
  }

 private:
  std::string out_;
  pid_t pid_ = 0;
  bool started_ = false;
};

std::optional<nlohmann::json> First(const std::vector<nlohmann::json>& samples, const std::string& topic) {
  for (const auto& s : samples)
    if (s.at("topic") == topic) return s;
  return std::nullopt;
}

TEST(FastDdsInterop, Px4TopicsCrossFromCycloneToFastDdsAndBack) {
  const std::string dir = std::string(TEST_OUT_DIR) + "/fastdds_interop";
  std::filesystem::create_directories(dir);
  setenv("CYCLONEDDS_URI",
         ("file://" + std::string(INTERCEPTOR_SOURCE_DIR) + "/config/dds/cyclonedds-loopback.xml").c_str(), 1);
  Peer peer(dir);
  ASSERT_TRUE(peer.started()) << FASTDDS_PX4_PEER;
  const dds_entity_t participant = dds_create_participant(kDomain, nullptr, nullptr);
  ASSERT_GT(participant, 0);
  std::optional<mav::LocalPositionNed> position;
  std::optional<mav::AttitudeQuaternion> attitude;
  {
    Px4DdsLink companion(participant, "px4_1", Px4DdsSide::kCompanion, 2);
    mav::Encoder enc(2, mav::kMavCompIdOnboardComputer);
    mav::Parser parser;
    // North-east-up (1, 2, 3) m/s in W: north 2, east 1, down -3 in NED.
    const Vec3 v_W(1, 2, 3);
    const Clock::time_point t0 = Clock::now();
    for (double t_s = 4.0;
         !(position && position->vx == 2.0F) && Clock::now() - t0 < std::chrono::duration<double>(kDiscoverySeconds);
         t_s += 0.05) {
      companion.Send(enc.Encode(VelocitySetpoint(2, v_W, 0.25, t_s), 0));
      std::vector<std::uint8_t> bytes;
      companion.Receive(bytes, 0.05);
      std::vector<mav::Frame> frames;
      parser.Feed(bytes, frames);
      for (const mav::Frame& f : frames) {
        if (auto p = mav::Decode<mav::LocalPositionNed>(f)) position = p;
        if (auto q = mav::Decode<mav::AttitudeQuaternion>(f)) attitude = q;
      }
    }
    // NAV_LAND ends the peer's loop; the command's reader is best effort, so it is sent until the
    // peer has exited.
    mav::CommandLong land;
    land.target_system = 2;
    land.target_component = mav::kMavCompIdAutopilot1;
    land.command = mav::kMavCmdNavLand;
    std::optional<int> exit;
    for (int i = 0; i < 100 && !exit; ++i) {
      companion.Send(enc.Encode(land, 0));
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      exit = peer.Exited();
    }
    ASSERT_EQ(exit, 0) << "the peer did not read NAV_LAND: " << dir << "/peer.err";
  }
  dds_delete(participant);

  // Fast DDS -> Cyclone: the odometry PX4's stand-in wrote, as our backend reads it.
  ASSERT_TRUE(position) << "no vehicle_odometry from the Fast DDS peer";
  EXPECT_FLOAT_EQ(position->x, 10);
  EXPECT_FLOAT_EQ(position->y, 20);
  EXPECT_FLOAT_EQ(position->z, -5);
  EXPECT_FLOAT_EQ(position->vx, 2);
  EXPECT_FLOAT_EQ(position->vy, 1);
  EXPECT_FLOAT_EQ(position->vz, -3);
  ASSERT_TRUE(attitude);
  EXPECT_FLOAT_EQ(attitude->q1, 1);
  EXPECT_FLOAT_EQ(attitude->q4, 0);

  // Cyclone -> Fast DDS: what the peer read, field for field.
  const std::vector<nlohmann::json> samples = peer.Samples();
  const auto sp = First(samples, "trajectory_setpoint");
  ASSERT_TRUE(sp) << "the peer read no trajectory_setpoint";
  EXPECT_EQ(sp->at("velocity"), nlohmann::json::parse("[2,1,-3]"));
  EXPECT_EQ(sp->at("position"), nlohmann::json::parse("[null,null,null]"));
  EXPECT_EQ(sp->at("acceleration"), nlohmann::json::parse("[null,null,null]"));
  EXPECT_TRUE(sp->at("yaw").is_null());
  EXPECT_FLOAT_EQ(sp->at("yawspeed").get<float>(), -0.25F);  // yaw rate about up in W is about down negated
  // PX4's microseconds: the set-points went out from 4 s of the companion's clock on.
  EXPECT_GE(sp->at("timestamp").get<std::uint64_t>(), 4'000'000u);
  const auto mode = First(samples, "offboard_control_mode");
  ASSERT_TRUE(mode) << "the peer read no offboard_control_mode";
  EXPECT_EQ(mode->at("velocity"), 1);
  EXPECT_EQ(mode->at("position"), 0);
  EXPECT_EQ(mode->at("attitude"), 0);
  const auto cmd = First(samples, "vehicle_command");
  ASSERT_TRUE(cmd) << "the peer read no vehicle_command";
  EXPECT_EQ(cmd->at("command"), mav::kMavCmdNavLand);
  EXPECT_EQ(cmd->at("target_system"), 2);
  EXPECT_EQ(cmd->at("target_component"), mav::kMavCompIdAutopilot1);
  EXPECT_EQ(cmd->at("source_system"), 2);
  EXPECT_EQ(cmd->at("source_component"), mav::kMavCompIdOnboardComputer);
  EXPECT_EQ(cmd->at("from_external"), 1);
}

}  // namespace
}  // namespace interceptor::vehicle
