#include "mission/agent.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace interceptor {

namespace {
constexpr double kStateEvery = 0.1;      // [s] 10 Hz state to the others
constexpr double kHeartbeatEvery = 0.5;  // [s]
constexpr double kNeighbourStale = 1.0;  // [s]
constexpr double kClaimStale = 3.0;      // [s] a silent teammate's pop claims nothing
constexpr double kEstimateEvery = 0.2;   // [s] the ball's estimate (and a good fit of its path) to the others
constexpr double kEstimateFresh =
    0.5;  // [s] the ball seen this lately is shared; a shared one this old is kept clear of
constexpr int kTeamPathSamples = 512;        // a shared path is only kept clear of
constexpr double kTargetObstacleFor = 2.0;   // [s] after the ball was last seen
constexpr int kTargetPriority = 100;         // the target never yields
constexpr double kDroneAfterGrabFor = 40.0;  // [s] the drone, predicted along its path, stays an obstacle
constexpr double kBasketConfirm = 1.0;       // [s] switches on this long outside the grab: the ball is aboard
const char* kMaster = "master";

// Due every `every` seconds since `last` (never sent: due now); marks it sent.
bool Due(double t, double every, std::optional<double>& last) {
  if (last && t - *last < every) return false;
  last = t;
  return true;
}
}  // namespace

Agent::Agent(const MissionConfig& cfg, Geofence fence)
    : cfg_(cfg),
      mixer_(std::move(fence), CollisionAvoidance(), MixerLimits{cfg.max_speed, 3.0, 2.0, 1.5}),
      task_(MakeTask(TaskKind::kIdle)) {}

TaskKind Agent::NextOnEvent(TaskKind k, MissionEvent e) const {
  // The role's own plan, used whenever the master does not say otherwise.
  switch (e) {
    case MissionEvent::kTakeoffDone:
      return cfg_.role == UavRole::kGrabber ? TaskKind::kExploreGrab : TaskKind::kExplorePop;
    case MissionEvent::kBallDetected:
      return know_.fit.good || cfg_.strategy == GrabStrategy::kPursuit ? TaskKind::kGrab : TaskKind::kTrack;
    case MissionEvent::kPathEstimated: return TaskKind::kGrab;
    case MissionEvent::kBallLost:
    case MissionEvent::kGrabMissed: return TaskKind::kExploreGrab;
    case MissionEvent::kGrabbed:
    case MissionEvent::kBallOnGround: return TaskKind::kLand;
    case MissionEvent::kBalloonDetected: return TaskKind::kPop;
    case MissionEvent::kPopped:
    case MissionEvent::kPopFailed:
    case MissionEvent::kPoppedByTeam:
    case MissionEvent::kPopYielded: return TaskKind::kExplorePop;
    case MissionEvent::kBalloonsDone: return TaskKind::kLand;
    case MissionEvent::kLanded: return TaskKind::kIdle;
    case MissionEvent::kTaskStarted:
    case MissionEvent::kPassMissed:
    case MissionEvent::kPassGivenUp:
    case MissionEvent::kMasterLost:
    case MissionEvent::kMasterBack:
    case MissionEvent::kPathFitGood:
    case MissionEvent::kPathFit:
    case MissionEvent::kVehicleLinkLost:
    case MissionEvent::kVehicleLinkBack: return k;
  }
  return k;
}

void Agent::Switch(TaskKind to, const std::string& reason, double t, const VehicleState& s, Outputs& out) {
  const TaskKind from = task();
  if (from == to) return;
  task_->Deactivate();
  task_ = MakeTask(to);
  Percepts none;
  const TaskContext ctx{t, 0.0, s, none, cfg_, know_, task_point_W_, std::nullopt};
  task_->Activate(ctx, last_cmd_);
  out.switches.push_back({t, cfg_.uav, from, to, reason});
  Report(MissionEvent::kTaskStarted, t, out, reason, task_->Claim(know_));
}

void Agent::HearPeer(const TaskStatusMsg& st) {
  if (st.event == MissionEvent::kTaskStarted) SetClaim(know_, st.uav, st.point_W, st.stamp);
  if (st.grabbed) team_.grabbed_by = st.uav;
  team_.ball_gone |= st.ball_gone;
  if (st.event == MissionEvent::kPopped && st.point_W) {
    team_.popped.Add(*st.point_W);
    MarkPoppedByTeam(know_, *st.point_W);
  }
  if (st.event == MissionEvent::kBallLost || st.event == MissionEvent::kGrabMissed) team_.lost_ball_by = st.uav;
  if (st.event == MissionEvent::kBallDetected || st.task == TaskKind::kTrack || st.task == TaskKind::kGrab)
    team_.lost_ball_by.clear();
}

