// The vehicle backends' cost per control tick: from the agent's command to the bytes on the wire
// (MAVLink: the companion's set-point, framed and checksummed, signed or not; PX4's DDS topics:
// the same set-point written as trajectory_setpoint and offboard_control_mode to a reader in
// another process), the autopilot's state back into W, and the round trip through the emulated
// autopilot. Items are ticks.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <optional>
#include <string>

#include "tests/vehicle/vehicle_bench.h"
#include "vehicle/byte_link.h"
#include "vehicle/px4_dds_link.h"

namespace {
using namespace interceptor;
using namespace interceptor::vehicle;

// A vehicle in OFFBOARD / GUIDED flying velocity set-points, after its take-off.
testing::Bench Flying(Autopilot a, std::optional<mavlink::SigningKey> key) {
  testing::Bench b(a, Vec3(0, 0, 0.25), key);
  b.FlyUntil(testing::Takeoff(3), 30, [&] { return std::abs(b.body.s.p_W.z() - 3.25) < 0.1; });
  b.Fly(testing::Velocity(Vec3(1, 0, 0)), 1.0);
  return b;
}

std::optional<mavlink::SigningKey> Key(bool signed_link) {
  if (!signed_link) return std::nullopt;
  mavlink::SigningKey k;
  k.secret.fill(0x5A);
  return k;
}

// The agent's decision to the wire: one tick's VehicleCommand through MavlinkVehicle::Command.
void BM_CommandToWire(benchmark::State& state) {
  testing::Bench b = Flying(Autopilot::kPx4, Key(state.range(0) != 0));
  VehicleCommand cmd = testing::Velocity(Vec3(1.0, 0.5, 0.1), 0.2);
  // The clock held at the last state's arrival: the state stays fresh, so every call sends its
  // set-point (a later clock would stop them after state_timeout_s, as it should).
  const double t = b.t;
  cmd.stamp = t;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto out = b.companion.Command(cmd, t);
    bytes += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}
BENCHMARK(BM_CommandToWire)->Arg(0)->Arg(1)->ArgName("signed");

// The same decision to MAVLink's wire on UDP: BM_CommandToWire's frame sent by UdpLink to a port
// on 127.0.0.1 (a socket of this process that nobody reads: the kernel drops what overflows it).
void BM_CommandToUdpWire(benchmark::State& state) {
  testing::Bench b = Flying(Autopilot::kPx4, std::nullopt);
  UdpLink listener({"127.0.0.1", 0, "", 0});
  UdpLink link({"", 0, "127.0.0.1", listener.local_port()});
  VehicleCommand cmd = testing::Velocity(Vec3(1.0, 0.5, 0.1), 0.2);
  const double t = b.t;
  cmd.stamp = t;
  for (auto _ : state) link.Send(b.companion.Command(cmd, t));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CommandToUdpWire);

// PX4's end of the DDS topics in a child process (so that the samples leave by loopback UDP, as
// to PX4's agent, not by Cyclone's in-process delivery): it reads until it is stopped by its id,
// or for two minutes at most.
class DdsAutopilotProcess {
 public:
  static constexpr int kDomain = 205;  // outside the test suites' domains (10+, 100-199, 200-204)
  DdsAutopilotProcess() {
    setenv("CYCLONEDDS_URI", "file://" INTERCEPTOR_SOURCE_DIR "/config/dds/cyclonedds-loopback.xml", 1);
    pid_ = fork();
    if (pid_ != 0) {
      sleep(1);  // discovery
      return;
    }
    const dds_entity_t pp = dds_create_participant(kDomain, nullptr, nullptr);
    {
      Px4DdsLink autopilot(pp, "", Px4DdsSide::kAutopilot, 1);
      std::vector<std::uint8_t> bytes;
      const auto end = std::chrono::steady_clock::now() + std::chrono::minutes(2);
      while (std::chrono::steady_clock::now() < end) {
        bytes.clear();
        autopilot.Receive(bytes, 0.1);
      }
    }
    dds_delete(pp);
    _exit(0);
  }
  ~DdsAutopilotProcess() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  DdsAutopilotProcess(const DdsAutopilotProcess&) = delete;
  DdsAutopilotProcess& operator=(const DdsAutopilotProcess&) = delete;

 private:
  pid_t pid_ = 0;
};

// The companion's end, on a participant of its own, made once (before it, the process forks the
// autopilot's; a process does not fork once it has DDS threads).
struct DdsCompanion {
  DdsAutopilotProcess autopilot;
  dds_entity_t participant = dds_create_participant(DdsAutopilotProcess::kDomain, nullptr, nullptr);
  std::optional<Px4DdsLink> link;
  DdsCompanion() {
    link.emplace(participant, "", Px4DdsSide::kCompanion, 1);
    sleep(1);  // matched
  }
  ~DdsCompanion() {
    link.reset();
    dds_delete(participant);
  }
  DdsCompanion(const DdsCompanion&) = delete;
  DdsCompanion& operator=(const DdsCompanion&) = delete;
};

// The agent's decision to PX4's DDS wire: one tick's VehicleCommand through MavlinkVehicle::Command
// and Px4DdsLink::Send (two samples serialized and sent by Cyclone DDS).
void BM_CommandToDdsWire(benchmark::State& state) {
  static DdsCompanion dds;
  testing::Bench b = Flying(Autopilot::kPx4, std::nullopt);
  VehicleCommand cmd = testing::Velocity(Vec3(1.0, 0.5, 0.1), 0.2);
  const double t = b.t;  // as in BM_CommandToWire: the state stays fresh
  cmd.stamp = t;
  for (auto _ : state) {
    const auto out = b.companion.Command(cmd, t);
    dds.link->Send(out);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CommandToDdsWire)->UseRealTime();

// A whole tick both ways: companion -> bytes -> emulated autopilot -> physics command, and the
// autopilot's state frames -> bytes -> the companion's VehicleState in W.
void BM_LinkTick(benchmark::State& state) {
  testing::Bench b = Flying(state.range(0) == 0 ? Autopilot::kPx4 : Autopilot::kArduPilot, std::nullopt);
  const VehicleCommand cmd = testing::Velocity(Vec3(0.2, 0.0, 0.0), 0.0);
  for (auto _ : state) {
    b.Tick(cmd);
    benchmark::DoNotOptimize(b.companion.State(b.t));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LinkTick)->Arg(0)->Arg(1)->ArgName("ardupilot");

}  // namespace
