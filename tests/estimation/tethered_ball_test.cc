#include "estimation/tethered_ball.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "core/units.h"

namespace interceptor {
namespace {

TEST(TetheredBall, HangsStillUnderAStillAnchor) {
  const Vec3 a(0, 0, 10);
  const BallState x = PredictTetheredBall({a - Vec3(0, 0, 1.5), Vec3::Zero()}, 0, 2, [&](double) { return a; });
  EXPECT_NEAR((x.p_W - (a - Vec3(0, 0, 1.5))).norm(), 0, 1e-6);
}

TEST(TetheredBall, SwingsWithThePendulumsPeriod) {
  // Released 10 degrees out under a still anchor: back at the same side after one period.
  const Vec3 a(0, 0, 10);
  const double L = 1.5, th = DegToRad(10);
  const BallState start{a + L * Vec3(std::sin(th), 0, -std::cos(th)), Vec3::Zero()};
  TetheredBallParams prm;
  prm.drag_rate = 0;
  prm.step = 0.001;
  const double period = 2 * std::numbers::pi * std::sqrt(L / kGravity);
  const BallState half = PredictTetheredBall(
      start, 0, period / 2, [&](double) { return a; }, prm);
  const BallState full = PredictTetheredBall(
      start, 0, period, [&](double) { return a; }, prm);
  EXPECT_NEAR(half.p_W.x(), -start.p_W.x(), 0.01);
  EXPECT_NEAR(full.p_W.x(), start.p_W.x(), 0.01);
  EXPECT_NEAR((full.p_W - a).norm(), L, 1e-6);
}

TEST(TetheredBall, FitFromFixesOfASwingingBallUnderAFlyingDrone) {
  // The drone flies along -x at 7 m/s; the ball swings across (y) and along under it. Fixes carry
  // a range error along x (the line of approach, +-0.3 m) and a centimetre across; the drone's
  // sightings too. The fitted state must predict where the ball is 1 s on to a decimetre.
  const Vec3 v_a(-7, 0, 0);
  const auto shift = [&](double t) { return Vec3(t * v_a); };
  const auto anchor = [&](double t) { return Vec3(Vec3(20, 0, 10) + shift(t)); };
  TetheredBallParams prm;
  const double L = 1.5, th = DegToRad(40), ph = DegToRad(70);
  BallState truth{anchor(0) + L * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), -std::cos(th)),
                  v_a + Vec3(0, 1.0, 0)};
  std::vector<TetherFix> fixes;
  double t = 0;
  for (int i = 0; i < 16; ++i) {
    const double along = (i % 2 ? 0.3 : -0.3), across = (i % 3 - 1) * 0.01;
    fixes.push_back({t, truth.p_W + Vec3(along, across, 0), true, anchor(t) + Vec3(-along, -across, 0)});
    truth = PredictTetheredBall(truth, t, t + 0.04, anchor, prm);
    t += 0.04;
  }
  const double t_last = t - 0.04;
  const auto est = FitTetheredBall(fixes, Vec3(1, 0, 0), shift, prm);
  ASSERT_TRUE(est.has_value());
  EXPECT_NEAR(est->t, t_last, 1e-12);
  const BallState truth_later = PredictTetheredBall(truth, t, t_last + 1.0, anchor, prm);
  const BallState from_est = PredictTetheredBall(
      est->ball, est->t, t_last + 1.0, [&](double tt) { return Vec3(est->anchor_W + shift(tt) - shift(est->t)); }, prm);
  EXPECT_NEAR(from_est.p_W.y(), truth_later.p_W.y(), 0.1);
  EXPECT_NEAR(from_est.p_W.z(), truth_later.p_W.z(), 0.1);
  // From the last frame's fit too: never a worse fit than from the fixes alone, and as good a
  // prediction.
  const std::vector<TetherFix> earlier(fixes.begin(), fixes.end() - 1);
  const auto previous = FitTetheredBall(earlier, Vec3(1, 0, 0), shift, prm);
  ASSERT_TRUE(previous.has_value());
  EXPECT_LE(previous->t_start, fixes.front().t + 1e-12);
  const auto warm = FitTetheredBall(fixes, Vec3(1, 0, 0), shift, prm, 0.6, &*previous);
  ASSERT_TRUE(warm.has_value());
  EXPECT_LE(warm->cost, est->cost + 1e-9);
  const BallState from_warm = PredictTetheredBall(
      warm->ball, warm->t, t_last + 1.0, [&](double tt) { return Vec3(warm->anchor_W + shift(tt) - shift(warm->t)); },
      prm);
  EXPECT_NEAR(from_warm.p_W.y(), truth_later.p_W.y(), 0.1);
  EXPECT_NEAR(from_warm.p_W.z(), truth_later.p_W.z(), 0.1);
  // Too few fixes: no estimate.
  fixes.resize(4);
  EXPECT_FALSE(FitTetheredBall(fixes, Vec3(1, 0, 0), shift, prm).has_value());
}