void Agent::ActWithoutMaster(double t, const VehicleState& s, Outputs& out) {
  // What the master would have said, from what the other agents report (the paper's lesson 3:
  // a vehicle cut off from the master finishes the team's work, not only its own task).
  const TaskKind k = task();
  BalloonTally popped = team_.popped;
  for (const BalloonRecord& b : know_.balloons)
    if (b.popped_here) popped.Add(b.p_W);
  const bool balloons_done = popped.count() >= cfg_.balloon_count;
  if (cfg_.role == UavRole::kGrabber && !grabbed_ && (!team_.grabbed_by.empty() || team_.ball_gone) &&
      (k == TaskKind::kGrabStandby || k == TaskKind::kExploreGrab || k == TaskKind::kTrack || k == TaskKind::kGrab)) {
    const std::string why = team_.ball_gone ? "the ball is on the ground" : team_.grabbed_by + " grabbed the ball";
    Switch(balloons_done ? TaskKind::kLand : TaskKind::kExplorePop, "no master: " + why, t, s, out);
  } else if (balloons_done && k == TaskKind::kExplorePop) {
    Switch(TaskKind::kLand, "no master: all balloons popped", t, s, out);
  } else if (cfg_.role == UavRole::kGrabber && !grabbed_ && Alone(t) &&
             (k == TaskKind::kTrack || k == TaskKind::kGrab || k == TaskKind::kExploreGrab)) {
    // The master, which has lost this vehicle, gives the ball to the other grabber; this one
    // leaves its airspace, where neither would see the other (DistributedTest.WithThirtyPercent...
    // ...AndAPartitionOfAnother..., Agent.AGrabberCutOffFromTheFleetLeavesTheBall).
    Switch(TaskKind::kGrabStandby, "alone: cut off from the fleet, the ball is the other grabber's", t, s, out);
  } else if (k == TaskKind::kGrabStandby && !team_.lost_ball_by.empty()) {
    Switch(TaskKind::kExploreGrab, "no master: handover, " + team_.lost_ball_by + " lost the ball", t, s, out);
    team_.lost_ball_by.clear();
  }
}

bool Agent::Alone(double t) const {
  if (MasterAlive(t) || neighbours_.empty()) return false;
  return std::all_of(neighbours_.begin(), neighbours_.end(),
                     [&](const auto& n) { return t - n.second.stamp > kAloneAfter; });
}

void Agent::Report(MissionEvent event, double t, Outputs& out, const std::string& detail,
                   const std::optional<Vec3>& point_W) {
  if (event == MissionEvent::kBalloonsDone) balloons_done_ = true;
  if (event == MissionEvent::kBallOnGround) ball_gone_ = true;
  TaskStatusMsg st;
  st.uav = cfg_.uav;
  st.task = task();
  st.assignment_seq = master_.seq();
  st.event = event;
  st.count = know_.popped;
  st.stamp = t;
  st.detail = detail;
  st.point_W = point_W;
  st.grabbed = grabbed_;
  st.path_known = know_.fit.good;
  st.balloons_done = balloons_done_;
  st.ball_gone = ball_gone_;
  out.outbox.emplace_back("", st);  // the master's, and the others' (they act on it without one)
}

Agent::Outputs Agent::Step(double t, double dt, const VehicleState& s, const Percepts& p,
                           const std::vector<Envelope>& inbox) {
  Outputs out;
  if (!started_) {
    started_ = true;
    Switch(TaskKind::kTakeoff, "mission start", t, s, out);
  }
  ReadInbox(t, s, inbox, out);
  WatchMaster(t, s, out);
  if (WatchVehicleLink(t, s, out)) {
    // A stale state commands nothing: hold where the autopilot is, the task paused, until the
    // link is back (tests/integration/mission_test.cc, Mission.AVehicleLinkCutFor5sHoldsThenGoesOn).
    VehicleCommand hold;
    hold.stamp = t;
    hold.mode = FlightMode::kHold;
    hold.extend_arm = last_cmd_.extend_arm;
    out.cmd = last_cmd_ = hold;
    Share(t, s, out);
    return out;
  }
  Perceive(t, s, p, out);
  const std::optional<double> basket_since = basket_.Update(t, s.limit_switch);
  Supervise(t, s, basket_since, out);
  const TaskContext ctx{t, dt, s, p, cfg_, know_, task_point_W_, basket_since};
  const TaskOutput o = RunTask(ctx, out);
  out.cmd = Command(t, dt, s, o, Obstacles(t, s));
  last_cmd_ = out.cmd;
  Share(t, s, out);
  return out;
}

