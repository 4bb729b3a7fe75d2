#include <gtest/gtest.h>

#include "core/clock.h"
#include "core/rng.h"

namespace interceptor {
namespace {

TEST(SimClock, AdvancesWithoutDrift) {
  SimClock c;
  for (int i = 0; i < 500 * 900; ++i) c.Advance(0.002);
  EXPECT_EQ(c.now_us(), 900'000'000);
  EXPECT_DOUBLE_EQ(c.now(), 900.0);
}

TEST(SimClock, DueFiresAtTheConfiguredRate) {
  SimClock c;
  std::int64_t last = -1;
  int fired = 0;
  for (int i = 0; i < 1000; ++i) {  // 10 s at 100 Hz, 30 Hz camera
    if (c.Due(1.0 / 30, last)) ++fired;
    c.Advance(0.01);
  }
  EXPECT_NEAR(fired, 300, 1);
}

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.Uniform(0, 1);
    EXPECT_EQ(x, b.Uniform(0, 1));
    EXPECT_NE(x, c.Uniform(0, 1));
  }
}

TEST(Rng, ForksAreIndependentOfEachOther) {
  const Rng root(5);
  Rng x = root.Fork("camera"), y = root.Fork("wind"), x2 = root.Fork("camera");
  EXPECT_EQ(x.Uniform(0, 1), x2.Uniform(0, 1));
  EXPECT_NE(x.Uniform(0, 1), y.Uniform(0, 1));
}

}  // namespace
}  // namespace interceptor
