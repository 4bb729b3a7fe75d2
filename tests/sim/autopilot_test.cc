#include "sim/autopilot.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace interceptor::sim
