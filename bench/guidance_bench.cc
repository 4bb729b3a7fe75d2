#include <benchmark/benchmark.h>

#include "guidance/collision_cone.h"
#include "guidance/gripper_design.h"

namespace interceptor {
namespace {

void BM_CollisionConeTest(benchmark::State& state) {
  Vec3 p(12, -3, 1), v(-4, 1, 0.2);
  for (auto _ : state) {
    const LosVelocity los = DecomposeLosVelocity(p, v);
    benchmark::DoNotOptimize(InCollisionCone(los, 3.0));
    p.x() += 1e-9;
  }
}
BENCHMARK(BM_CollisionConeTest);

void BM_GripperDesign(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(DesignGripper({8, 2, 0.087, 0.5, Engagement::kHeadOn, -1}));
}
BENCHMARK(BM_GripperDesign);

}  // namespace
}  // namespace interceptor
