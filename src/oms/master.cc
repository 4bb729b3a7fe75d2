#include "oms/master.h"

#include <algorithm>

namespace interceptor {

namespace {
constexpr double kHeartbeatEvery = 0.5;  // [s]
}

Master::Master(const Scenario& s, std::optional<double> epoch, double listen_s)
    : scenario_(s), epoch_(epoch), listen_s_(listen_s) {
  for (const UavConfig& u : s.uavs) members_[u.id].role = u.role;
}

bool Master::Alive(const std::string& uav, double t) const {
  auto it = members_.find(uav);
  return it != members_.end() && !it->second.failed && it->second.heard && t - *it->second.heard < kHeartbeatTimeout;
}

TaskKind Master::TaskOf(const std::string& uav) const {
  auto it = members_.find(uav);
  return it == members_.end() ? TaskKind::kIdle : it->second.task;
}

std::string Master::OtherGrabber(const std::string& uav) const {
  for (const auto& [id, m] : members_)
    if (id != uav && m.role == UavRole::kGrabber && !m.failed && !m.done) return id;
  return "";
}

void Master::Assign(const std::string& uav, TaskKind task, const std::string& reason, double t,
                    std::vector<std::pair<std::string, Message>>& out) {
  Member& m = members_[uav];
  if (m.failed || (operator_land_all_ && task != TaskKind::kLand)) return;
  m.task = task;
  TaskAssignmentMsg a;
  a.uav = uav;
  a.seq = ++m.seq;
  a.task = task;
  a.reason = reason;
  a.stamp = t;
  a.epoch = *epoch_;
  out.emplace_back(uav, a);
  log_.push_back({t, uav, task, reason});
}

void Master::OnEvent(const TaskStatusMsg& st, double t, std::vector<std::pair<std::string, Message>>& out) {
  Member& m = members_[st.uav];
  const std::string other = OtherGrabber(st.uav);
  switch (st.event) {
    case MissionEvent::kTaskStarted:
      m.task = st.task;  // the agent's own switch (it may act before the master does)
      return;
    case MissionEvent::kTakeoffDone:
      // Only if the agent has not moved on by itself already.
      if (m.task == TaskKind::kTakeoff || m.task == TaskKind::kIdle)
        Assign(st.uav, m.role == UavRole::kGrabber ? TaskKind::kExploreGrab : TaskKind::kExplorePop,
               "static allocation", t, out);
      return;
    case MissionEvent::kBallDetected:
      if (!ball_grabbed_ && !ball_gone_) OnBallDetected(st.uav, other, t, out);
      return;
    case MissionEvent::kPathEstimated:
      path_known_ = true;
      Assign(st.uav, TaskKind::kGrab, "path estimated", t, out);
      return;
    case MissionEvent::kBallLost:
    case MissionEvent::kGrabMissed:
      if (!ball_grabbed_) OnBallLost(st.uav, other, t, out);
      return;
    case MissionEvent::kBallOnGround:
      if (!ball_grabbed_) OnBallOnGround(t, out);
      return;
    case MissionEvent::kGrabbed: OnGrabbed(st.uav, other, t, out); return;
    case MissionEvent::kBalloonsDone:
      m.balloons_said_done = true;
      OnBalloonsSaidDone(t, out);
      return;
    case MissionEvent::kLanded:
      m.done = true;
      m.task = TaskKind::kIdle;
      return;
    case MissionEvent::kPassMissed:
    case MissionEvent::kPassGivenUp:
    case MissionEvent::kBalloonDetected:
    case MissionEvent::kPopped:
    case MissionEvent::kPopFailed:
    case MissionEvent::kPoppedByTeam:
    case MissionEvent::kPopYielded:
    case MissionEvent::kMasterLost:
    case MissionEvent::kMasterBack:
    case MissionEvent::kPathFitGood:
    case MissionEvent::kPathFit: return;  // the agent's own business (pops count through their points, in Step)
    case MissionEvent::kVehicleLinkLost:
      if (!m.link_lost_since) m.link_lost_since = st.stamp;
      return;
    case MissionEvent::kVehicleLinkBack: OnVehicleLinkBack(st.uav, t, out); return;
  }
}

void Master::OnBallDetected(const std::string& uav, const std::string& other, double t,
                            std::vector<std::pair<std::string, Message>>& out) {
  const auto busy_with_ball = [&](const std::string& id) {
    const TaskKind k = members_[id].task;
    return k == TaskKind::kTrack || k == TaskKind::kGrab;
  };
  if (!other.empty() && busy_with_ball(other)) {
    Assign(uav, TaskKind::kGrabStandby, "the other grabber has the ball", t, out);
    return;
  }
  Assign(uav, path_known_ ? TaskKind::kGrab : TaskKind::kTrack, "ball detected", t, out);
  if (!other.empty()) Assign(other, TaskKind::kGrabStandby, "the other grabber has the ball", t, out);
}

void Master::OnBallLost(const std::string& uav, const std::string& other, double t,
                        std::vector<std::pair<std::string, Message>>& out) {
  // Hand over: the other grabber resumes, this one stands by.
  if (!other.empty()) {
    Assign(other, TaskKind::kExploreGrab, "handover: " + uav + " lost the ball", t, out);
    Assign(uav, TaskKind::kGrabStandby, "ball lost, other grabber resumes", t, out);
  } else {
    Assign(uav, TaskKind::kExploreGrab, "ball lost", t, out);
  }
}

void Master::OnBallOnGround(double t, std::vector<std::pair<std::string, Message>>& out) {
  // Nothing left to catch: both grabbers are free for the balloons, or go home.
  ball_gone_ = true;
  for (auto& [id, mm] : members_)
    if (mm.role == UavRole::kGrabber && !mm.failed)
      Assign(id, balloons_done_ ? TaskKind::kLand : TaskKind::kExplorePop, "the ball is on the ground", t, out);
}

void Master::OnGrabbed(const std::string& uav, const std::string& other, double t,
                       std::vector<std::pair<std::string, Message>>& out) {
  ball_grabbed_ = true;
  Assign(uav, TaskKind::kLand, "ball grabbed", t, out);
  // Redundancy: the other grabber is free for the balloons.
  if (!other.empty() && !balloons_done_)
    Assign(other, TaskKind::kExplorePop, "redundant after the grab: balloons", t, out);
  else if (!other.empty())
    Assign(other, TaskKind::kLand, "ball grabbed", t, out);
}

void Master::OnBalloonsSaidDone(double t, std::vector<std::pair<std::string, Message>>& out) {
  // One vehicle has popped or given up all it found; the others' work may go on (one that
  // pops the last balloon, one that knows of more). Only when every balloon is popped, or
  // everyone on balloons has said so, are the balloons done for all.
  bool all_said = true;
  for (const auto& [id, mm] : members_)
    if (!mm.failed && !mm.done && (mm.task == TaskKind::kExplorePop || mm.task == TaskKind::kPop))
      all_said &= mm.balloons_said_done;
  if (all_said) BalloonsDone("balloons done", t, out);
}

void Master::BalloonsDone(const std::string& reason, double t, std::vector<std::pair<std::string, Message>>& out) {
  if (balloons_done_) return;
  balloons_done_ = true;
  for (auto& [id, mm] : members_)
    if (mm.task == TaskKind::kExplorePop || mm.task == TaskKind::kPop) Assign(id, TaskKind::kLand, reason, t, out);
}

void Master::LandEveryone(const std::string& reason, double t, std::vector<std::pair<std::string, Message>>& out) {
  landing_all_ = true;
  for (auto& [id, m] : members_)
    if (!m.done && m.task != TaskKind::kLand) Assign(id, TaskKind::kLand, reason, t, out);
}

std::vector<std::pair<std::string, Message>> Master::LandAll(double t, const std::string& reason) {
  std::vector<std::pair<std::string, Message>> out;
  LandEveryone(reason, t, out);
  operator_land_all_ = true;
  return out;
}

std::vector<std::pair<std::string, Message>> Master::Step(double t, const std::vector<Envelope>& inbox) {
  std::vector<std::pair<std::string, Message>> out;
  if (!started_at_) started_at_ = t;
  if (!epoch_) epoch_ = t;
  HearMasters(t, inbox);
  listening_ = t < *started_at_ + listen_s_;
  if (standing_by()) {
    ReadInbox(t, inbox);
    Heartbeat(t, out);
    return out;
  }
  // Two passes: first what every agent is doing now (its own switches may have come after the
  // event that caused them), then the events.
  ReadInbox(t, inbox);
  for (const Envelope& e : inbox)
    if (const auto* st = std::get_if<TaskStatusMsg>(&e.msg);
        st && members_.count(e.from) && st->event != MissionEvent::kTaskStarted && !History(*st))
      OnEvent(*st, t, out);
  if (popped_.count() >= static_cast<int>(scenario_.balloons.positions.size()))
    BalloonsDone("all balloons popped", t, out);
  WatchHeartbeats(t, out);
  WatchVehicleLinks(t, out);
  // Fail-safe: land everyone before the time runs out.
  if (!landing_all_ && t > scenario_.duration - kLandReserve) LandEveryone("fail-safe: mission time", t, out);
  Heartbeat(t, out);
  return out;
}

void Master::Heartbeat(double t, std::vector<std::pair<std::string, Message>>& out) {
  if (last_heartbeat_ && t - *last_heartbeat_ < kHeartbeatEvery) return;
  last_heartbeat_ = t;
  out.emplace_back("", HeartbeatMsg{"master", t, *epoch_});
}

// The other masters' heartbeats: an older one heard within kHeartbeatTimeout commands, and this
// one stands by; once it is silent, this one takes command (what it heard meanwhile is history).
void Master::HearMasters(double t, const std::vector<Envelope>& inbox) {
  for (const Envelope& e : inbox) {
    const auto* hb = std::get_if<HeartbeatMsg>(&e.msg);
    if (!hb || hb->sender != "master" || hb->epoch == *epoch_) continue;
    if (!masters_.count(hb->epoch))
      log_.push_back({t, "master", TaskKind::kIdle,
                      "second master heard (epoch " + std::to_string(hb->epoch) + ", this one's " +
                          std::to_string(*epoch_) + "): the older commands"});
    masters_[hb->epoch] = t;
  }
  bool older_alive = false;
  for (const auto& [epoch, heard] : masters_) older_alive |= epoch < *epoch_ && t - heard < kHeartbeatTimeout;
  if (older_alive == standing_by_) return;
  standing_by_ = older_alive;
  log_.push_back({t, "master", TaskKind::kIdle,
                  standing_by_ ? "standing by: an older master commands" : "took command: the older master is silent"});
}

// A status sent before this master started is history (a restarted master hears each agent's
// last one again): it rebuilds the view, what runs where and what is done, but is no event to
// react to.
// Standing by, every status is history: the view follows what the commanding master's fleet does.
bool Master::History(const TaskStatusMsg& st) const { return standing_by() || st.stamp < *started_at_ - kHistorySlack; }

// Who was heard, and what each is doing now; history rebuilds the view.
void Master::ReadInbox(double t, const std::vector<Envelope>& inbox) {
  for (const Envelope& e : inbox) {
    if (!members_.count(e.from)) continue;
    Member& m = members_[e.from];
    m.heard = t;
    if (m.failed) {
      m.failed = false;  // it is back
      log_.push_back({t, e.from, m.task, "rejoined"});
    }
    if (const auto* st = std::get_if<UavStateMsg>(&e.msg)) m.state = *st;
    const auto* st = std::get_if<TaskStatusMsg>(&e.msg);
    if (!st) continue;
    // An agent back from a partition says what it does now with its kMasterBack (it may have
    // changed task alone: Agent::Alone).
    if (st->event == MissionEvent::kTaskStarted || st->event == MissionEvent::kMasterBack || History(*st))
      m.task = st->task;
    // Assignments continue the agent's numbering (it takes only a higher one), within the jump
    // an agent takes: a status with a far-off number cannot put this master beyond its agent.
    if (SeqAdvances(m.seq, st->assignment_seq)) m.seq = st->assignment_seq;
    if (st->event == MissionEvent::kPopped && st->point_W) popped_.Add(*st->point_W);
    if (!History(*st)) continue;
    // What the events would have told a master that was there.
    ball_grabbed_ |= st->grabbed;
    path_known_ |= st->path_known;
    balloons_done_ |= st->balloons_done;
    ball_gone_ |= st->ball_gone;
    if (st->event == MissionEvent::kLanded) m.done = true, m.task = TaskKind::kIdle;
    if (!standing_by_)
      log_.push_back(
          {t, e.from, m.task, "view rebuilt from its last status (" + std::string(ToString(st->event)) + ")"});
  }
}

// Monitoring: a vehicle once heard and silent for kHeartbeatTimeout has failed; its work goes to
// another.
void Master::WatchHeartbeats(double t, std::vector<std::pair<std::string, Message>>& out) {
  for (auto& [id, m] : members_) {
    if (m.failed || m.done || !m.heard || t - *m.heard < kHeartbeatTimeout) continue;
    m.failed = true;
    log_.push_back({t, id, TaskKind::kIdle, "heartbeat lost: failed while on " + std::string(ToString(m.task))});
    Reallocate(id, m.task, "reallocated from failed " + id, t, out);
  }
}

// A vehicle holding without its autopilot link (Agent::WatchVehicleLink) for kVehicleLinkGrace:
// its work goes to another, as a failed one's would (Master.AVehicleLinkLostGivesItsWorkToAnother).
void Master::WatchVehicleLinks(double t, std::vector<std::pair<std::string, Message>>& out) {
  for (auto& [id, m] : members_) {
    if (!m.link_lost_since || m.link_reallocated || m.failed || m.done || t - *m.link_lost_since < kVehicleLinkGrace)
      continue;
    // Standing by, taking off or landing, it holds no work another could take.
    if (m.task != TaskKind::kTrack && m.task != TaskKind::kGrab && m.task != TaskKind::kExploreGrab &&
        m.task != TaskKind::kExplorePop && m.task != TaskKind::kPop)
      continue;
    m.link_reallocated = true;
    log_.push_back({t, id, m.task, "vehicle link lost: its work goes to another"});
    Reallocate(id, m.task, "reallocated from " + id + " (vehicle link lost)", t, out);
  }
}

// The link is back: a vehicle whose work went to another takes what does not clash with it (the
// grabber stands by, or goes on to the balloons once the ball is taken; a popper pops beside
// whoever took its balloons, sharing their tally).
void Master::OnVehicleLinkBack(const std::string& uav, double t, std::vector<std::pair<std::string, Message>>& out) {
  Member& m = members_[uav];
  m.link_lost_since.reset();
  if (!m.link_reallocated) return;
  m.link_reallocated = false;
  if (m.failed || m.done || landing_all_) return;
  const bool grab_side = m.task == TaskKind::kTrack || m.task == TaskKind::kGrab || m.task == TaskKind::kExploreGrab;
  const bool pop_side = m.task == TaskKind::kExplorePop || m.task == TaskKind::kPop;
  if (!grab_side && !pop_side) return;
  TaskKind next = balloons_done_ ? TaskKind::kLand : TaskKind::kExplorePop;
  if (grab_side && !ball_grabbed_ && !ball_gone_) next = TaskKind::kGrabStandby;
  Assign(uav, next, "vehicle link back: its work went to another", t, out);
}

// A failed grabber's search or grab goes to the other grabber; a failed popper's balloons to
// the first vehicle free for them (done with the ball, or standing by).
void Master::Reallocate(const std::string& failed, TaskKind lost, const std::string& reason, double t,
                        std::vector<std::pair<std::string, Message>>& out) {
  const std::string other = OtherGrabber(failed);
  if ((lost == TaskKind::kTrack || lost == TaskKind::kGrab || lost == TaskKind::kExploreGrab ||
       lost == TaskKind::kGrabStandby) &&
      !ball_grabbed_ && !other.empty() && !members_[other].link_reallocated)
    Assign(other, path_known_ ? TaskKind::kGrab : TaskKind::kExploreGrab, reason, t, out);
  if ((lost != TaskKind::kExplorePop && lost != TaskKind::kPop) || balloons_done_) return;
  for (auto& [oid, om] : members_)
    if (!om.failed && !om.done && !om.link_reallocated && oid != failed &&
        (ball_grabbed_ || om.task == TaskKind::kGrabStandby)) {
      Assign(oid, TaskKind::kExplorePop, reason, t, out);
      break;
    }
}

}  // namespace interceptor