// The bus: the master's heartbeat and assignments, the others' states, shared estimates.
void Agent::ReadInbox(double t, const VehicleState& s, const std::vector<Envelope>& inbox, Outputs& out) {
  for (const Envelope& e : inbox) {
    if (const auto* hb = std::get_if<HeartbeatMsg>(&e.msg); hb && hb->sender == kMaster) master_.Hear(hb->epoch, t);
    if (const auto* st = std::get_if<UavStateMsg>(&e.msg); st && st->uav != cfg_.uav) neighbours_[st->uav] = *st;
    if (const auto* st = std::get_if<TaskStatusMsg>(&e.msg); st && st->uav != cfg_.uav) HearPeer(*st);
    if (const auto* est = std::get_if<TargetEstimateMsg>(&e.msg); est && est->sender != cfg_.uav) HearEstimate(*est);
    if (const auto* a = std::get_if<TaskAssignmentMsg>(&e.msg);
        a && a->uav == cfg_.uav && master_.Judge(*a, t) == OrderVerdict::kTaken) {
      const bool down = task() == TaskKind::kIdle && !s.airborne && started_ && t > 1.0;
      if (!down && !(grabbed_ && a->task != TaskKind::kLand && a->task != TaskKind::kExplorePop)) {
        task_point_W_ = a->point_W;
        Switch(a->task, "master: " + a->reason, t, s, out);
      }
    }
  }
  std::erase_if(know_.pop_claims, [&](const PopClaim& c) {
    const auto it = neighbours_.find(c.uav);
    return it == neighbours_.end() || t - it->second.stamp > kClaimStale;
  });
}

// The master's loss and return, told to the master (and whoever records the mission); without
// it, the agent does what the master would.
void Agent::WatchMaster(double t, const VehicleState& s, Outputs& out) {
  if (const bool alive = MasterAlive(t); alive != master_alive_) {
    master_alive_ = alive;
    if (alive ? master_lost_ : master_.heard().has_value()) {  // not the first hearing at the start
      master_lost_ |= !alive;
      const MissionEvent e = alive ? MissionEvent::kMasterBack : MissionEvent::kMasterLost;
      out.events.push_back({e, ""});
      Report(e, t, out);
    }
  }
  if (!MasterAlive(t) && started_) ActWithoutMaster(t, s, out);
}

bool Agent::WatchVehicleLink(double t, const VehicleState& s, Outputs& out) {
  if (s.link_ok == !vehicle_link_lost_) return vehicle_link_lost_;
  vehicle_link_lost_ = !s.link_ok;
  const MissionEvent e = vehicle_link_lost_ ? MissionEvent::kVehicleLinkLost : MissionEvent::kVehicleLinkBack;
  out.events.push_back({e, ""});
  Report(e, t, out);
  return vehicle_link_lost_;
}

// Perception into knowledge: balloons, the ball, intruders, and the ball's path.
void Agent::Perceive(double t, const VehicleState& s, const Percepts& p, Outputs& out) {
  const BalloonPrior prior{cfg_.pole_height - 0.5, cfg_.pole_height + 2 * cfg_.balloon_radius + 1.5};
  if (p.hand) AbsorbDetections(know_, *p.hand, s.p_W, true, prior);
  if (p.gimbal) AbsorbDetections(know_, *p.gimbal, s.p_W, false, prior);
  if (p.hand || p.gimbal) {
    std::vector<Vec3> team_W;  // where the teammates say they are: their detections are no intruder
    for (const auto& [id, st] : neighbours_)
      if (t - st.stamp < kNeighbourStale) team_W.push_back(st.p_W);
    for (const Detections* d : {p.hand, p.gimbal})
      if (d) know_.intruder.Absorb(*d, team_W);
  }
  if (cfg_.role == UavRole::kGrabber && MaybeFitPath(know_, t)) out.events.push_back({MissionEvent::kPathFitGood, ""});
  if (know_.last_fit == t) {  // fitted this tick
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s rms %.2f coverage %.2f points %d", ToString(know_.fit.params.shape),
                  know_.fit.rms, know_.fit.coverage, know_.fit.points);
    out.events.push_back({MissionEvent::kPathFit, buf});
  }
}

