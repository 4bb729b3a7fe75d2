// Whose orders an agent takes: one master at a time, named by its epoch.
//
// The rule: the oldest live master commands. By their heartbeats: an agent follows the first
// master it hears; a master of an older epoch takes over at once (it was there first: the newer
// one stands by, Master::standing_by), one of a newer epoch only once the followed one has been
// silent for Agent::kMasterTimeout (a restarted master, or a standby taking over from a dead
// one). An assignment never changes whom the agent follows: one of another epoch is refused and
// counted (before any heartbeat, a late joiner's history names the epoch). Within the followed
// master's word, an assignment is taken only when its number advances by at most
// kMaxAssignmentSeqJump (SeqAdvances).
//
// Without DDS Security a forged master that keeps its heartbeats up is a master (nothing tells it
// from one; with it, only the master's identity may write them). What no assignment can do is
// lock the followed master out: a far jump of the number, or another epoch, is refused, and a
// master heard no more is replaced. Guarded by master_follower_test.cc.
#pragma once

#include <array>
#include <optional>

#include "msgs/messages.h"

namespace interceptor {

enum class OrderVerdict : int {
  kTaken,        // the followed master's, next in its numbering
  kStale,        // an old one again (transient local hands a late joiner the history)
  kSeqJump,      // its number jumps beyond kMaxAssignmentSeqJump
  kOtherMaster,  // from a master other than the followed one, while that one lives
  kCount
};
const char* ToString(OrderVerdict v);

class MasterFollower {
 public:
  explicit MasterFollower(double timeout_s) : timeout_s_(timeout_s) {}

  // A master's heartbeat of `epoch` at t: true if it is (now) the followed master's.
  bool Hear(double epoch, double t);
  // An assignment for this agent, at t: kTaken moves the numbering on to a.seq.
  OrderVerdict Judge(const TaskAssignmentMsg& a, double t);

  bool Alive(double t) const { return heard_ && t - *heard_ < timeout_s_; }
  const std::optional<double>& heard() const { return heard_; }  // [s] the followed master's last word
  std::optional<double> epoch() const { return epoch_; }
  int seq() const { return seq_; }
  // Refused heartbeats and assignments, by verdict (kTaken's slot counts assignments taken).
  int count(OrderVerdict v) const { return counts_[static_cast<int>(v)]; }
  int refused() const;

 private:
  bool Follow(double epoch, double t);  // the rule above; true: `epoch` is followed from now

  double timeout_s_;
  std::optional<double> epoch_, heard_;
  int seq_ = 0;
  std::array<int, static_cast<int>(OrderVerdict::kCount)> counts_{};
};

}  // namespace interceptor
