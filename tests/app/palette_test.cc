#include "app/palette.h"

#include <gtest/gtest.h>

#include <cmath>

namespace interceptor {
namespace {

double Distance(const Rgb& a, const Rgb& b) { return std::hypot(a.r - b.r, a.g - b.g, a.b - b.b); }

// Every task can be told from every other by its colour, and the first vehicles from each other.
TEST(Palette, TasksAndVehiclesHaveDistinctColours) {
  for (int i = 0; i <= static_cast<int>(kLastTaskKind); ++i)
    for (int j = i + 1; j <= static_cast<int>(kLastTaskKind); ++j)
      EXPECT_GT(Distance(TaskColor(static_cast<TaskKind>(i)), TaskColor(static_cast<TaskKind>(j))), 0.15)
          << ToString(static_cast<TaskKind>(i)) << " and " << ToString(static_cast<TaskKind>(j));
  for (std::size_t i = 0; i < 7; ++i)
    for (std::size_t j = i + 1; j < 7; ++j) EXPECT_GT(Distance(VehicleColor(i), VehicleColor(j)), 0.15);
}

}  // namespace
}  // namespace interceptor