// What overrides the task: the end of the mission's time (everyone lands), and the ball in the
// basket outside the grab (the grab ended, its ball out of view too long, while the ball still
// rattled on the switches, or a ball fell in): a grab all the same.
void Agent::Supervise(double t, const VehicleState& s, std::optional<double> basket_since, Outputs& out) {
  if (t > cfg_.duration - cfg_.land_reserve && task() != TaskKind::kLand && task() != TaskKind::kIdle)
    Switch(TaskKind::kLand, "mission time", t, s, out);
  if (cfg_.role == UavRole::kGrabber && !grabbed_ && task() != TaskKind::kGrab && s.airborne && s.limit_switch &&
      basket_since && t - *basket_since > kBasketConfirm) {
    grabbed_ = true;
    grabbed_at_ = t;
    out.events.push_back({MissionEvent::kGrabbed, ""});
    Report(MissionEvent::kGrabbed, t, out, "the ball in the basket");
    Switch(TaskKind::kLand, "the ball in the basket", t, s, out);
  }
}

// The task's tick: its verdict applied to the knowledge, its event reported, and the next task
// when it is done or failed.
TaskOutput Agent::RunTask(const TaskContext& ctx, Outputs& out) {
  TaskOutput o = task_->Update(ctx);
  if (o.balloon) ApplyVerdict(*o.balloon, know_);
  priority_ = o.priority;
  if (!o.event) return o;
  const MissionEvent e = *o.event;
  out.events.push_back({e, ""});
  if (e == MissionEvent::kGrabbed) grabbed_ = true, grabbed_at_ = ctx.t;
  Report(e, ctx.t, out, "", o.event_point_W);
  if (o.done || o.failed) Switch(NextOnEvent(task(), e), ToString(e), ctx.t, ctx.state, out);
  return o;
}

// The teammates, airborne or landed; and every task that is not after the ball keeps clear of the target, where this vehicle saw it
// lately: the ball on its tether, as one obstacle at the tether's middle (not once the ball is
// in this vehicle's own basket, which would repel it from itself; not a ball lying on the ground
// or in a teammate's basket), the drone as the cameras see it (it flies on after its ball is
// gone), and after this vehicle's grab the drone where its path and speed say (it flies on
// close by, unseen behind the vehicle).
std::vector<Neighbour> Agent::Obstacles(double t, const VehicleState& s) const {
  std::vector<Neighbour> nbrs;
  // A teammate on the ground is an obstacle that cannot yield: a grabber kept low by the drone
  // above it once flew into a landed one (seed 1015 of the randomized campaign).
  for (const auto& [id, st] : neighbours_)
    if (t - st.stamp < kNeighbourStale)
      nbrs.push_back({id, st.p_W, st.airborne ? st.v_W : Vec3::Zero(), st.airborne ? st.priority : kTargetPriority});
  if (task() == TaskKind::kTrack || task() == TaskKind::kGrab) return nbrs;
  if (!grabbed_ && team_.grabbed_by.empty() && !s.limit_switch && know_.ball_ekf.initialised() &&
      know_.last_ball_seen && t - *know_.last_ball_seen < kTargetObstacleFor && !know_.ball_low_since)
    nbrs.push_back({"target", know_.ball_ekf.position() + Vec3(0, 0, cfg_.tether / 2), know_.ball_ekf.velocity(),
                    kTargetPriority});
  // Out of view, the ball where a teammate sees it: a grabber standing by on its way once had a
  // rotor knock it off its tether (seed 1090 of the randomized campaign).
  const bool own_fresh = know_.last_ball_seen && t - *know_.last_ball_seen < kTargetObstacleFor;
  if (!own_fresh && !grabbed_ && team_.grabbed_by.empty() && !team_.ball_gone && team_ball_ &&
      t - team_ball_->stamp < kEstimateFresh)
    nbrs.push_back({"target", team_ball_->p_W + (t - team_ball_->stamp) * team_ball_->v_W + Vec3(0, 0, cfg_.tether / 2),
                    team_ball_->v_W, kTargetPriority});
  Vec3 drone_W, drone_v_W;
  if (grabbed_ && grabbed_at_ && t - *grabbed_at_ < kDroneAfterGrabFor && PredictDrone(know_, t, drone_W, drone_v_W))
    nbrs.push_back({"target", drone_W + Vec3(0, 0, cfg_.tether), drone_v_W, kTargetPriority});
  if (know_.intruder.Fresh(t, kTargetObstacleFor))
    nbrs.push_back({"intruder", know_.intruder.position(), know_.intruder.velocity(), kTargetPriority});
  return nbrs;
}

