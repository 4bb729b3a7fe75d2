// (g) SAC: after the vehicle's mass grows by 20 % (a grabbed load) and under a wind gust, the
// velocity tracking error RMS with the adaptive add-on (Algorithm 4) is at least 30 % lower than
// without it. Closed loop in the simulator, the autopilot flying its nominal mass.
#include <gtest/gtest.h>

#include <cmath>

#include "core/scenario.h"
#include "guidance/sac.h"
#include "sim/world.h"

namespace interceptor::sim {
namespace {

double TrackingErrorRms(bool with_sac, SacChannelParams p = {}) {
  Scenario s = LoadDefaultScenario();
  s.wind.mean = Vec3(2.0, 0, 0);
  s.wind.gust = 3.0;
  World w(s);
  w.PlaceUav("uav1", Vec3(0, 0, 8), 0, false);
  w.SetMassScale("uav1", 1.2);
  AdaptiveVelocityController sac(p, p, p);
  const double dt = 0.02;
  double sum = 0;
  int n = 0;
  for (int i = 0; i < 2500; ++i) {  // 50 s
    const double t = w.time();
    const Vec3 v_des(2.5 * std::sin(0.5 * t), 2.0 * std::cos(0.35 * t), 0.8 * std::sin(0.3 * t));
    const VehicleState st = w.State("uav1");
    VehicleCommand c;
    c.mode = FlightMode::kVelocity;
    c.stamp = t;
    c.v_W = with_sac ? sac.Update(v_des, 0, st.v_W, st.w_B.z(), dt).v_W : v_des;
    w.SetCommand("uav1", c);
    w.Advance(dt);
    if (t > 5) {
      sum += (v_des - w.State("uav1").v_W).squaredNorm();
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

TEST(SacClosedLoop, HeavierVehicleInAGustTracksBetterWithSac) {
  const double without = TrackingErrorRms(false), with = TrackingErrorRms(true);
  std::printf(
      "velocity tracking RMS, mass +20%% and a 3 m/s gust: %.3f m/s without SAC, %.3f m/s with (%.0f%% lower)\n",
      without, with, 100 * (1 - with / without));
  RecordProperty("rms_without_sac", std::to_string(without));
  RecordProperty("rms_with_sac", std::to_string(with));
  EXPECT_LT(with, 0.7 * without);
}

}  // namespace
}  // namespace interceptor::sim
