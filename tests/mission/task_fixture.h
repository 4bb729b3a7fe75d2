// What the task tests share: a grabber's or popper's mission configuration laid out by hand, the
// knowledge and the vehicle's state, and a TaskContext over them at a given time.
#pragma once

#include <memory>
#include <optional>

#include "mission/tasks/task.h"

namespace interceptor::testing {

struct TaskBench {
  MissionConfig cfg;
  Knowledge know;
  VehicleState state;
  Percepts percepts;
  Detections hand;  // the hand camera, looking along +x from where the vehicle starts
  std::optional<Vec3> point_W;
  std::optional<double> basket_since;
  std::unique_ptr<Task> task;

  explicit TaskBench(TaskKind kind) : task(MakeTask(kind)) {
    cfg.uav = "uav1";
    cfg.scan_W = {Vec3(-20, 0, 10), Vec3(20, 0, 10)};
    cfg.scan_facing_W = Vec3::UnitY();
    cfg.standby_W = Vec3(0, -10, 6);
    cfg.landing_spot_W = Vec3(2, 4, 0);
    cfg.zone_center_W = Vec3(0, 4, 0);
    cfg.lawnmower_W = {Vec3(-10, -10, 4), Vec3(10, -10, 4), Vec3(10, 10, 4)};
    cfg.balloon_count = 2;
    state.armed = state.airborne = true;
    state.arm_extended = true;
    state.p_W = Vec3(0, 0, 5);
    AimHandCamera();
  }
  void AimHandCamera();
  // The hand camera sees the ball at ball_W at time t, and so does the knowledge.
  void SeeBallAt(const Vec3& ball_W, double t);
  TaskContext Ctx(double t, double dt = 0.02) const {
    return TaskContext{t, dt, state, percepts, cfg, know, point_W, basket_since};
  }
  void Activate(double t, const VehicleCommand& last_setpoint = {}) { task->Activate(Ctx(t), last_setpoint); }
  TaskOutput Update(double t) { return task->Update(Ctx(t)); }
};

// A hand camera at p_W looking along body x of a level vehicle facing +x (W ENU): optical z
// forward, x right, y down.
inline Pose ForwardCamera(const Vec3& p_W) {
  Pose X_WC;
  X_WC.p = p_W;
  X_WC.R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return X_WC;
}

// A detection of class cls at target_W, seen by a camera at X_WC, with its range.
inline Detection SeenAt(const Pose& X_WC, const Vec3& target_W, DetectionClass cls) {
  Detection d;
  d.cls = cls;
  const Vec3 r_C = X_WC.inverse().apply(target_W);
  d.range = r_C.norm();
  d.los_C = r_C / d.range;
  d.confidence = 0.9;
  return d;
}

// The hand camera's frame holds one detection of class cls at target_W, with its pixel by the
// camera's intrinsics, captured at t; the bench's percepts point at it.
inline void SeeInHand(Detections& hand, Percepts& percepts, const Vec3& target_W, DetectionClass cls, double t,
                      double radius_px = 10) {
  Detection d = SeenAt(hand.X_WC, target_W, cls);
  d.center_px =
      Vec2(hand.K.cx + hand.K.fx * d.los_C.x() / d.los_C.z(), hand.K.cy + hand.K.fy * d.los_C.y() / d.los_C.z());
  d.radius_px = radius_px;
  hand.items = {d};
  hand.t_capture = t;
  percepts.hand = &hand;
}

inline void TaskBench::AimHandCamera() { hand.X_WC = ForwardCamera(state.p_W); }

inline void TaskBench::SeeBallAt(const Vec3& ball_W, double t) {
  SeeInHand(hand, percepts, ball_W, DetectionClass::kBall, t);
  know.last_ball_seen = t;
}

}  // namespace interceptor::testing
