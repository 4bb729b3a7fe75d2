// Guidance in closed loop, in the simulator with oracle perception (issue: guidance tests a-c):
//   (a) tracking a figure-eight target at 4 m/s from 8 m (the paper's Section 4.2 case)
//   (b) the paper's grabbing engagement: target 2.0 m/s, interceptor 2.5 m/s (Algorithm 2)
//   (c) head-on interception from stand-off points against a 7 m/s target, beside pure pursuit
//       on the same seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "core/scenario.h"
#include "guidance/los_laws.h"
#include "mission/knowledge.h"
#include "mission/debounced_switch.h"
#include "mission/tasks/task.h"
#include "sim/oracle.h"
#include "estimation/tethered_ball.h"
#include "sim/world.h"

namespace interceptor {
namespace {

constexpr double kDt = 0.02;   // [s] control rate
constexpr int kHandEvery = 2;  // hand camera every other tick (25 Hz here)

Scenario Target(double speed, PathShape shape = PathShape::kLemniscate) {
  Scenario s = LoadDefaultScenario();
  s.target.speed_schedule = {{s.duration, speed}};
  s.target.path.shape = shape;
  if (shape == PathShape::kRacetrack) s.target.path.length = 56, s.target.path.width = 20;
  return s;
}

// The law's last command as the autopilot takes it (zero until the law has one).
VehicleCommand FromGuidance(const GuidanceCommand& g, double t) {
  VehicleCommand c;
  c.mode = FlightMode::kVelocity;
  c.stamp = t;
  c.extend_arm = true;
  c.v_W = g.valid ? g.v_W : Vec3::Zero();
  c.yaw_rate = g.valid ? g.yaw_rate : 0;
  return c;
}

// Places uav1 `distance` behind the ball along the target's direction of travel, facing it.
void PlaceBehind(sim::World& w, double distance) {
  const sim::GroundTruth& gt = w.Truth();
  Vec3 dir = gt.target.v_W;
  dir.z() = 0;
  dir.normalize();
  const Vec3 p = gt.ball.p_W - distance * dir + Vec3(0, 0, 0.04);
  w.PlaceUav("uav1", p, std::atan2(dir.y(), dir.x()), true);
}

TEST(Engagement, TrackingAFigureEightAtFourMetresPerSecondFromEight) {
  sim::World w(Target(4.0));
  sim::OraclePerception oracle({}, 3);
  w.Advance(1.0);
  PlaceBehind(w, 8.0);
  TrackingLaw law;  // D_track 8 m
  law.Reset(w.State("uav1").v_W);
  GuidanceCommand last;
  std::vector<double> errors;
  int frames = 0, in_view = 0;
  for (int i = 0; i < 3000; ++i) {  // 60 s
    const VehicleState st = w.State("uav1");
    if (i % kHandEvery == 0) {
      const Detections d = oracle.Observe(w, "uav1", sim::CameraKind::kHand);
      const Detections truth = sim::OraclePerception::Truth(w, "uav1", sim::CameraKind::kHand, false);
      ++frames;
      bool seen = false;
      for (const Detection& t : truth.items)
        if (t.cls == DetectionClass::kBall) seen = true, errors.push_back(std::abs(t.range - 8.0));
      in_view += seen;
      for (const Detection& b : d.items)
        if (b.cls == DetectionClass::kBall)
          last = law.Update(b.center_px, b.range, d.K, d.X_WC.R, st.yaw, kDt * kHandEvery, 4.0);
    }
    w.SetCommand("uav1", FromGuidance(last, w.time()));
    w.Advance(kDt);
  }
  std::sort(errors.begin(), errors.end());
  const double median = errors.empty() ? 1e9 : errors[errors.size() / 2];
  const double view = static_cast<double>(in_view) / frames;
  std::printf("(a) tracking at 4 m/s from 8 m: median distance error %.2f m, ball in view %.1f %% of frames\n", median,
              100 * view);
  EXPECT_LE(median, 1.0);
  EXPECT_GE(view, 0.99);
}

TEST(Engagement, PaperGrabbingEngagementTwoAgainstTwoAndAHalf) {
  sim::World w(Target(2.0));
  sim::OraclePerception oracle({}, 4);
  w.Advance(1.0);
  PlaceBehind(w, 7.0);
  PursuitParams pp;
  pp.v_excess = 0.5;  // V_t 2.0 + 0.5 = 2.5 m/s
  PursuitLaw law(pp);
  GuidanceCommand last;
  double min_range = 1e9;
  bool grabbed = false;
  for (int i = 0; i < 3000 && !grabbed; ++i) {
    const VehicleState st = w.State("uav1");
    if (i % kHandEvery == 0) {
      const Detections d = oracle.Observe(w, "uav1", sim::CameraKind::kHand);
      for (const Detection& b : d.items)
        if (b.cls == DetectionClass::kBall) {
          last = law.Update(b.center_px, b.radius_px, 2.0, d.K, d.X_WC.R, st.yaw, kDt * kHandEvery);
          min_range = std::min(min_range, b.range);
        }
    }
    w.SetCommand("uav1", FromGuidance(last, w.time()));
    w.Advance(kDt);
    for (const auto& e : w.TakeEvents()) grabbed |= e.kind == "ball_in_basket";
  }
  std::printf("(b) grabbing at 2.0 vs 2.5 m/s: least LOS distance %.2f m, grabbed %s at %.1f s\n", min_range,
              grabbed ? "yes" : "no", w.time());
  EXPECT_LT(min_range, 0.8);  // the camera is 0.2 m behind the basket's mouth
  EXPECT_TRUE(grabbed);
}

bool Verdict(std::uint64_t seed, bool grabbed, const std::string& why, double t) {
  if (std::getenv("ENGAGE_DEBUG"))
    std::printf("seed %llu: %s at %.1f s\n", static_cast<unsigned long long>(seed), why.c_str(), t);
  return grabbed;
}

// One engagement: uav1 starts 15-30 m from the ball, runs the mission's grab task with the
// path fitted from 60 s of 0.3 m-noise measurements, for at most 90 s. True if the ball is grabbed.
bool Engage(GrabStrategy strategy, std::uint64_t seed, double speed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Scenario s = Target(speed, u(gen) < 0.5 ? PathShape::kLemniscate : PathShape::kRacetrack);
  s.seed = seed;
  sim::World w(s);
  sim::OraclePerception oracle({}, seed);
  // What a completed tracking task would have left: a fit to 60 s of the ball's positions,
  // measured with 0.3 m of noise (the ball swings out on the curves; the fit sees that).
  Knowledge know;
  std::normal_distribution<double> noise(0, 0.3);
  std::vector<Vec3> pts;
  const double warmup = 60 + 20 * u(gen);  // and a random phase of the target
  while (w.time() < warmup) {
    w.Advance(0.1);
    pts.push_back(w.Truth().ball.p_W + Vec3(noise(gen), noise(gen), noise(gen)));
  }
  // The interceptor somewhere near the middle of the arena, looking at the ball. (Kept inside
  // the arena's frame A: clamped in W, whose x is A's y, vehicles started behind the net.)
  const Vec3 ball = w.Truth().ball.p_W;
  const double az = 2 * std::numbers::pi * u(gen), r = 15 + 15 * u(gen);
  const Pose X_WA = s.arena.X_WA();
  Vec3 p_A = X_WA.inverse().apply(ball + r * Vec3(std::cos(az), std::sin(az), 0));
  p_A.x() = std::clamp(p_A.x(), -s.arena.size.x() / 2 + 15, s.arena.size.x() / 2 - 15);
  p_A.y() = std::clamp(p_A.y(), -s.arena.size.y() / 2 + 10, s.arena.size.y() / 2 - 10);
  Vec3 p = X_WA.apply(p_A);
  p.z() = ball.z();
  w.PlaceUav("uav1", p, std::atan2(ball.y() - p.y(), ball.x() - p.x()), true);
  AdoptPathFit(know, FitFigureEight(pts), pts);
  know.ball_track_W = pts;
  if (std::getenv("ENGAGE_DEBUG"))
    std::printf("  %s: fit good %d rms %.2f cov %.2f\n", ToString(s.target.path.shape), know.fit.good, know.fit.rms,
                know.fit.coverage);
  know.ball_speed_estimate = speed;
  MissionConfig cfg = MakeMissionConfig(s, s.uavs[0], 0, strategy);
  auto task = MakeTask(TaskKind::kGrab);
  Percepts none;
  VehicleState st = w.State("uav1");
  task->Activate(TaskContext{w.time(), kDt, st, none, cfg, know, std::nullopt, std::nullopt}, VehicleCommand{});
  DebouncedSwitch switches(kBasketSwitchDropout);  // as the agent reads them
  double first_contact = -1, prev_fwd = -1;
  Vec3 closest = Vec3::Constant(1e3), closest_v = Vec3::Zero();
  double closest_path_dz = 0, closest_uav_dz = 0;
  for (int i = 0; i < 4500; ++i) {  // 90 s
    st = w.State("uav1");
    Detections hand;
    Percepts p_now;
    if (i % kHandEvery == 0) {
      hand = oracle.Observe(w, "uav1", sim::CameraKind::kHand);
      AbsorbDetections(know, hand, st.p_W, true);
      p_now.hand = &hand;
    }
    const std::optional<double> basket_since = switches.Update(w.time(), st.limit_switch);
    const TaskOutput o = task->Update(TaskContext{w.time(), kDt, st, p_now, cfg, know, std::nullopt, basket_since});
    if (std::getenv("ENGAGE_DEBUG")) {
      // The closest the ball came to the basket's centre, in body axes (x forward, y left, z up).
      const Vec3 basket = st.p_W + st.R_WB * Vec3(cfg.arm_reach, 0, -cfg.arm_drop);
      const Vec3 rel = st.R_WB.transpose() * (w.Truth().ball.p_W - basket);
      if (rel.norm() < closest.norm()) {
        closest = rel, closest_v = st.v_W;
        if (know.path) {
          double s_on = 0;
          know.path->DistanceTo(w.Truth().ball.p_W, &s_on);
          closest_path_dz = w.Truth().ball.p_W.z() - know.path->Position(s_on).z();
          closest_uav_dz = st.p_W.z() - cfg.arm_drop - know.path->Position(s_on).z();
        }
      }
      if (o.event) {
        std::printf(
            "  %.1f %s  closest ball-basket %.2f m: fwd %.2f left %.2f up %.2f (speed %.1f; ball above its fit "
            "%.2f, basket above it %.2f)\n",
            w.time(), ToString(*o.event), closest.norm(), closest.x(), closest.y(), closest.z(), closest_v.norm(),
            closest_path_dz, closest_uav_dz);
        closest = Vec3::Constant(1e3);
      }
    }
    if (o.event == MissionEvent::kGrabbed) return Verdict(seed, true, "grabbed", w.time());
    VehicleCommand c;
    c.mode = o.mode;
    c.stamp = w.time();
    c.extend_arm = true;
    c.v_W = o.v_W;
    c.yaw_rate = o.yaw_rate;
    w.SetCommand("uav1", c);
    w.Advance(kDt);
    // ENGAGE_TRACE: the ball relative to the basket (body axes) and to its drone, whenever it is
    // within 3 m of the basket before the first contact and in the second after it; and where it
    // crossed the basket's plane (at the mouth, carried on to the centre's plane).
    if (std::getenv("ENGAGE_TRACE")) {
      const VehicleState now = w.State("uav1");
      const Vec3 basket = now.p_W + now.R_WB * Vec3(cfg.arm_reach, 0, -cfg.arm_drop);
      const sim::GroundTruth& gt = w.Truth();
      const Vec3 rel = now.R_WB.transpose() * (gt.ball.p_W - basket);
      const Vec3 vrel = now.R_WB.transpose() * (gt.ball.v_W - now.v_W);
      if (rel.x() <= 0.4 && prev_fwd > 0.4 && rel.norm() < 3.0 && vrel.x() < -0.5) {
        const double dt_c = rel.x() / -vrel.x();
        const Vec3 at = gt.ball.p_W + dt_c * gt.ball.v_W;
        std::printf("  crossing at %.3f s: W %.3f %.3f %.3f, basket %.3f %.3f %.3f\n", w.time() + dt_c, at.x(), at.y(),
                    at.z(), basket.x(), basket.y(), basket.z());
      }
      prev_fwd = rel.x();
      if ((first_contact >= 0 && w.time() - first_contact < 1.0) || (first_contact < 0 && rel.norm() < 3.0)) {
        const Vec3 tether = now.R_WB.transpose() * (gt.ball.p_W - gt.target.p_W);
        std::printf("    %.2f ball fwd %.2f left %.2f up %.2f  v %.1f %.1f %.1f  attached %d  tether %.2f %.2f %.2f\n",
                    w.time(), rel.x(), rel.y(), rel.z(), vrel.x(), vrel.y(), vrel.z(), gt.ball_attached, tether.x(),
                    tether.y(), tether.z());
      }
    }
    for (const auto& e : w.TakeEvents()) {
      if (e.kind == "ball_contact" && first_contact < 0) first_contact = e.t;
      if (std::getenv("ENGAGE_DEBUG")) {
        const VehicleState now = w.State("uav1");
        const Vec3 basket = now.p_W + now.R_WB * Vec3(cfg.arm_reach, 0, -cfg.arm_drop);
        const Vec3 rel = now.R_WB.transpose() * (w.Truth().ball.p_W - basket);
        const Vec3 vrel = now.R_WB.transpose() * (w.Truth().ball.v_W - now.v_W);
        std::printf(
            "  %.2f sim %s %s %s %.2f  ball at fwd %.2f left %.2f up %.2f, moving %.1f %.1f %.1f (vehicle %.1f m/s)\n",
            e.t, e.kind.c_str(), e.uav.c_str(), e.other.c_str(), e.value, rel.x(), rel.y(), rel.z(), vrel.x(), vrel.y(),
            vrel.z(), now.v_W.norm());
      }
      if (e.kind == "ball_dropped") return Verdict(seed, false, "ball_dropped", w.time());
    }
    if (o.failed && strategy == GrabStrategy::kStandoff)
      return Verdict(seed, false, o.event ? ToString(*o.event) : "", w.time());
  }
  return Verdict(seed, false, "time_out", w.time());
}

void CompareStrategies(int engagements, double speed, bool expect_standoff_better) {
  int standoff = 0, pursuit = 0;
  // ENGAGE_ONLY=standoff|pursuit runs one strategy (to look at it).
  const char* only = std::getenv("ENGAGE_ONLY");
  const bool run_standoff = !only || std::string(only) == "standoff",
             run_pursuit = !only || std::string(only) == "pursuit";
  const int first = std::getenv("ENGAGE_FIRST") ? std::atoi(std::getenv("ENGAGE_FIRST")) : 0;
  for (int i = first; i < engagements; ++i) {
    if (run_standoff) standoff += Engage(GrabStrategy::kStandoff, 100 + i, speed);
    if (run_pursuit) pursuit += Engage(GrabStrategy::kPursuit, 100 + i, speed);
  }
  std::printf("(c) %d engagements at %.0f m/s: stand-off head-on %d captured (%.0f %%), pure pursuit %d (%.0f %%)\n",
              engagements, speed, standoff, 100.0 * standoff / engagements, pursuit, 100.0 * pursuit / engagements);
  ::testing::Test::RecordProperty("standoff_captures", standoff);
  ::testing::Test::RecordProperty("pursuit_captures", pursuit);
  if (expect_standoff_better) {
    EXPECT_GE(standoff, pursuit);
  } else {
    EXPECT_GT(standoff + pursuit, 0);  // the machinery catches balls at the slow speed
  }
}

TEST(Engagement, StandoffAndPursuitAtThreeMetresPerSecond) { CompareStrategies(4, 3.0, false); }

// The full figure (50 engagements): ctest -L long.
// ENGAGE_N=k runs the first k instead (fewer, to look at them with ENGAGE_DEBUG=1; or 100);
// ENGAGE_SPEED=v at another speed.
TEST(Engagement, DISABLED_FiftyEngagementsAtSevenMetresPerSecond) {
  const double speed = std::getenv("ENGAGE_SPEED") ? std::atof(std::getenv("ENGAGE_SPEED")) : 7.0;
  CompareStrategies(std::getenv("ENGAGE_N") ? std::atoi(std::getenv("ENGAGE_N")) : 50, speed, speed >= 5.0);
}

// The tethered ball's model (estimation/tethered_ball.h) against the simulated ball, from the
// true state and the drone's true path: where the ball is 1 s on, on the lemniscate at 7 m/s,
// where it swings the most. (The model is only as good as the world agrees with it: with the
// default soft hook, which a mocap drone drags behind it, it was 0.45 m off at 1 s.)
TEST(Engagement, TetheredBallModelFollowsTheSimulatedBall) {
  const Scenario s = Target(7.0, PathShape::kLemniscate);
  sim::World w(s);
  const FigureEightPath path(s.target.path);
  const Pose X_WA = s.arena.X_WA();
  w.Advance(60);
  std::vector<double> err;
  for (int k = 0; k < 30; ++k) {
    w.Advance(0.37);
    const BallState now{w.Truth().ball.p_W, w.Truth().ball.v_W};
    const double t0 = w.time(), s0 = w.Truth().target_path_s;
    const Vec3 drone0 = w.Truth().target.p_W;
    TetheredBallParams prm;
    prm.length = (now.p_W - drone0).norm();
    const BallState p = PredictTetheredBall(
        now, t0, t0 + 1.0,
        [&](double t) { return Vec3(drone0 + X_WA.R * (path.Position(s0 + 7.0 * (t - t0)) - path.Position(s0))); },
        prm);
    w.Advance(1.0);
    err.push_back((w.Truth().ball.p_W - p.p_W).norm());
  }
  std::sort(err.begin(), err.end());
  std::printf("tethered ball model, 1 s ahead: median error %.3f m, worst %.3f m\n", err[err.size() / 2], err.back());
  EXPECT_LT(err[err.size() / 2], 0.15);
}

}  // namespace
}  // namespace interceptor
