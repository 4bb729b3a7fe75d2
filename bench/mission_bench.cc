// Whole missions for a fixed 60 s simulated: the default scenario with oracle perception and with
// the cameras in the loop, each beside the physics-only cost measured in the same run (the same
// world hovering, no agents, no perception). The ratios are the figures to compare between
// machines; the absolute times are this machine's.
#include <benchmark/benchmark.h>

#include <chrono>

#include "app/runner.h"
#include "core/clock.h"
#include "core/scenario.h"
#include "sim/world.h"

namespace interceptor {
namespace {

constexpr double kSimSeconds = 60;
constexpr double kControlDt = 0.02;  // [s]

// The physics alone: the default world, its vehicles taking off and hovering, for kSimSeconds.
// Returns the CPU seconds it took.
double PhysicsOnlyCpuSeconds() {
  sim::World w(LoadDefaultScenario());
  const double cpu0 = ProcessCpuSeconds();
  while (w.time() < kSimSeconds) {
    VehicleCommand c;
    c.mode = FlightMode::kTakeoff;
    c.takeoff_altitude = 6;
    c.stamp = w.time();
    for (const auto& id : w.uav_ids()) w.SetCommand(id, c);
    w.Advance(kControlDt);
  }
  return ProcessCpuSeconds() - cpu0;
}

// Arg 0: oracle perception; 1: the camera pipeline (skipped without headless GL).
void BM_Mission60s(benchmark::State& state) {
  const bool camera = state.range(0) == 1;
  const Scenario s = LoadDefaultScenario();
  RunOptions o;
  o.stop_at = kSimSeconds;
  o.perception = camera ? PerceptionMode::kCamera : PerceptionMode::kOracle;
  o.report = false;
  o.stop_when_done = false;
  double physics_cpu = 0, cpu = 0, wall = 0, sim = 0;
  for (auto _ : state) {
    physics_cpu = PhysicsOnlyCpuSeconds();
    nlohmann::json summary;
    try {
      summary = RunMission(s, o);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
    cpu = summary["cpu_time_s"].get<double>();
    wall = summary["wall_time_s"].get<double>();
    sim = summary["sim_time_s"].get<double>();
  }
  state.counters["sim_s"] = sim;
  state.counters["rtf_cpu"] = sim / cpu;
  state.counters["rtf_wall"] = sim / wall;
  state.counters["physics_only_rtf_cpu"] = kSimSeconds / physics_cpu;
  // How many times the physics alone the mission costs, in CPU time per simulated second.
  state.counters["cpu_over_physics"] = (cpu / sim) / (physics_cpu / kSimSeconds);
}
BENCHMARK(BM_Mission60s)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace interceptor
