#include "core/stats.h"

#include <gtest/gtest.h>

#include <cmath>

namespace interceptor {
namespace {

TEST(Stats, PercentileInterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(Percentile({3, 1, 2}, 0.5), 2);
  EXPECT_DOUBLE_EQ(Percentile({1, 2}, 0.9), 1.9);
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
}

// Wilson's interval against values worked by hand (z = 1.96): it stays inside [0, 1] at the
// ends, where the normal approximation would not, and narrows as the trials grow.
TEST(Stats, WilsonIntervalOfAProportion) {
  const Interval a = WilsonInterval(199, 200);
  EXPECT_NEAR(a.lo, 0.9723, 1e-4);
  EXPECT_NEAR(a.hi, 0.9991, 1e-4);
  const Interval all = WilsonInterval(60, 60);
  EXPECT_NEAR(all.lo, 0.9398, 1e-4);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  const Interval none = WilsonInterval(0, 10);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.2775, 1e-4);
  const Interval empty = WilsonInterval(0, 0);
  EXPECT_DOUBLE_EQ(empty.lo, 0.0);
  EXPECT_DOUBLE_EQ(empty.hi, 1.0);
  EXPECT_LT(WilsonInterval(500, 1000).hi - WilsonInterval(500, 1000).lo,
            WilsonInterval(5, 10).hi - WilsonInterval(5, 10).lo);
}

}  // namespace
}  // namespace interceptor
