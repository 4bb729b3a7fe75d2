// What several tasks share: go-to and yaw laws, the altitude above the skids, finding a
// detection, the ball on the ground, and points clear of the target's path. Pure functions,
// tested in tests/mission/task_util_test.cc.
#pragma once

#include "core/detections.h"
#include "core/vehicle.h"
#include "guidance/los_laws.h"
#include "mission/knowledge.h"
#include "mission/tasks/task.h"

namespace interceptor::tasks {

inline constexpr double kSkid = 0.26;            // [m] CoM above the ground when landed
inline constexpr double kCruise = 3.0;           // [m/s] exploration speed
inline constexpr double kGoToGain = 0.9;         // [1/s]
inline constexpr double kYawGain = 1.5;          // [1/s]
inline constexpr double kYawRateMax = 1.2;       // [rad/s]
inline constexpr double kArrived = 0.8;          // [m]
inline constexpr double kKeepAbove = 2.0;        // [m] a ball-chasing task climbs when lower than this ...
inline constexpr double kKeepAboveClimb = 0.5;   // [m/s] ... at least this fast
inline constexpr double kBallOnGroundFor = 1.5;  // [s] seen on the ground this long: it fell off its tether
// [m] a standby point this far (horizontally) from where the ball flew
inline constexpr double kStandbyClearance = 5.0;

double Altitude(const VehicleState& s);
// Proportional to the goal, at most v_max.
Vec3 GoTo(const Vec3& goal, const VehicleState& s, double v_max);
double YawTo(double yaw_des, const VehicleState& s);
double YawOf(const Vec3& d);
// The detection of a class: the most confident, or (near_W given) the nearest to near_W of those
// with a range.
const Detection* Find(const Detections* d, DetectionClass cls, const Vec3* near_W = nullptr);
// Chasing the ball by a line-of-sight law: its last command, held between frames, climbing at
// kKeepAboveClimb at least below kKeepAbove (out of the ground and the net's top).
void FollowLaw(const GuidanceCommand& last, const VehicleState& s, TaskOutput& o);
// The velocity set-point the vehicle was flying, as a law's command to hold until the law has one
// of its own (invalid when it was not flying one).
GuidanceCommand ContinueSetpoint(const VehicleCommand& sp);
// Failed with ball_lost when the ball has been unseen for longer than `lost_after` [s].
bool BallLostFor(const TaskContext& c, double lost_after, TaskOutput& o);
// The ball, seen just now, lies on the ground: the link broke or it fell out of a basket. There
// is nothing left to catch.
bool BallOnGround(const TaskContext& c);
// A point moved out of the target's way: horizontally at least kStandbyClearance from every
// place the ball was measured and from the fitted path, its own or else a teammate's (the drone flies
// right above its ball).
// A grabber that stood by on the path after the ball fell was hit by the drone at every lap: its
// cameras watched the ball on the ground and never saw the drone coming.
Vec3 ClearOfTargetPath(const Vec3& p_W, const Knowledge& k);

}  // namespace interceptor::tasks
