#include "mission/agent.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace interceptor {

namespace {
constexpr double kStateEvery = 0.1;      // [s] 10 Hz state to the others
constexpr double kHeartbeatEvery = 0.5;  // [s]
constexpr double kNeighbourStale = 1.0;  // [s]
constexpr double kTargetObstacleFor = 2.0;  // [s] after the ball was last seen
constexpr int kTargetPriority = 100;        // the target never yields
constexpr double kDroneAfterGrabFor = 40.0; // [s] the drone, predicted along its path, stays an obstacle
constexpr double kBasketConfirm = 1.0;      // [s] switches on this long outside the grab: the ball is aboard
const char* kMaster = "master";
}  // namespace

Agent::Agent(const MissionConfig& cfg, Geofence fence)
    : cfg_(cfg),
      mixer_(std::move(fence), CollisionAvoidance(), MixerLimits{cfg.max_speed, 3.0, 2.0, 1.5}),
      task_(MakeTask(TaskKind::kIdle)) {}

TaskKind Agent::NextOnEvent(TaskKind k, const std::string& e) const {
  // The role's own plan, used whenever the master does not say otherwise.
  if (e == "takeoff_done") return cfg_.role == UavRole::kGrabber ? TaskKind::kExploreGrab : TaskKind::kExplorePop;
  if (e == "ball_detected") return know_.fit.good || cfg_.strategy == GrabStrategy::kPursuit ? TaskKind::kGrab : TaskKind::kTrack;
  if (e == "path_estimated") return TaskKind::kGrab;
  if (e == "ball_lost" || e == "grab_missed") return TaskKind::kExploreGrab;
  if (e == "grabbed") return TaskKind::kLand;
  if (e == "ball_on_ground") return TaskKind::kLand;
  if (e == "balloon_detected") return TaskKind::kPop;
  if (e == "popped" || e == "pop_failed" || e == "popped_by_team") return TaskKind::kExplorePop;
  if (e == "balloons_done") return TaskKind::kLand;
  if (e == "landed") return TaskKind::kIdle;
  return k;
}

void Agent::Switch(TaskKind to, const std::string& reason, double t, const VehicleState& s, Outputs& out) {
  const TaskKind from = task();
  if (from == to) return;
  task_->Deactivate();
  task_ = MakeTask(to);
  Percepts none;
  const TaskContext ctx{t, 0.0, s, none, cfg_, know_, task_point_W_};
  task_->Activate(ctx);
  out.switches.push_back({t, cfg_.uav, from, to, reason});
  Report("task_started", t, out, reason);
}

void Agent::HearPeer(const TaskStatusMsg& st) {
  if (st.grabbed) team_.grabbed_by = st.uav;
  team_.ball_gone |= st.ball_gone;
  if (st.event == "popped" && st.point_W.allFinite()) {
    team_.popped.Add(st.point_W);
    MarkPoppedByTeam(know_, st.point_W);
  }
  if (st.event == "ball_lost" || st.event == "grab_missed") team_.lost_ball_by = st.uav;
  if (st.event == "ball_detected" || st.task == TaskKind::kTrack || st.task == TaskKind::kGrab) team_.lost_ball_by.clear();
}

void Agent::ActWithoutMaster(double t, const VehicleState& s, Outputs& out) {
  // What the master would have said, from what the other agents report (the paper's lesson 3:
  // a vehicle cut off from the master finishes the team's work, not only its own task).
  const TaskKind k = task();
  BalloonTally popped = team_.popped;
  for (const BalloonRecord& b : know_.balloons)
    if (b.popped) popped.Add(b.p_W);
  const bool balloons_done = popped.count() >= cfg_.balloon_count;
  if (cfg_.role == UavRole::kGrabber && !grabbed_ && (!team_.grabbed_by.empty() || team_.ball_gone) &&
      (k == TaskKind::kGrabStandby || k == TaskKind::kExploreGrab || k == TaskKind::kTrack || k == TaskKind::kGrab)) {
    const std::string why = team_.ball_gone ? "the ball is on the ground" : team_.grabbed_by + " grabbed the ball";
    Switch(balloons_done ? TaskKind::kLand : TaskKind::kExplorePop, "no master: " + why, t, s, out);
  } else if (balloons_done && k == TaskKind::kExplorePop) {
    Switch(TaskKind::kLand, "no master: all balloons popped", t, s, out);
  } else if (k == TaskKind::kGrabStandby && !team_.lost_ball_by.empty()) {
    Switch(TaskKind::kExploreGrab, "no master: handover, " + team_.lost_ball_by + " lost the ball", t, s, out);
    team_.lost_ball_by.clear();
  }
}

