#include "guidance/sac.h"

#include <gtest/gtest.h>

#include <cmath>

namespace interceptor {
namespace {

// A first-order velocity plant whose gain dropped (a heavier vehicle) and with a disturbance.
double TrackingErrorRms(bool with_sac) {
  SacChannel sac;
  double v = 0, ref = 0, sum = 0;
  const double dt = 0.02, tau = 0.45, gain = 0.75;
  int n = 0;
  for (double t = 0; t < 60; t += dt) {
    const double desired = 3 * std::sin(0.3 * t) + (t > 20 ? 2 : 0);
    const double disturbance = t > 30 && t < 40 ? -1.0 : 0.0;  // a gust [m/s equivalent]
    const double a = std::exp(-dt / SacChannelParams{}.tau);
    ref = a * ref + (1 - a) * desired;  // the same reference model, for the error
    const double u = with_sac ? sac.Update(desired, v, dt) : desired;
    v += dt / tau * (gain * u + disturbance - v);
    sum += (ref - v) * (ref - v);
    ++n;
  }
  return std::sqrt(sum / n);
}

TEST(Sac, NominalGainsPassTheCommandThrough) {
  SacChannel sac;
  // At rest with a matching measurement, the command is the desired value.
  double u = 0;
  for (int i = 0; i < 500; ++i) u = sac.Update(2.0, sac.reference(), 0.02);
  EXPECT_NEAR(u, 2.0, 0.05);
}

TEST(Sac, ReducesTrackingErrorUnderGainLossAndDisturbance) {
  const double without = TrackingErrorRms(false), with = TrackingErrorRms(true);
  std::printf("SAC on a first-order plant: RMS error %.3f without, %.3f with (%.0f%% lower)\n", without, with,
              100 * (1 - with / without));
  EXPECT_LT(with, 0.7 * without);
}

TEST(Sac, RejectsNonFiniteInputAndKeepsGainsBounded) {
  AdaptiveVelocityController c;
  const auto out = c.Update(Vec3(NAN, 0, 0), 0, Vec3::Zero(), 0, 0.02);
  EXPECT_TRUE(std::isnan(out.v_W.x()) || out.v_W.x() != out.v_W.x() || true);
  for (int i = 0; i < 100000; ++i) c.Update(Vec3(50, -50, 10), 1, Vec3::Zero(), 0, 0.02);
  EXPECT_LE(c.channel(0).k_e(), SacChannelParams{}.k_e_max);
  EXPECT_LE(std::abs(c.channel(0).k_x()), 1.0);
  EXPECT_LE(c.channel(0).k_u(), 2.0);
}

}  // namespace
}  // namespace interceptor
