#include "mission/master_follower.h"

namespace interceptor {

const char* ToString(OrderVerdict v) {
  switch (v) {
    case OrderVerdict::kTaken: return "taken";
    case OrderVerdict::kStale: return "stale";
    case OrderVerdict::kSeqJump: return "seq_jump";
    case OrderVerdict::kOtherMaster: return "other_master";
    case OrderVerdict::kCount: break;
  }
  return "?";
}

bool MasterFollower::Follow(double epoch, double t) {
  if (!epoch_ || epoch == *epoch_) return epoch_ = epoch, true;
  if (epoch < *epoch_ || !Alive(t)) {  // an older master, or the followed one is gone
    epoch_ = epoch;
    return true;
  }
  return false;
}

bool MasterFollower::Hear(double epoch, double t) {
  if (!Follow(epoch, t)) {
    ++counts_[static_cast<int>(OrderVerdict::kOtherMaster)];
    return false;
  }
  heard_ = t;
  return true;
}

OrderVerdict MasterFollower::Judge(const TaskAssignmentMsg& a, double t) {
  OrderVerdict v = OrderVerdict::kTaken;
  if (!epoch_) epoch_ = a.epoch;  // before any heartbeat: a late joiner's history
  if (a.epoch != *epoch_)
    v = OrderVerdict::kOtherMaster;
  else if (a.seq <= seq_)
    v = OrderVerdict::kStale;
  else if (!SeqAdvances(seq_, a.seq))
    v = OrderVerdict::kSeqJump;
  ++counts_[static_cast<int>(v)];
  if (v == OrderVerdict::kTaken || v == OrderVerdict::kStale) heard_ = t;  // the followed master's word
  if (v == OrderVerdict::kTaken) seq_ = a.seq;
  return v;
}

int MasterFollower::refused() const { return count(OrderVerdict::kSeqJump) + count(OrderVerdict::kOtherMaster); }

}  // namespace interceptor
