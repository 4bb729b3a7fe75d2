// Every case of the paper's Section 4.2.
#include "guidance/gripper_design.h"

#include <gtest/gtest.h>

#include "core/units.h"

namespace interceptor {
namespace {

GripperDesign Design(double vt, double vm, double deg, Engagement e, double radius = -1) {
  return DesignGripper({vt, vm, DegToRad(deg), 0.5, e, radius});
}

TEST(GripperDesign, HeadOnEightAgainstTwoAtFiveDegrees) {
  // Paper: r0 0.5 m, V_r0 9.96 m/s, V_theta0 0.69 m/s, V_phi0 0, R_eq > 34.9 mm.
  const GripperDesign d = Design(8, 2, 5, Engagement::kHeadOn);
  ASSERT_EQ(d.status, GripperDesign::Status::kOk);
  EXPECT_NEAR(-d.los.v_r, 9.96, 0.015);
  EXPECT_NEAR(std::abs(d.los.v_theta), 0.69, 0.01);
  EXPECT_NEAR(d.los.v_phi, 0, 1e-12);
  EXPECT_NEAR(d.r_eq * 1000, 34.9, 0.05);
  // With Table 1's 50 mm ball radius, eq. eqrad gives R_eq + 50 mm.
  EXPECT_NEAR(d.gripper_radius * 1000, 84.9, 0.05);
}

TEST(GripperDesign, TailChaseFourAgainstSix) {
  // Paper: R_eq 85 mm; with its 100 mm "ball radius", a gripper of more than 185 mm.
  const GripperDesign d = Design(4, 6, 5, Engagement::kTailChase, kBallRadiusPaperSec42);
  ASSERT_EQ(d.status, GripperDesign::Status::kOk);
  EXPECT_NEAR(d.r_eq * 1000, 85, 0.5);
  EXPECT_NEAR(d.gripper_radius * 1000, 185, 0.5);
  // The paper's chosen 200 mm gripper covers both engagements.
  EXPECT_LT(d.gripper_radius, 0.200);
  EXPECT_LT(Design(8, 2, 5, Engagement::kHeadOn, kBallRadiusPaperSec42).gripper_radius, 0.200);
}

TEST(GripperDesign, BalloonPopperTwoMetresPerSecondAtTwentyFiveDegrees) {
  // Paper: R_eq 211 mm; with a 150 mm balloon radius, eq. eqballoon gives 61 mm.
  const GripperDesign d = Design(0, 2, 25, Engagement::kStationary, kBalloonRadiusPaperSec42);
  ASSERT_EQ(d.status, GripperDesign::Status::kOk);
  EXPECT_TRUE(d.balloon);
  EXPECT_NEAR(d.r_eq * 1000, 211, 0.5);
  EXPECT_NEAR(d.gripper_radius * 1000, 61, 0.5);
  // With Table 1's 0.6 m balloon (300 mm radius), any needle tip touches it.
  EXPECT_DOUBLE_EQ(Design(0, 2, 25, Engagement::kStationary).gripper_radius, 0.0);
}

TEST(GripperDesign, SlowTailChaseCannotClose) {
  const GripperDesign d = Design(6, 4, 5, Engagement::kTailChase);
  EXPECT_EQ(d.status, GripperDesign::Status::kNotClosing);
  EXPECT_FALSE(d.reason.empty());
}

TEST(GripperDesign, RejectsNonFiniteInput) {
  EXPECT_EQ(DesignGripper({NAN, 2, 0, 0.5, Engagement::kHeadOn, -1}).status, GripperDesign::Status::kInvalidInput);
  EXPECT_EQ(DesignGripper({1, 2, 0, 0, Engagement::kHeadOn, -1}).status, GripperDesign::Status::kInvalidInput);
}

TEST(GripperDesign, PerfectAlignmentNeedsOnlyTheBall) {
  const GripperDesign d = Design(7, 2, 0, Engagement::kHeadOn);
  EXPECT_NEAR(d.r_eq, 0, 1e-12);
  EXPECT_NEAR(d.gripper_radius, kBallRadiusTable1, 1e-12);
}

}  // namespace
}  // namespace interceptor
