#include "app/people_text.h"

#include <gtest/gtest.h>

#include <cmath>

namespace interceptor {
namespace {

TEST(PeopleText, NumbersAreRoundedToWhatTheyMean) {
  EXPECT_EQ(Fixed(0.6666666666666666, 2), "0.67");
  EXPECT_EQ(Fixed(std::nan(""), 1), "n/a");
  EXPECT_EQ(Fixed(INFINITY, 1), "n/a");
  EXPECT_EQ(Percent(2.0 / 3.0), "66.7 %");
  EXPECT_EQ(Percent(nullptr), "n/a");
  EXPECT_EQ(Percent(std::nan("")), "n/a");
  EXPECT_EQ(Percent(1), "100.0 %");
  EXPECT_EQ(Factor(0.6512), "0.65x");
  EXPECT_EQ(Factor(59.54), "59.5x");
  EXPECT_EQ(Factor(std::nan("")), "n/a");
}

}  // namespace
}  // namespace interceptor
