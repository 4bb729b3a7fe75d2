// The master of the Operation Management System (the paper's Section 6).
//
//   inputs  (every 0.2 s) the time and the bus inbox: the agents' states, heartbeats and task
//           status
//   outputs assignments to the agents, its own heartbeat, and the allocation log
//
// It allocates the static tasks at the start (take-off, then exploration by role), creates the
// dynamic ones on events (a detection makes one grabber track and the other stand by; a path
// estimate starts the grab; a lost ball hands over to the other grabber; a grab frees the other
// grabber for the balloons), monitors every UAV's heartbeat and reallocates a dead vehicle's
// task (and, after kVehicleLinkGrace, the task of one whose autopilot link is lost), and applies the fail-safes (everyone lands before the time runs out). A master started
// in mid-mission (a restart after a crash) rebuilds its view from each agent's last task status
// (the DDS bus keeps it, transient local): tasks, assignment numbers, grab and balloon progress.
//
// Two masters: each heartbeat and assignment carries the master's epoch, and the oldest live
// master commands (the rule of mission/master_follower.h, which the agents apply). A master that
// hears an older one's heartbeat stands by: it keeps its heartbeat (so that it is seen) and its
// view of the fleet (every status rebuilds it, as a restart's history does) and assigns nothing;
// when the older one has been silent for kHeartbeatTimeout it takes command. A master process
// listens for one heartbeat period before it first commands, standing by, so that it hears an
// older master before it speaks. Each master logs the
// other's first hearing (Master.ASecondMasterStandsByAndTakesOverWhenTheFirstFallsSilent).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "msgs/messages.h"
#include "core/scenario.h"
#include "mission/knowledge.h"

namespace interceptor {

struct Allocation {
  double t = 0;
  std::string uav;
  TaskKind task = TaskKind::kIdle;
  std::string reason;
};

class Master {
 public:
  // epoch: this master's (its start time); none: the time of its first step. listen_s: how long
  // it listens before it commands (to hear an older master's heartbeat first), standing by.
  explicit Master(const Scenario& scenario, std::optional<double> epoch = std::nullopt, double listen_s = 0);
  std::vector<std::pair<std::string, Message>> Step(double t, const std::vector<Envelope>& inbox);
  const std::vector<Allocation>& log() const { return log_; }
  bool Alive(const std::string& uav, double t) const;
  TaskKind TaskOf(const std::string& uav) const;
  std::optional<double> epoch() const { return epoch_; }
  bool standing_by() const { return standing_by_ || listening_; }
  // An operator's order: every vehicle not yet down lands now, whatever its task, and no other
  // task is assigned after it (the master process does it on SIGUSR1). Returns what to send.
  std::vector<std::pair<std::string, Message>> LandAll(double t, const std::string& reason);

  static constexpr double kHeartbeatTimeout = 3.0;  // [s] a UAV unheard this long has failed
  static constexpr double kLandReserve = 90.0;      // [s]
  static constexpr double kHistorySlack = 0.5;      // [s] a status older than the master's start by this is history
  // [s] a vehicle whose agent has reported its autopilot link lost this long has its work given
  // to another (Reallocate); when the link is back it takes work that does not clash with that.
  static constexpr double kVehicleLinkGrace = 1.0;

 private:
  struct Member {
    UavRole role = UavRole::kGrabber;
    std::optional<double> heard;  // [s] last heard from
    TaskKind task = TaskKind::kIdle;
    int seq = 0;
    bool failed = false;
    bool done = false;  // landed after its work
    bool balloons_said_done = false;
    std::optional<double> link_lost_since;  // [s] its agent said its vehicle link is lost
    bool link_reallocated = false;          // ... and its work went to another
    UavStateMsg state;
  };
  void OnBallDetected(const std::string& uav, const std::string& other, double t,
                      std::vector<std::pair<std::string, Message>>& out);
  void OnBallLost(const std::string& uav, const std::string& other, double t,
                  std::vector<std::pair<std::string, Message>>& out);
  void OnBallOnGround(double t, std::vector<std::pair<std::string, Message>>& out);
  void OnGrabbed(const std::string& uav, const std::string& other, double t,
                 std::vector<std::pair<std::string, Message>>& out);
  void OnBalloonsSaidDone(double t, std::vector<std::pair<std::string, Message>>& out);
  void Assign(const std::string& uav, TaskKind task, const std::string& reason, double t,
              std::vector<std::pair<std::string, Message>>& out);
  void OnEvent(const TaskStatusMsg& st, double t, std::vector<std::pair<std::string, Message>>& out);
  // The stages of Step, in order.
  void HearMasters(double t, const std::vector<Envelope>& inbox);
  bool History(const TaskStatusMsg& st) const;
  void ReadInbox(double t, const std::vector<Envelope>& inbox);
  void WatchHeartbeats(double t, std::vector<std::pair<std::string, Message>>& out);
  void WatchVehicleLinks(double t, std::vector<std::pair<std::string, Message>>& out);
  void OnVehicleLinkBack(const std::string& uav, double t, std::vector<std::pair<std::string, Message>>& out);
  // `reason` as the new holder's allocation says it.
  void Reallocate(const std::string& failed, TaskKind lost, const std::string& reason, double t,
                  std::vector<std::pair<std::string, Message>>& out);
  std::string OtherGrabber(const std::string& uav) const;
  // Every balloon is popped: whoever is on balloons lands.
  void BalloonsDone(const std::string& reason, double t, std::vector<std::pair<std::string, Message>>& out);
  void LandEveryone(const std::string& reason, double t, std::vector<std::pair<std::string, Message>>& out);
  void Heartbeat(double t, std::vector<std::pair<std::string, Message>>& out);  // every kHeartbeatEvery

  const Scenario& scenario_;
  std::map<std::string, Member> members_;
  std::vector<Allocation> log_;
  bool ball_grabbed_ = false;
  bool ball_gone_ = false;  // it fell to the ground
  bool balloons_done_ = false;
  bool path_known_ = false;
  std::optional<double> last_heartbeat_;  // [s] last sent
  bool landing_all_ = false;
  bool operator_land_all_ = false;    // LandAll: only landings from now on
  std::optional<double> started_at_;  // [s] the time of the first step
  BalloonTally popped_;               // balloons confirmed gone, by anyone
  std::optional<double> epoch_;
  std::map<double, double> masters_;  // other masters: epoch -> [s] last heard
  double listen_s_ = 0;
  bool standing_by_ = false;  // an older master commands
  bool listening_ = false;    // within listen_s of the first step
};

}  // namespace interceptor