// The safety layers on the task's velocity (only the lower-priority vehicle yields; equals share
// the manoeuvre), then the adaptive add-on, which flies while the vehicle carries the ball (its
// mass changed, the paper's case for it); elsewhere its high error gain would fight the grab's
// fine alignment.
VehicleCommand Agent::Command(double t, double dt, const VehicleState& s, const TaskOutput& o,
                              const std::vector<Neighbour>& nbrs) {
  VehicleCommand cmd;
  cmd.stamp = t;
  cmd.mode = o.mode;
  cmd.takeoff_altitude = o.takeoff_altitude;
  cmd.extend_arm = o.extend_arm;
  if (o.mode != FlightMode::kVelocity) {
    sac_.Reset(s.v_W);
    return cmd;
  }
  const MixedCommand m = mixer_.Mix(o.v_W, o.yaw_rate, s.p_W, s.v_W, priority_, nbrs);
  fenced_ += m.fenced;
  Vec3 v = m.v_W;
  double r = m.yaw_rate;
  if (cfg_.adaptive_control && s.airborne && !m.held && s.limit_switch) {
    const auto a = sac_.Update(v, r, s.v_W, s.w_B.z(), dt);
    v = a.v_W;
    r = a.yaw_rate;
  } else {
    sac_.Reset(s.v_W);
  }
  cmd.v_W = v;
  cmd.yaw_rate = r;
  if (m.held) cmd.mode = FlightMode::kHold;
  return cmd;
}

// The shared state (10 Hz) and the heartbeat to the master (2 Hz).
void Agent::Share(double t, const VehicleState& s, Outputs& out) {
  if (Due(t, kStateEvery, last_state_sent_)) {
    UavStateMsg st;
    st.uav = cfg_.uav;
    st.stamp = t;
    st.p_W = s.p_W;
    st.v_W = s.v_W;
    st.yaw = s.yaw;
    st.priority = priority_;
    st.airborne = s.airborne;
    out.outbox.emplace_back("", st);
  }
  if (Due(t, kHeartbeatEvery, last_heartbeat_)) out.outbox.emplace_back(kMaster, HeartbeatMsg{cfg_.uav, t});
  const bool seeing =
      know_.ball_ekf.initialised() && know_.last_ball_seen && t - *know_.last_ball_seen < kEstimateFresh;
  if (seeing && !grabbed_ && Due(t, kEstimateEvery, last_estimate_sent_)) out.outbox.emplace_back("", Estimate());
}

TargetEstimateMsg Agent::Estimate() const {
  TargetEstimateMsg e;
  e.sender = cfg_.uav;
  e.stamp = know_.ball_ekf_t;  // the time the estimate is at
  e.p_W = know_.ball_ekf.position();
  e.v_W = know_.ball_ekf.velocity();
  e.path_valid = know_.fit.good && know_.path;
  if (!e.path_valid) return e;
  const FigureEightParams& p = know_.path->params();
  e.shape = static_cast<int>(p.shape);
  e.center_W = p.center;
  e.length = p.length;
  e.width = p.width;
  e.yaw = p.orientation.yaw;
  e.pitch = p.orientation.pitch;
  e.roll = p.orientation.roll;
  return e;
}

// A teammate's estimate of the ball, and its fit of the ball's path.
void Agent::HearEstimate(const TargetEstimateMsg& e) {
  team_ball_ = e;
  if (!e.path_valid || e.shape < 0 || e.shape > static_cast<int>(PathShape::kRacetrack)) return;
  FigureEightParams p;
  p.shape = static_cast<PathShape>(e.shape);
  p.center = e.center_W;
  p.length = e.length;
  p.width = e.width;
  p.orientation = {e.yaw, e.pitch, e.roll};
  if (!FigureEightInvalidReason(p).empty()) return;
  // Resampled only when the fit changed (the teammate sends it five times a second).
  const auto same = [&p](const FigureEightParams& q) {
    return q.shape == p.shape && q.center == p.center && q.length == p.length && q.width == p.width &&
           q.orientation.yaw == p.orientation.yaw && q.orientation.pitch == p.orientation.pitch &&
           q.orientation.roll == p.orientation.roll;
  };
  if (!know_.team_path || !same(know_.team_path->params())) know_.team_path.emplace(p, kTeamPathSamples);
}

AgentSnapshot Agent::Snapshot() const {
  AgentSnapshot s;
  s.task = task();
  s.assignment_seq = master_.seq();
  s.popped = know_.popped;
  s.grabbed = grabbed_;
  s.balloons = know_.balloons;
  s.ball_track_W = know_.ball_track_W;
  return s;
}

}  // namespace interceptor
