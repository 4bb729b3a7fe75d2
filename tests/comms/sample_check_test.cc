#include "comms/sample_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace interceptor {
namespace {

const double kNan = std::nan("");
const double kInf = std::numeric_limits<double>::infinity();

TEST(SampleCheck, EveryFaultHasAName) {
  for (int f = 0; f <= static_cast<int>(kLastSampleFault); ++f)
    EXPECT_STRNE(ToString(static_cast<SampleFault>(f)), "?") << f;
}

TEST(SampleCheck, AnEnumeratorOutOfRangeIsNone) {
  EXPECT_EQ(EnumFromWire(0, kLastTaskKind), TaskKind::kIdle);
  EXPECT_EQ(EnumFromWire(static_cast<int>(kLastTaskKind), kLastTaskKind), kLastTaskKind);
  EXPECT_FALSE(EnumFromWire(static_cast<int>(kLastTaskKind) + 1, kLastTaskKind));
  EXPECT_FALSE(EnumFromWire(-1, FlightMode::kHold));
  EXPECT_FALSE(EnumFromWire(255, BallPhase::kGrab));
}

TEST(SampleCheck, ANonFiniteCommandIsRefusedAFastOneClamped) {
  VehicleCommand c;
  c.stamp = 1;
  c.v_W = Vec3(300, 400, 0);
  c.yaw_rate = -50;
  c.takeoff_altitude = 1e4;
  EXPECT_FALSE(CheckCommand(c));
  EXPECT_DOUBLE_EQ(c.v_W.norm(), SampleBounds{}.max_speed_mps);
  EXPECT_DOUBLE_EQ(c.v_W.x() / c.v_W.y(), 0.75);  // the direction kept
  EXPECT_DOUBLE_EQ(c.yaw_rate, -SampleBounds{}.max_yaw_rate_rps);
  EXPECT_DOUBLE_EQ(c.takeoff_altitude, SampleBounds{}.max_altitude_m);
  for (int field = 0; field < 4; ++field) {
    VehicleCommand bad;
    bad.stamp = 1;
    if (field == 0) bad.stamp = kNan;
    if (field == 1) bad.v_W.z() = kInf;
    if (field == 2) bad.yaw_rate = kNan;
    if (field == 3) bad.takeoff_altitude = -kInf;
    EXPECT_EQ(CheckCommand(bad), SampleFault::kNonFinite) << field;
  }
  VehicleCommand future;
  future.stamp = 1e9;
  EXPECT_EQ(CheckCommand(future), SampleFault::kOutOfBounds);
}

TEST(SampleCheck, AStateBeyondTheBoundsIsRefused) {
  VehicleState s;
  EXPECT_FALSE(CheckState(s));
  s.R_WB(1, 2) = kNan;
  EXPECT_EQ(CheckState(s), SampleFault::kNonFinite);
  s = VehicleState{};
  s.p_W.x() = 1e6;
  EXPECT_EQ(CheckState(s), SampleFault::kOutOfBounds);
  s = VehicleState{};
  s.v_W.z() = -1e3;
  EXPECT_EQ(CheckState(s), SampleFault::kOutOfBounds);
}

TEST(SampleCheck, AnImageMustHoldItsClaimedPixels) {
  EXPECT_FALSE(CheckImageSize(4, 2, 24));
  EXPECT_EQ(CheckImageSize(640, 480, 24), SampleFault::kImageSize);
  EXPECT_EQ(CheckImageSize(0, 2, 0), SampleFault::kImageSize);
  EXPECT_EQ(CheckImageSize(-4, -2, 24), SampleFault::kImageSize);
  EXPECT_EQ(CheckImageSize(1 << 20, 1, 3u << 20), SampleFault::kImageSize);  // wider than any camera
  // No overflow: 2^31 x 2^31 x 3 wraps a 64-bit product only beyond the side's bound.
  EXPECT_EQ(CheckImageSize(std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::max(), 3),
            SampleFault::kImageSize);
}

TEST(SampleCheck, ACameraNeedsAPositiveSizeAndFocalLength) {
  CameraIntrinsics K;
  Pose X_WC;
  EXPECT_FALSE(CheckCamera(K, X_WC));
  K.fx = 0;
  EXPECT_EQ(CheckCamera(K, X_WC), SampleFault::kOutOfBounds);
  K = CameraIntrinsics{};
  K.cy = kNan;
  EXPECT_EQ(CheckCamera(K, X_WC), SampleFault::kNonFinite);
  K = CameraIntrinsics{};
  K.height = -1;
  EXPECT_EQ(CheckCamera(K, X_WC), SampleFault::kOutOfBounds);
}

TEST(SampleCheck, DetectionsWithANonFiniteNumberAreRefused) {
  Detections d;
  Detection x;
  x.range = 5;
  d.items.push_back(x);
  EXPECT_FALSE(CheckDetections(d));
  d.items[0].los_C.x() = kNan;
  EXPECT_EQ(CheckDetections(d), SampleFault::kNonFinite);
}

TEST(SampleCheck, MessagesAreCheckedByType) {
  UavStateMsg state;
  EXPECT_FALSE(CheckMessage(state));
  state.v_W.x() = kNan;
  EXPECT_EQ(CheckMessage(state), SampleFault::kNonFinite);
  TaskAssignmentMsg a;
  a.point_W = Vec3(1, 2, 3);
  EXPECT_FALSE(CheckMessage(a));
  a.seq = -5;
  EXPECT_EQ(CheckMessage(a), SampleFault::kOutOfBounds);
  a.seq = 1;
  a.point_W = Vec3(kInf, 0, 0);
  EXPECT_EQ(CheckMessage(a), SampleFault::kNonFinite);
  TaskStatusMsg st;
  st.stamp = kNan;
  EXPECT_EQ(CheckMessage(st), SampleFault::kNonFinite);
  TargetEstimateMsg e;
  EXPECT_FALSE(CheckMessage(e));  // no path: its fields are not read
  e.path_valid = true;
  e.length = 30, e.width = 10;
  EXPECT_FALSE(CheckMessage(e));
  e.shape = 9;
  EXPECT_EQ(CheckMessage(e), SampleFault::kBadEnum);
  e.shape = 0;
  e.width = -1;
  EXPECT_EQ(CheckMessage(e), SampleFault::kOutOfBounds);
  HeartbeatMsg h;
  h.stamp = kInf;
  EXPECT_EQ(CheckMessage(h), SampleFault::kNonFinite);
}

TEST(SampleCheck, TheGateCountsPerSenderAndRefusesStrangers) {
  SampleGate gate({"uav1", "uav2"});
  EXPECT_TRUE(gate.Admit("uav1", std::nullopt));
  EXPECT_FALSE(gate.Admit("uav1", SampleFault::kNonFinite));
  EXPECT_FALSE(gate.Admit("uav1", SampleFault::kNonFinite));
  EXPECT_FALSE(gate.Admit("uav7", std::nullopt));
  EXPECT_FALSE(gate.Admit("uav2", SampleFault::kBadEnum));
  EXPECT_EQ(gate.refused_total(), 4);
  EXPECT_EQ(gate.refused().at("uav1").at(SampleFault::kNonFinite), 2);
  EXPECT_EQ(gate.refused().at("uav7").at(SampleFault::kUnknownSender), 1);
  SampleGate anyone;
  EXPECT_TRUE(anyone.Admit("whoever", std::nullopt));
}

}  // namespace
}  // namespace interceptor
