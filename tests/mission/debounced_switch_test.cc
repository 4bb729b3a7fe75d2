#include "mission/debounced_switch.h"

#include <gtest/gtest.h>

namespace interceptor {
namespace {

TEST(DebouncedSwitch, BridgesShortDropoutsOnly) {
  DebouncedSwitch sw(0.3);
  EXPECT_FALSE(sw.Update(0.0, false));
  EXPECT_DOUBLE_EQ(*sw.Update(1.0, true), 1.0);
  EXPECT_DOUBLE_EQ(*sw.Update(1.1, false), 1.0);  // the ball lifts off for a moment
  EXPECT_DOUBLE_EQ(*sw.Update(1.25, false), 1.0);
  EXPECT_DOUBLE_EQ(*sw.Update(1.3, true), 1.0);
  EXPECT_DOUBLE_EQ(*sw.Update(1.5, false), 1.0);
  EXPECT_FALSE(sw.Update(1.65, false));  // off for longer than the dropout: off
  EXPECT_DOUBLE_EQ(*sw.Update(2.0, true), 2.0);
}

}  // namespace
}  // namespace interceptor
