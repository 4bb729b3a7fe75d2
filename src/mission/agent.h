// The agent: one UAV's onboard loop (the paper's Sections 5 and 6).
//
//   inputs  per control tick (50 Hz): time, the vehicle state, this tick's perception
//           (Detections of the hand, gimbal and landing cameras when they have a new frame),
//           the bus inbox
//   outputs the VehicleCommand for the autopilot, the outbox (state to everyone at 10 Hz,
//           heartbeat to the master, task status to the master and the others), task switches
//           with their reasons
//
// It runs the safety layers (collision avoidance on the shared states, the geo-fence) always,
// and one mission task at a time. It follows the master's assignments; when it loses the master
// (no heartbeat for master_timeout) it carries on with its task and then with the rest of its
// role on its own, doing what the master would from the others' statuses (the other grabber has
// the ball: to the balloons; it lost it: take over; the balloons are done: land), and rejoins
// when the master is heard again (the paper's lesson 3).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "comms/messages.h"
#include "guidance/mixer.h"
#include "guidance/sac.h"
#include "mission/tasks.h"

namespace interceptor {

struct TaskSwitch {
  double t = 0;
  std::string uav;
  TaskKind from = TaskKind::kIdle, to = TaskKind::kIdle;
  std::string reason;
};

// What survives a restart of the process: enough to resume without losing or repeating a pop,
// a grab or a task.
struct AgentSnapshot {
  TaskKind task = TaskKind::kIdle;
  int assignment_seq = 0;
  int popped = 0;
  bool grabbed = false;
  std::vector<BalloonRecord> balloons;
  std::vector<Vec3> ball_track_W;
};

class Agent {
 public:
  Agent(const MissionConfig& cfg, Geofence fence);

  struct Outputs {
    VehicleCommand cmd;
    std::vector<std::pair<std::string, Message>> outbox;  // (to, message); to "" = everyone
    std::vector<TaskSwitch> switches;
    std::vector<std::string> events;
  };
  Outputs Step(double t, double dt, const VehicleState& state, const Percepts& percepts,
               const std::vector<Envelope>& inbox);

  TaskKind task() const { return task_ ? task_->kind() : TaskKind::kIdle; }
  const Knowledge& knowledge() const { return know_; }
  const MissionConfig& config() const { return cfg_; }
  bool MasterAlive(double t) const { return t - master_heard_ < kMasterTimeout; }
  bool grabbed() const { return grabbed_; }
  int fence_interventions() const { return fenced_; }
  int rejected_inputs() const { return mixer_.rejected(); }

  AgentSnapshot Snapshot() const;
  void Restore(const AgentSnapshot& s, double t);

  static constexpr double kMasterTimeout = 2.0;  // [s]

 private:
  void Switch(TaskKind to, const std::string& reason, double t, const VehicleState& s, Outputs& out);
  TaskKind NextOnEvent(TaskKind current, const std::string& event) const;
  // A task status to the master: what runs now and what happened.
  void Report(const std::string& event, double t, Outputs& out, const std::string& detail = "",
              const Vec3& point_W = Vec3::Constant(std::nan("")));
  // The others' statuses, and what this agent does with them while the master is lost.
  void HearPeer(const TaskStatusMsg& st);
  void ActWithoutMaster(double t, const VehicleState& s, Outputs& out);

  MissionConfig cfg_;
  CommandMixer mixer_;
  AdaptiveVelocityController sac_;
  Knowledge know_;
  std::unique_ptr<Task> task_;
  Vec3 task_point_W_ = Vec3::Zero();
  int assignment_seq_ = 0;
  double master_heard_ = -1e9;
  double last_state_sent_ = -1e9, last_heartbeat_ = -1e9;
  std::map<std::string, UavStateMsg> neighbours_;
  bool grabbed_ = false;
  double grabbed_at_ = -1;  // [s] when this vehicle grabbed the ball (-1: not, or restored)
  DebouncedSwitch basket_{kBasketSwitchDropout};  // the basket's limit switches
  bool master_alive_ = false, master_lost_ = false;
  struct Team {
    std::string grabbed_by;      // a peer holds the ball
    std::string lost_ball_by;    // a peer lost the ball (and nobody has it since)
    bool ball_gone = false;
    BalloonTally popped;         // where the peers saw their balloons gone
  } team_;
  bool balloons_done_ = false, ball_gone_ = false;  // reported to the master with every status
  bool started_ = false;
  int fenced_ = 0;
  int priority_ = 0;
};

}  // namespace interceptor
