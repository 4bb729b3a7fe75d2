#include "mission/tasks/hold.h"

#include <gtest/gtest.h>

#include "task_fixture.h"

namespace interceptor {
namespace {

using testing::TaskBench;

TEST(HoldTask, HoldsInTheAirWithTheArmOutAndNeverEnds) {
  TaskBench b(TaskKind::kHold);
  b.Activate(0);
  for (double t = 0; t < 100; t += 10) {
    const TaskOutput o = b.Update(t);
    EXPECT_EQ(o.mode, FlightMode::kHold);
    EXPECT_TRUE(o.extend_arm);
    EXPECT_FALSE(o.done || o.failed || o.event);
  }
}

TEST(HoldTask, IdleRestsWithTheArmIn) {
  TaskBench b(TaskKind::kIdle);
  EXPECT_EQ(b.task->kind(), TaskKind::kIdle);
  b.Activate(0);
  const TaskOutput o = b.Update(1);
  EXPECT_EQ(o.mode, FlightMode::kHold);
  EXPECT_FALSE(o.extend_arm);
}

}  // namespace
}  // namespace interceptor