// Head-on from a camera 1 m below the ball's line, the range error lies along each fix's ray:
// it tilts up and down with the ray, out of the line of approach. The ball swings fore and aft
// far out (70 degrees, as after the lemniscate's turns): a tether near the horizontal. The fit
// from such fixes must predict 0.5 s on to a decimetre; and it goes on when the drone leaves the
// view, from the last fit's anchor carried along.
TEST(TetheredBall, FitAlongTheCamerasRaysOfABallSwungFarOut) {
  const Vec3 v_a(-7, 0, 0);
  const auto shift = [&](double t) { return Vec3(t * v_a); };
  const auto anchor = [&](double t) { return Vec3(Vec3(14, 0, 10) + shift(t)); };
  TetheredBallParams prm;
  const double L = 1.5, th = DegToRad(70);
  BallState truth{anchor(0) + L * Vec3(-std::sin(th), 0.1, -std::cos(th)).normalized(), v_a + Vec3(0, 0.5, 0)};
  const Vec3 camera(0, 0, 7.6);
  std::vector<TetherFix> fixes;
  double t = 0;
  for (int i = 0; i < 20; ++i) {
    const Vec3 ray = (truth.p_W - camera).normalized();
    const double e = (i % 2 ? 0.05 : -0.05) * (truth.p_W - camera).norm();  // 5 % of the range
    TetherFix fx;
    fx.t = t;
    fx.ball_W = truth.p_W + e * ray;
    fx.has_camera = true;
    fx.camera_W = camera;
    fx.has_drone = i < 10;  // then out of the view
    fx.drone_W = anchor(t);
    fixes.push_back(fx);
    truth = PredictTetheredBall(truth, t, t + 0.04, anchor, prm);
    t += 0.04;
  }
  const double t_last = t - 0.04;
  const BallState truth_later = PredictTetheredBall(truth, t, t_last + 0.5, anchor, prm);
  std::optional<TetheredBallEstimate> est;
  for (size_t n = 10; n <= fixes.size(); ++n) {
    const std::vector<TetherFix> seen(fixes.begin(), fixes.begin() + static_cast<long>(n));
    est = FitTetheredBall(seen, Vec3(1, 0, 0), shift, prm, 0.35, est ? &*est : nullptr);
    ASSERT_TRUE(est.has_value()) << n << " fixes";
  }
  const BallState from_est = PredictTetheredBall(
      est->ball, est->t, t_last + 0.5, [&](double tt) { return Vec3(est->anchor_W + shift(tt) - shift(est->t)); }, prm);
  EXPECT_LT((from_est.p_W - truth_later.p_W).norm(), 0.1);
  // Without a last fit, fixes without the drone give no estimate.
  EXPECT_FALSE(FitTetheredBall(std::vector<TetherFix>(fixes.begin() + 10, fixes.end()), Vec3(1, 0, 0), shift, prm, 0.35)
                   .has_value());
}

}  // namespace
}  // namespace interceptor

namespace interceptor {
namespace {

// The fitter says why it stopped: converged on a clean swing (its cost fell from the start's),
// too few fixes, no anchor, a degenerate line of approach, invalid options. Its buffers carry
// over: a second fit of the same fixes gives the same estimate.
TEST(TetheredBallFitter, SaysWhyItStopped) {
  const Vec3 v_a(-7, 0, 0);
  const auto shift = [&](double t) { return Vec3(t * v_a); };
  const auto anchor = [&](double t) { return Vec3(Vec3(20, 0, 10) + shift(t)); };
  TetheredBallParams prm;
  BallState truth{anchor(0) + Vec3(0.3, 0.5, -1.36), v_a + Vec3(0, 0.5, 0)};
  std::vector<TetherFix> fixes;
  for (int i = 0; i < 16; ++i) {
    const double t = 0.04 * i;
    fixes.push_back({t, truth.p_W + Vec3(i % 2 ? 0.2 : -0.2, 0, 0), true, anchor(t)});
    truth = PredictTetheredBall(truth, t, t + 0.04, anchor, prm);
  }
  TetheredBallFitter fitter;
  const auto est = fitter.Fit(fixes, Vec3(1, 0, 0), shift, prm);
  ASSERT_TRUE(est.has_value());
  EXPECT_TRUE(fitter.summary().usable());
  EXPECT_EQ(fitter.summary().termination, SolverTermination::kConverged) << fitter.summary().message;
  EXPECT_GT(fitter.summary().iterations, 0);
  EXPECT_LT(fitter.summary().final_cost, fitter.summary().initial_cost);
  EXPECT_NEAR(est->cost * 16, fitter.summary().final_cost, 1e-9 * fitter.summary().final_cost);  // per fix, 16 in 0.6 s
  const auto again = fitter.Fit(fixes, Vec3(1, 0, 0), shift, prm);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->ball.p_W, est->ball.p_W);

  EXPECT_FALSE(fitter.Fit({fixes.begin(), fixes.begin() + 5}, Vec3(1, 0, 0), shift, prm));
  EXPECT_EQ(fitter.summary().termination, SolverTermination::kTooFewPoints);
  EXPECT_FALSE(fitter.summary().usable());

  std::vector<TetherFix> no_drone = fixes;
  for (TetherFix& f : no_drone) f.has_drone = false;
  EXPECT_FALSE(fitter.Fit(no_drone, Vec3(1, 0, 0), shift, prm));
  EXPECT_EQ(fitter.summary().termination, SolverTermination::kNoAnchor);

  EXPECT_FALSE(fitter.Fit(fixes, Vec3(0, 0, 1), shift, prm));
  EXPECT_EQ(fitter.summary().termination, SolverTermination::kBadInput);

  TetheredBallFitOptions bad;
  bad.window_s = 0;
  EXPECT_FALSE(bad.Validate().empty());
  TetheredBallFitter invalid(bad);
  EXPECT_FALSE(invalid.Fit(fixes, Vec3(1, 0, 0), shift, prm));
  EXPECT_EQ(invalid.summary().termination, SolverTermination::kInvalidOptions);
  EXPECT_EQ(invalid.summary().message, bad.Validate());
}

}  // namespace
}  // namespace interceptor
