// Whose orders an agent takes (mission/master_follower.h): the oldest live master, within a
// bounded advance of its numbering.
#include "mission/master_follower.h"

#include <gtest/gtest.h>

#include <climits>

namespace interceptor {
namespace {

TaskAssignmentMsg Order(double epoch, int seq) {
  TaskAssignmentMsg a;
  a.uav = "uav1";
  a.epoch = epoch;
  a.seq = seq;
  return a;
}

TEST(SeqAdvances, ByOneToTheBoundAndNoFurther) {
  EXPECT_TRUE(SeqAdvances(0, 1));
  EXPECT_TRUE(SeqAdvances(5, 5 + kMaxAssignmentSeqJump));
  EXPECT_FALSE(SeqAdvances(5, 6 + kMaxAssignmentSeqJump));
  EXPECT_FALSE(SeqAdvances(5, 5));
  EXPECT_FALSE(SeqAdvances(5, 4));
  EXPECT_FALSE(SeqAdvances(0, INT_MAX));
  EXPECT_FALSE(SeqAdvances(-1, INT_MAX));  // no overflow in the difference
}

TEST(MasterFollower, AFarJumpOfTheSequenceIsRefusedAndTheMastersNextOrderIsTaken) {
  MasterFollower f(2.0);
  EXPECT_EQ(f.Judge(Order(100, 1), 0.0), OrderVerdict::kTaken);
  EXPECT_EQ(f.Judge(Order(100, INT_MAX), 0.1), OrderVerdict::kSeqJump);  // the lock-out attack
  EXPECT_EQ(f.seq(), 1);
  EXPECT_EQ(f.Judge(Order(100, 2), 0.2), OrderVerdict::kTaken);
  EXPECT_EQ(f.Judge(Order(100, 2), 0.3), OrderVerdict::kStale);  // transient local's history again
  EXPECT_EQ(f.Judge(Order(100, 2 + kMaxAssignmentSeqJump), 0.4), OrderVerdict::kTaken);
  EXPECT_EQ(f.count(OrderVerdict::kSeqJump), 1);
  EXPECT_EQ(f.refused(), 1);
}

TEST(MasterFollower, ANewerMasterIsRefusedWhileTheFollowedOneLivesAndFollowedOnceItIsSilent) {
  MasterFollower f(2.0);
  EXPECT_TRUE(f.Hear(100, 0.0));
  EXPECT_EQ(f.Judge(Order(100, 1), 0.5), OrderVerdict::kTaken);
  // A second master of a later epoch: its heartbeats and orders are refused while the first lives.
  EXPECT_FALSE(f.Hear(200, 1.0));
  EXPECT_EQ(f.Judge(Order(200, 2), 1.0), OrderVerdict::kOtherMaster);
  EXPECT_TRUE(f.Hear(100, 1.5));
  EXPECT_EQ(f.epoch(), 100);
  // The first falls silent: after the timeout the newer one is followed (a restart, a standby).
  EXPECT_FALSE(f.Hear(200, 3.4));
  EXPECT_TRUE(f.Hear(200, 3.6));
  EXPECT_EQ(f.epoch(), 200);
  EXPECT_EQ(f.Judge(Order(200, 2), 3.7), OrderVerdict::kTaken);
  EXPECT_EQ(f.count(OrderVerdict::kOtherMaster), 3);
}

// The replayed attack: assignments of another epoch with the largest number, no heartbeats.
TEST(MasterFollower, AnAssignmentOfAnotherEpochNeverChangesTheMasterFollowed) {
  MasterFollower f(2.0);
  EXPECT_EQ(f.Judge(Order(100, 1), 0.0), OrderVerdict::kTaken);  // a late joiner's history
  EXPECT_EQ(f.epoch(), 100);
  for (double t = 0.1; t < 5; t += 0.1) EXPECT_EQ(f.Judge(Order(0, INT_MAX), t), OrderVerdict::kOtherMaster);
  EXPECT_EQ(f.epoch(), 100);
  EXPECT_FALSE(f.Alive(5.0));
  EXPECT_TRUE(f.Hear(100, 5.0));
  EXPECT_EQ(f.Judge(Order(100, 2), 5.1), OrderVerdict::kTaken);
}

TEST(MasterFollower, AnOlderMasterCommandsAtOnce) {
  MasterFollower f(2.0);
  EXPECT_TRUE(f.Hear(200, 0.0));
  EXPECT_TRUE(f.Hear(100, 0.1));  // it was there first: the newer one stands by (Master)
  EXPECT_EQ(f.epoch(), 100);
  EXPECT_FALSE(f.Hear(200, 0.2));
  EXPECT_TRUE(f.Alive(0.2));
  EXPECT_FALSE(f.Alive(2.2));
}

}  // namespace
}  // namespace interceptor
