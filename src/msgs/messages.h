// The messages agents and the master exchange (the paper's Section 6: agents share only position
// and velocity among themselves; the master also gets task status and assigns tasks).
// Plain structs; the DDS bus maps each to an IDL type of the same fields (comms/dds_convert.h,
// where an absent point travels as NaN and an event as its name).
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/frames.h"
#include "msgs/vocabulary.h"

namespace interceptor {

struct UavStateMsg {
  std::string uav;
  double stamp = 0;         // [s]
  Vec3 p_W = Vec3::Zero();  // [m]
  Vec3 v_W = Vec3::Zero();  // [m/s]
  double yaw = 0;           // [rad]
  int priority = 0;         // for collision avoidance: higher is more important
  bool airborne = false;
};

struct HeartbeatMsg {
  std::string sender;
  double stamp = 0;
  double epoch = 0;  // the master's: its epoch (TaskAssignmentMsg::epoch); an agent's: 0
};

// The master's word: which task a UAV runs now. `seq` increases with every assignment to the
// UAV; `epoch` names the master that sent it (its start time: the process's wall clock in
// distributed mode, its first step's time in one process), so that a second master's word is
// told from the first's (mission/master_follower.h says whose an agent takes).
struct TaskAssignmentMsg {
  std::string uav;
  int seq = 0;
  TaskKind task = TaskKind::kIdle;
  std::optional<Vec3> point_W;  // standby point or landing spot, where the task uses one
  std::string reason;
  double stamp = 0;
  double epoch = 0;  // [s]
};

// An assignment's number moves on by at least one and at most kMaxAssignmentSeqJump, for the
// agent that takes it and for a master continuing an agent's numbering: one sample with a far-off
// number (a forged 2147483647) cannot lock out the master's next assignments
// (MasterFollower.AFarJumpOfTheSequenceIsRefused).
constexpr int kMaxAssignmentSeqJump = 1000;
constexpr bool SeqAdvances(int last, int next) {
  return next > last && static_cast<long long>(next) - last <= kMaxAssignmentSeqJump;
}

// An agent's report: what it runs, and what happened (task_started with every switch, and each
// MissionEvent its tasks conclude).
struct TaskStatusMsg {
  std::string uav;
  TaskKind task = TaskKind::kIdle;
  int assignment_seq = 0;
  MissionEvent event = MissionEvent::kTaskStarted;
  int count = 0;  // popped balloons so far
  double stamp = 0;
  std::string detail;           // task_started: why the task changed
  std::optional<Vec3> point_W;  // popped: where the balloon was; task_started of a pop: the balloon it flies at
  // What this agent knows of the mission, so that a restarted master rebuilds its view from the
  // agents' last reports.
  bool grabbed = false;        // this agent holds the ball
  bool path_known = false;     // it has a good fit of the ball's path
  bool balloons_done = false;  // it has popped or given up every balloon it knows
  bool ball_gone = false;      // it saw the ball on the ground
};

// A shared estimate of the ball's path, so that the other grabber can resume without refitting.
struct TargetEstimateMsg {
  std::string sender;
  double stamp = 0;
  Vec3 p_W = Vec3::Zero();
  Vec3 v_W = Vec3::Zero();
  bool path_valid = false;
  int shape = 0;  // PathShape
  Vec3 center_W = Vec3::Zero();
  double length = 0, width = 0, yaw = 0, pitch = 0, roll = 0;
  double path_s = 0;  // [m] arc length of the target now
};

using Message = std::variant<UavStateMsg, HeartbeatMsg, TaskAssignmentMsg, TaskStatusMsg, TargetEstimateMsg>;

struct Envelope {
  std::string from;
  std::string to;   // empty: everyone
  double sent = 0;  // [s]
  Message msg;
};

}  // namespace interceptor
