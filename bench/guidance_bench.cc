// Update cost of each guidance, estimation and safety law (one call each).
#include <benchmark/benchmark.h>

#include <random>

#include "core/units.h"
#include "estimation/path_fit.h"
#include "estimation/path_phase.h"
#include "estimation/standoff.h"
#include "estimation/target_ekf.h"
#include "estimation/tethered_ball.h"
#include "guidance/avoidance.h"
#include "guidance/collision_cone.h"
#include "guidance/geofence.h"
#include "guidance/gripper_design.h"
#include "guidance/los_laws.h"
#include "guidance/sac.h"

namespace interceptor {
namespace {

const CameraIntrinsics kK = CameraIntrinsics::FromHorizontalFov(1280, 720, DegToRad(70));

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

// /0: Algorithm 1 as published; /1: with the view keeper (ours).
void BM_TrackingLaw(benchmark::State& state) {
  TrackingParams p;
  p.keep_in_view = state.range(0) != 0;
  TrackingLaw law(p);
  const Mat3 R = R_BodyFromOpticalForward();
  double x = 600;
  for (auto _ : state) {
    benchmark::DoNotOptimize(law.Update(Vec2(x, 300), 10.0, kK, R, 0.1, 0.033));
    x = x > 700 ? 600 : x + 0.1;
  }
}
BENCHMARK(BM_TrackingLaw)->Arg(0)->Arg(1);

void BM_PursuitLaw(benchmark::State& state) {
  PursuitLaw law;
  const Mat3 R = R_BodyFromOpticalForward();
  double x = 600;
  for (auto _ : state) {
    benchmark::DoNotOptimize(law.Update(Vec2(x, 300), 12, 3.0, kK, R, 0.1, 0.033));
    x = x > 700 ? 600 : x + 0.1;
  }
}
BENCHMARK(BM_PursuitLaw);

void BM_SacUpdate(benchmark::State& state) {
  AdaptiveVelocityController sac;
  Vec3 v = Vec3::Zero();
  for (auto _ : state) {
    const auto o = sac.Update(Vec3(1, 2, 0.5), 0.1, v, 0.0, 0.02);
    v += 0.01 * (o.v_W - v);
    benchmark::DoNotOptimize(o);
  }
}
BENCHMARK(BM_SacUpdate);

void BM_GeofenceFilter(benchmark::State& state) {
  const Geofence g = Geofence::ForArena(Vec3(100, 60, 20), Pose{RotZ(DegToRad(72)), Vec3::Zero()});
  Vec3 p(40, 20, 5);
  for (auto _ : state) {
    benchmark::DoNotOptimize(g.Filter(p, Vec3(8, 0, 1)));
    p.y() += 1e-9;
  }
}
BENCHMARK(BM_GeofenceFilter);

void BM_GeofenceQuickhull(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(Geofence::ForArena(Vec3(100, 60, 20), Pose{}));
}
BENCHMARK(BM_GeofenceQuickhull);

void BM_AvoidanceTwoNeighbours(benchmark::State& state) {
  CollisionAvoidance ca;
  const std::vector<Neighbour> n{{"b", Vec3(10, 1, 0), Vec3(-4, 0, 0), 1}, {"c", Vec3(-8, 3, 1), Vec3(2, -1, 0), 0}};
  for (auto _ : state) benchmark::DoNotOptimize(ca.Filter(Vec3::Zero(), Vec3(4, 0, 0), 0, Vec3(4, 0, 0), n));
}
BENCHMARK(BM_AvoidanceTwoNeighbours);

void BM_TargetEkfPredictUpdate(benchmark::State& state) {
  TargetEkf ekf;
  PositionMeasurement z;
  z.cov = 0.09 * Mat3::Identity();
  double t = 0;
  for (auto _ : state) {
    t += 0.033;
    z.p_W = Vec3(20 * std::cos(0.1 * t), 10 * std::sin(0.2 * t), 10);
    ekf.Predict(0.033);
    benchmark::DoNotOptimize(ekf.Update(z));
  }
}
BENCHMARK(BM_TargetEkfPredictUpdate);

void BM_PathFit(benchmark::State& state) {
  const FigureEightPath truth({PathShape::kLemniscate, Vec3(0, 0, 10), 50, 20, {0.3, 0.1, 0}});
  std::mt19937_64 gen(1);
  std::normal_distribution<double> noise(0, 0.3);
  std::vector<Vec3> pts;
  for (double t = 0; t < 60; t += 0.1) pts.push_back(truth.Position(3 * t) + Vec3(noise(gen), noise(gen), noise(gen)));
  for (auto _ : state) benchmark::DoNotOptimize(FitFigureEight(pts));
}
BENCHMARK(BM_PathFit)->Unit(benchmark::kMillisecond);

void BM_StandoffPlan(benchmark::State& state) {
  const FigureEightPath path({PathShape::kRacetrack, Vec3(0, 0, 8.5), 60, 20, {}});
  for (auto _ : state) benchmark::DoNotOptimize(PlanStandoffs(path, 10.0, 7.0, Vec3(0, -20, 8)));
}
BENCHMARK(BM_StandoffPlan)->Unit(benchmark::kMicrosecond);

// One fix into the arc-length tracker (the search near the prediction and the refit over its
// window of fixes), at 25 Hz on the lemniscate.
void BM_PathPhaseUpdate(benchmark::State& state) {
  const FigureEightPath path({PathShape::kLemniscate, Vec3(0, 0, 10), 50, 20, {}});
  PathPhaseTracker tr;
  double t = 0;
  for (; t < 20; t += 0.04) tr.Update(path, path.Position(7 * t), Vec3::Zero(), 7, t);
  for (auto _ : state) {
    benchmark::DoNotOptimize(tr.Update(path, path.Position(7 * t), Vec3::Zero(), 7, t));
    t += 0.04;
  }
}
BENCHMARK(BM_PathPhaseUpdate)->Unit(benchmark::kMicrosecond);

// The tethered ball's state fitted to 0.6 s of fixes at 25 Hz, then its pass predicted 1.5 s on:
// what the stand-off grabber does each hand-camera frame as the ball comes down the straight.
void BM_TetheredBallFitAndPredict(benchmark::State& state) {
  const Vec3 v_a(-7, 0, 0);
  const auto shift = [&](double t) { return Vec3(t * v_a); };
  const auto anchor = [&](double t) { return Vec3(Vec3(20, 0, 10) + shift(t)); };
  TetheredBallParams prm;
  BallState x{anchor(0) + Vec3(0.3, 0.8, -1.24), v_a + Vec3(0, 1, 0)};
  std::vector<TetherFix> fixes;
  for (int i = 0; i < 15; ++i) {
    const double t = 0.04 * i;
    fixes.push_back({t, x.p_W + Vec3(i % 2 ? 0.3 : -0.3, 0, 0), true, anchor(t)});
    x = PredictTetheredBall(x, t, t + 0.04, anchor, prm);
  }
  // Arg 1: also from the last frame's fit (two Gauss-Newton starts), as the grab task fits.
  std::optional<TetheredBallEstimate> previous;
  if (state.range(0)) {
    std::vector<TetherFix> earlier(fixes.begin(), fixes.end() - 1);
    previous = FitTetheredBall(earlier, Vec3(1, 0, 0), shift, prm);
  }
  for (auto _ : state) {
    const auto est = FitTetheredBall(fixes, Vec3(1, 0, 0), shift, prm, 0.6, previous ? &*previous : nullptr);
    benchmark::DoNotOptimize(PredictTetheredBall(est->ball, est->t, est->t + 1.5, anchor, prm));
  }
}
BENCHMARK(BM_TetheredBallFitAndPredict)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace interceptor
