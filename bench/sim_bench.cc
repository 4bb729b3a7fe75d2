// Simulator costs: a physics step, a rendered frame at 640x480 and 1280x720, and whole runs of
// 120 s with three interceptors, cameras at their rates (render mode) or oracle perception.
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>

#include "core/clock.h"
#include "core/scenario.h"
#include "sim/oracle.h"
#include "sim/renderer.h"
#include "sim/world.h"

namespace interceptor::sim {
namespace {

constexpr double kControlDt = 0.02;  // [s]

void Hover(World& w) {
  VehicleCommand c;
  c.mode = FlightMode::kTakeoff;
  c.takeoff_altitude = 6;
  c.extend_arm = true;
  c.stamp = w.time();
  for (const auto& id : w.uav_ids()) w.SetCommand(id, c);
}

void BM_PhysicsStep(benchmark::State& state) {
  World w(LoadDefaultScenario());
  for (int i = 0; i < 250; ++i) {  // airborne first
    Hover(w);
    w.Advance(kControlDt);
  }
  for (auto _ : state) {
    Hover(w);
    w.Advance(w.physics_dt());
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PhysicsStep);

void BM_RenderFrame(benchmark::State& state) {
  World w(LoadDefaultScenario());
  std::string error;
  auto r = Renderer::Create(w, GlBackend::kAuto, &error);
  if (!r) {
    state.SkipWithError(("no headless GL: " + error).c_str());
    return;
  }
  const CameraKind kind = state.range(0) == 0 ? CameraKind::kGimbal : CameraKind::kHand;
  const int binning = static_cast<int>(state.range(1));
  RenderedFrame f;
  for (auto _ : state) r->Render("uav1", kind, f, binning);
  state.SetLabel(std::to_string(f.K.width) + "x" + std::to_string(f.K.height) + " " + r->gl().description());
}
// Arguments: camera (0 gimbal, 1 hand), binning.
BENCHMARK(BM_RenderFrame)->Args({0, 1})->Args({1, 1})->Args({1, 2})->Args({1, 4})->Unit(benchmark::kMillisecond);

// A whole 120 s run. Arg 0: oracle perception at camera rates; arg 1: every camera rendered at
// its rate (hand 30 Hz, gimbal 10 Hz, down 5 Hz per interceptor); arg 2: the cameras the mission
// needs (each vehicle's hand camera only, as in tracking and grabbing).
void BM_Run120s(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  double rtf = 0, render_s = 0, frames = 0;
  for (auto _ : state) {
    World w(LoadDefaultScenario());
    std::unique_ptr<Renderer> r;
    std::string error;
    if (mode > 0) {
      r = Renderer::Create(w, GlBackend::kAuto, &error);
      if (!r) {
        state.SkipWithError(("no headless GL: " + error).c_str());
        return;
      }
    }
    OraclePerception oracle({}, 1);
    std::map<std::string, std::int64_t> last;
    SimClock clock;
    RenderedFrame f;
    render_s = 0;
    frames = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (w.time() < 120.0) {
      Hover(w);
      w.Advance(kControlDt);
      clock.Reset(SecondsToMicros(w.time()));
      for (const auto& id : w.uav_ids())
        for (CameraKind k : {CameraKind::kHand, CameraKind::kGimbal, CameraKind::kDown}) {
          if (mode == 2 && k != CameraKind::kHand) continue;
          auto& l = last.try_emplace(id + ToString(k), -1).first->second;
          if (!clock.Due(1.0 / CameraConfigOf(w.scenario(), k).rate, l)) continue;
          if (mode == 0) {
            benchmark::DoNotOptimize(oracle.Observe(w, id, k));
          } else {
            const auto a = std::chrono::steady_clock::now();
            r->Render(id, k, f);
            render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
          }
          ++frames;
        }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rtf = w.time() / wall;
  }
  state.counters["real_time_factor"] = rtf;
  state.counters["frames"] = frames;
  // The render-bound limit: simulated seconds per second if rendering were the only cost.
  if (mode > 0) state.counters["render_bound_rtf"] = 120.0 / std::max(render_s, 1e-9);
  if (mode > 0) state.counters["render_s_per_sim_s"] = render_s / 120.0;
}
BENCHMARK(BM_Run120s)->Arg(0)->Arg(2)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace interceptor::sim
