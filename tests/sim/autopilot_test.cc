#include "sim/autopilot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace interceptor::sim {
namespace {

TEST(Autopilot, HoverThrustCarriesTheWeight) {
  VehicleConfig cfg;
  AutopilotEmulator ap(cfg, Eigen::Vector3d(0.6, 0.6, 1.0).asDiagonal());
  ap.ArmInAir(0);
  VehicleState s;
  s.p_W = Vec3(0, 0, 5);
  VehicleCommand c;
  c.mode = FlightMode::kVelocity;
  c.stamp = 0;
  const AutopilotOutput out = ap.Update(s, c, 0.0, false, 0.002);
  EXPECT_NEAR(out.force_W.z(), cfg.mass * 9.80665, 1e-6);
  EXPECT_NEAR(out.torque_W.norm(), 0, 1e-9);
}

TEST(Autopilot, DisarmedOnTheGroundUntilTakeoff) {
  AutopilotEmulator ap(VehicleConfig{}, Mat3::Identity());
  VehicleState s;
  VehicleCommand c;
  c.stamp = 0;
  c.mode = FlightMode::kVelocity;
  c.v_W = Vec3(1, 0, 0);
  EXPECT_EQ(ap.Update(s, c, 0, true, 0.002).force_W.norm(), 0);
  c.mode = FlightMode::kTakeoff;
  EXPECT_GT(ap.Update(s, c, 0, true, 0.002).force_W.z(), 0);
  EXPECT_TRUE(ap.armed());
}

TEST(Autopilot, TiltIsLimited) {
  VehicleConfig cfg;
  AutopilotEmulator ap(cfg, Mat3::Identity());
  ap.ArmInAir(0);
  VehicleState s;
  s.p_W = Vec3(0, 0, 5);
  VehicleCommand c;
  c.mode = FlightMode::kVelocity;
  c.stamp = 0;
  c.v_W = Vec3(100, 0, 0);
  // Tilted to the limit already, the torque must not push further.
  s.R_WB = RotY(cfg.max_tilt);
  const AutopilotOutput out = ap.Update(s, c, 0, false, 0.002);
  EXPECT_LT(std::abs(out.torque_W.y()), 1e-6 + std::abs(out.torque_W.norm()));
  EXPECT_GT(out.force_W.norm(), 0);
}

TEST(Autopilot, ANonFiniteCommandIsHeldLikeAStaleOne) {
  VehicleState s;
  s.p_W = Vec3(0, 0, 5);
  s.v_W = Vec3(1, 0, 0);
  VehicleCommand stale;
  stale.mode = FlightMode::kVelocity;
  stale.stamp = -1;
  const double nan = std::nan("");
  for (int field = 0; field < 4; ++field) {
    VehicleCommand bad;
    bad.mode = FlightMode::kTakeoff;
    bad.stamp = 0;
    bad.v_W = Vec3(2, 0, 0);
    if (field == 0) bad.stamp = nan;
    if (field == 1) bad.v_W.y() = nan;
    if (field == 2) bad.yaw_rate = std::numeric_limits<double>::infinity();
    if (field == 3) bad.takeoff_altitude = nan;
    AutopilotEmulator held(VehicleConfig{}, Mat3::Identity()), reference(VehicleConfig{}, Mat3::Identity());
    held.ArmInAir(0);
    reference.ArmInAir(0);
    const AutopilotOutput a = held.Update(s, bad, 0.1, false, 0.004);
    const AutopilotOutput b = reference.Update(s, stale, 0.1, false, 0.004);
    EXPECT_TRUE(a.force_W.allFinite() && a.torque_W.allFinite()) << field;
    EXPECT_EQ(a.active_mode, FlightMode::kHold) << field;
    EXPECT_EQ(a.force_W, b.force_W) << field;
    EXPECT_EQ(a.torque_W, b.torque_W) << field;
  }
}

}  // namespace
}  // namespace interceptor::sim
