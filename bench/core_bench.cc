#include <benchmark/benchmark.h>

#include "core/figure_eight.h"
#include "core/scenario.h"

namespace interceptor {
namespace {

void BM_LoadDefaultScenario(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(LoadDefaultScenario());
}
BENCHMARK(BM_LoadDefaultScenario);

void BM_FigureEightPosition(benchmark::State& state) {
  const FigureEightPath path({PathShape::kRacetrack, Vec3(0, 0, 10), 50, 20, {0.1, 0.2, 0}});
  double s = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(path.Position(s));
    s += 0.014;  // one 500 Hz step at 7 m/s
  }
}
BENCHMARK(BM_FigureEightPosition);

}  // namespace
}  // namespace interceptor
