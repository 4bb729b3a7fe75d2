// The MAVLink backend's cost per control tick: from the agent's command to the bytes on the wire
// (the companion's set-point, framed and checksummed; signed or not), the autopilot's state back
// into W, and the round trip through the emulated autopilot. Items are ticks.
#include <benchmark/benchmark.h>

#include "tests/vehicle/vehicle_bench.h"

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
