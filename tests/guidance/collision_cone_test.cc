#include "guidance/collision_cone.h"

#include <gtest/gtest.h>

#include <cmath>

namespace interceptor {
namespace {

TEST(CollisionCone, DeadAheadClosingIsInTheCone) {
  // GIVEN an object 10 m ahead coming straight at us at 5 m/s
  const LosVelocity los = DecomposeLosVelocity(Vec3(10, 0, 0), Vec3(-5, 0, 0));
  EXPECT_DOUBLE_EQ(los.v_r, -5);
  EXPECT_DOUBLE_EQ(los.v_theta, 0);
  EXPECT_TRUE(InCollisionCone(los, 0.1));
  EXPECT_DOUBLE_EQ(MinimumEquivalentRadius(los), 0);
}

TEST(CollisionCone, OffAxisMissDistanceIsClosestApproach) {
  // An object 10 m ahead, crossing at 1 m/s while closing at 3 m/s: the straight-line closest
  // approach is r0 |V_perp| / |v| = 10 / sqrt(10).
  const LosVelocity los = DecomposeLosVelocity(Vec3(10, 0, 0), Vec3(-3, 1, 0));
  EXPECT_NEAR(MinimumEquivalentRadius(los), 10 / std::sqrt(10.0), 1e-12);
  EXPECT_TRUE(InCollisionCone(los, 3.2));
  EXPECT_FALSE(InCollisionCone(los, 3.1));
  EXPECT_NEAR(TimeToClosestApproach(Vec3(10, 0, 0), Vec3(-3, 1, 0)), 3.0, 1e-12);
}

TEST(CollisionCone, BehindAndOpeningIsNeverInTheCone) {
  const LosVelocity los = DecomposeLosVelocity(Vec3(-10, 0, 0), Vec3(-1, 0, 0));  // behind, moving away
  EXPECT_GT(los.v_r, 0);
  EXPECT_FALSE(InCollisionCone(los, 100));
  EXPECT_TRUE(std::isinf(MinimumEquivalentRadius(los)));
}

TEST(CollisionCone, ComponentsPreserveTheRelativeSpeed) {
  const Vec3 v(1.5, -2, 0.7);
  const LosVelocity los = DecomposeLosVelocity(Vec3(3, 4, 5), v);
  EXPECT_NEAR(los.v_r * los.v_r + los.v_theta * los.v_theta + los.v_phi * los.v_phi, v.squaredNorm(), 1e-12);
  // A vertical line of sight still gives an orthonormal split.
  const LosVelocity up = DecomposeLosVelocity(Vec3(0, 0, 5), v);
  EXPECT_NEAR(up.v_r * up.v_r + up.v_theta * up.v_theta + up.v_phi * up.v_phi, v.squaredNorm(), 1e-12);
}

}  // namespace
}  // namespace interceptor