void Agent::Report(const std::string& event, double t, Outputs& out, const std::string& detail, const Vec3& point_W) {
  if (event == "balloons_done") balloons_done_ = true;
  if (event == "ball_on_ground") ball_gone_ = true;
  TaskStatusMsg st;
  st.uav = cfg_.uav;
  st.task = task();
  st.assignment_seq = assignment_seq_;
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
  // The bus: the master's heartbeat and assignments, the others' states, shared estimates.
  for (const Envelope& e : inbox) {
    if (const auto* hb = std::get_if<HeartbeatMsg>(&e.msg); hb && hb->sender == kMaster) master_heard_ = t;
    if (const auto* st = std::get_if<UavStateMsg>(&e.msg); st && st->uav != cfg_.uav) neighbours_[st->uav] = *st;
    if (const auto* st = std::get_if<TaskStatusMsg>(&e.msg); st && st->uav != cfg_.uav) HearPeer(*st);
    if (const auto* a = std::get_if<TaskAssignmentMsg>(&e.msg); a && a->uav == cfg_.uav && a->seq > assignment_seq_) {
      master_heard_ = t;
      assignment_seq_ = a->seq;
      const bool down = task() == TaskKind::kIdle && !s.airborne && started_ && t > 1.0;
      if (!down && !(grabbed_ && a->task != TaskKind::kLand && a->task != TaskKind::kExplorePop)) {
        task_point_W_ = a->point_W;
        Switch(a->task, "master: " + a->reason, t, s, out);
      }
    }
  }
  // The master's loss and return, told to the master (and whoever records the mission).
  if (const bool alive = MasterAlive(t); alive != master_alive_) {
    master_alive_ = alive;
    if (alive ? master_lost_ : master_heard_ > -1e8) {  // not the first hearing at the start
      master_lost_ |= !alive;
      out.events.push_back(alive ? "master_back" : "master_lost");
      Report(out.events.back(), t, out);
    }
  }
  if (!MasterAlive(t) && started_) ActWithoutMaster(t, s, out);
  // Perception into knowledge.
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
  if (cfg_.role == UavRole::kGrabber && MaybeFitPath(know_, t)) out.events.push_back("path_fit_good");
  if (know_.last_fit == t) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "path_fit %s rms %.2f coverage %.2f points %d", ToString(know_.fit.params.shape),
                  know_.fit.rms, know_.fit.coverage, know_.fit.points);
    out.events.push_back(buf);
  }

  // End of the mission's time: everyone lands.
  if (t > cfg_.duration - cfg_.land_reserve && task() != TaskKind::kLand && task() != TaskKind::kIdle)
    Switch(TaskKind::kLand, "mission time", t, s, out);

  // The ball in the basket outside the grab: the grab ended (its ball out of view too long)
  // while the ball still rattled on the switches, or a ball fell in. It is a grab all the same.
  const double basket_since = basket_.Update(t, s.limit_switch);
  if (cfg_.role == UavRole::kGrabber && !grabbed_ && task() != TaskKind::kGrab && s.airborne && s.limit_switch &&
      basket_since >= 0 && t - basket_since > kBasketConfirm) {
    grabbed_ = true;
    grabbed_at_ = t;
    out.events.push_back("grabbed");
    Report("grabbed", t, out, "the ball in the basket");
    Switch(TaskKind::kLand, "the ball in the basket", t, s, out);
  }

  const TaskContext ctx{t, dt, s, p, cfg_, know_, task_point_W_, basket_since};
  TaskOutput o = task_->Update(ctx);
  priority_ = o.priority;
  if (!o.event.empty()) {
    out.events.push_back(o.event);
    if (o.event == "grabbed") grabbed_ = true, grabbed_at_ = t;
    Report(o.event, t, out, "", o.event_point_W);
    if (o.done || o.failed) {
      const TaskKind next = NextOnEvent(task(), o.event);
      Switch(next, o.event, t, s, out);
    }
  }

  // Safety layers on the mission's velocity, then the adaptive add-on.
  std::vector<Neighbour> nbrs;
  for (const auto& [id, st] : neighbours_)
    if (t - st.stamp < kNeighbourStale && st.airborne) nbrs.push_back({id, st.p_W, st.v_W, st.priority});
  // Every task that is not after the ball keeps clear of the target, where this vehicle saw it
  // lately: the ball on its tether, as one obstacle at the tether's middle (a grabber on its way
  // to a standby point flew through the ball and knocked it off its link; not once the ball is in
  // this vehicle's own basket, which would repel it from itself), and the drone itself as the
  // cameras see it (it flies on after its ball is gone: a vehicle standing by on its path was hit
  // at every lap).
  // After this vehicle's grab the drone flies on close by, unseen behind it (it overtook a vehicle
  // on its way to land and hit it): where its path and speed say, the tether above the ball's.
  if (task() != TaskKind::kTrack && task() != TaskKind::kGrab) {
    // (Not a ball lying on the ground: in the zone it pushed a landing vehicle into another.)
    // (Nor a ball in a teammate's basket: a vehicle hovered above its landing spot to the end.)
    if (!grabbed_ && team_.grabbed_by.empty() && !s.limit_switch && know_.ball_ekf.initialised() &&
        t - know_.last_ball_seen < kTargetObstacleFor && know_.ball_low_since < 0)
      nbrs.push_back({"target", know_.ball_ekf.position() + Vec3(0, 0, cfg_.tether / 2), know_.ball_ekf.velocity(),
                      kTargetPriority});
    Vec3 drone_W, drone_v_W;
    if (grabbed_ && grabbed_at_ >= 0 && t - grabbed_at_ < kDroneAfterGrabFor && PredictBall(know_, t, drone_W, drone_v_W))
      nbrs.push_back({"target", drone_W + Vec3(0, 0, cfg_.tether), drone_v_W, kTargetPriority});
    if (know_.intruder.Fresh(t, kTargetObstacleFor))
      nbrs.push_back({"intruder", know_.intruder.position(), know_.intruder.velocity(), kTargetPriority});
  }
  VehicleCommand cmd;
  cmd.stamp = t;
  cmd.mode = o.mode;
  cmd.takeoff_altitude = o.takeoff_altitude;
  cmd.extend_arm = o.extend_arm;
  if (o.mode == FlightMode::kVelocity) {
    // Only the lower-priority vehicle yields; equals share the manoeuvre.
    const MixedCommand m = mixer_.Mix(o.v_W, o.yaw_rate, s.p_W, s.v_W, priority_, nbrs);
    fenced_ += m.fenced;
    Vec3 v = m.v_W;
    double r = m.yaw_rate;
    // The adaptive add-on flies while the vehicle carries the ball (its mass changed, the paper's
    // case for it); elsewhere its high error gain would fight the grab's fine alignment.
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
  } else {
    sac_.Reset(s.v_W);
  }
  out.cmd = cmd;

  // Shared state and heartbeat.
  if (t - last_state_sent_ >= kStateEvery) {
    last_state_sent_ = t;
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
  if (t - last_heartbeat_ >= kHeartbeatEvery) {
    last_heartbeat_ = t;
    out.outbox.emplace_back(kMaster, HeartbeatMsg{cfg_.uav, t});
  }
  return out;
}

AgentSnapshot Agent::Snapshot() const {
  AgentSnapshot s;
  s.task = task();
  s.assignment_seq = assignment_seq_;
  s.popped = know_.popped;
  s.grabbed = grabbed_;
  s.balloons = know_.balloons;
  s.ball_track_W = know_.ball_track_W;
  return s;
}

void Agent::Restore(const AgentSnapshot& snap, double t) {
  assignment_seq_ = snap.assignment_seq;
  know_.popped = snap.popped;
  know_.balloons = snap.balloons;
  know_.ball_track_W = snap.ball_track_W;
  grabbed_ = snap.grabbed;
  started_ = true;
  task_ = MakeTask(snap.task);
  master_heard_ = t;
  master_alive_ = true;
}

}  // namespace interceptor
