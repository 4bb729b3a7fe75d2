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
#include <optional>
#include <string>
#include <vector>

#include "guidance/mixer.h"
#include "guidance/sac.h"
#include "mission/debounced_switch.h"
#include "mission/master_follower.h"
#include "mission/tasks/task.h"
#include "msgs/messages.h"

namespace interceptor {

struct TaskSwitch {
  double t = 0;
  std::string uav;
  TaskKind from = TaskKind::kIdle, to = TaskKind::kIdle;
  std::string reason;
};

// An event the agent concluded this tick, with what the record says of it (path_fit: the fit's
// figures).
struct AgentEvent {
  MissionEvent kind;
  std::string detail;
  bool operator==(MissionEvent k) const { return kind == k; }
};

// What the run's checkpoint keeps of an agent, compared after a replay to prove the resumed run
// is the one that was killed: its task, progress and knowledge of the balloons and the ball.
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
    std::vector<AgentEvent> events;
  };
  Outputs Step(double t, double dt, const VehicleState& state, const Percepts& percepts,
               const std::vector<Envelope>& inbox);

  TaskKind task() const { return task_ ? task_->kind() : TaskKind::kIdle; }
  const Knowledge& knowledge() const { return know_; }
  const MissionConfig& config() const { return cfg_; }
  bool MasterAlive(double t) const { return master_.Alive(t); }
  // Whose orders it takes, and the heartbeats and assignments it refused.
  const MasterFollower& master() const { return master_; }
  bool grabbed() const { return grabbed_; }
  int fence_interventions() const { return fenced_; }
  int rejected_inputs() const { return mixer_.rejected(); }

  AgentSnapshot Snapshot() const;

  static constexpr double kMasterTimeout = 2.0;  // [s]
  // Cut off from the fleet: no master and no teammate heard for this long, though some were
  // (a partition of its network, which the master sees as this vehicle's loss).
  static constexpr double kAloneAfter = 3.0;  // [s]

 private:
  // The stages of one Step, in order.
  void ReadInbox(double t, const VehicleState& s, const std::vector<Envelope>& inbox, Outputs& out);
  void WatchMaster(double t, const VehicleState& s, Outputs& out);
  bool Alone(double t) const;  // kAloneAfter without the master or any teammate
  // True while the vehicle's state is stale (VehicleState::link_ok false): the agent then holds
  // and tells the master (which gives its work to another after Master::kVehicleLinkGrace).
  bool WatchVehicleLink(double t, const VehicleState& s, Outputs& out);
  void Perceive(double t, const VehicleState& s, const Percepts& p, Outputs& out);
  void Supervise(double t, const VehicleState& s, std::optional<double> basket_since, Outputs& out);
  TaskOutput RunTask(const TaskContext& ctx, Outputs& out);
  std::vector<Neighbour> Obstacles(double t, const VehicleState& s) const;
  VehicleCommand Command(double t, double dt, const VehicleState& s, const TaskOutput& o,
                         const std::vector<Neighbour>& nbrs);
  void Share(double t, const VehicleState& s, Outputs& out);

  void Switch(TaskKind to, const std::string& reason, double t, const VehicleState& s, Outputs& out);
  TaskKind NextOnEvent(TaskKind current, MissionEvent event) const;
  // A task status to the master: what runs now and what happened.
  void Report(MissionEvent event, double t, Outputs& out, const std::string& detail = "",
              const std::optional<Vec3>& point_W = std::nullopt);
  // The others' statuses, and what this agent does with them while the master is lost.
  void HearPeer(const TaskStatusMsg& st);
  void HearEstimate(const TargetEstimateMsg& e);
  TargetEstimateMsg Estimate() const;  // the ball and its fitted path, for the others
  void ActWithoutMaster(double t, const VehicleState& s, Outputs& out);

  MissionConfig cfg_;
  CommandMixer mixer_;
  AdaptiveVelocityController sac_;
  Knowledge know_;
  std::unique_ptr<Task> task_;
  std::optional<Vec3> task_point_W_;
  MasterFollower master_{kMasterTimeout};
  std::optional<double> last_state_sent_, last_heartbeat_, last_estimate_sent_;
  std::optional<TargetEstimateMsg> team_ball_;  // the latest a teammate shared
  std::map<std::string, UavStateMsg> neighbours_;
  bool grabbed_ = false;
  std::optional<double> grabbed_at_;              // [s] when this vehicle grabbed the ball
  DebouncedSwitch basket_{kBasketSwitchDropout};  // the basket's limit switches
  bool master_alive_ = false, master_lost_ = false;
  struct Team {
    std::string grabbed_by;    // a peer holds the ball
    std::string lost_ball_by;  // a peer lost the ball (and nobody has it since)
    bool ball_gone = false;
    BalloonTally popped;  // where the peers saw their balloons gone
  } team_;
  bool balloons_done_ = false, ball_gone_ = false;  // reported to the master with every status
  bool started_ = false;
  int fenced_ = 0;
  VehicleCommand last_cmd_;  // the command of the last tick, which the next task starts from
  bool vehicle_link_lost_ = false;
  int priority_ = 0;
};

}  // namespace interceptor
