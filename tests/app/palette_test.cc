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

// The marks on the plots and the replay's timeline stand out from the vehicles' colours they are
// drawn over, and from each other.
TEST(Palette, EventMarksAreApartFromTheVehicles) {
  const EventMark marks[] = {EventMark::kCapture, EventMark::kPop, EventMark::kFault, EventMark::kSafety};
  for (EventMark m : marks) {
    for (std::size_t v = 0; v < 7; ++v) EXPECT_GT(Distance(MarkColor(m), VehicleColor(v)), 0.15);
    for (EventMark n : marks)
      if (n != m) {
        EXPECT_GT(Distance(MarkColor(m), MarkColor(n)), 0.15);
      }
  }
}

TEST(Palette, EventsAreMarkedByKind) {
  EXPECT_EQ(EventMarkOf("ball_in_basket"), EventMark::kCapture);
  EXPECT_EQ(EventMarkOf("balloon_burst"), EventMark::kPop);
  EXPECT_EQ(EventMarkOf("fault"), EventMark::kFault);
  for (const char* k : {"uav_collision", "crash", "geofence_breach", "net_contact", "ball_dropped"})
    EXPECT_EQ(EventMarkOf(k), EventMark::kSafety) << k;
  EXPECT_EQ(EventMarkOf("path_fit"), EventMark::kNone);
  EXPECT_EQ(Hex({1, 0.5, 0}), "#ff8000");
  EXPECT_EQ(EventText({{"t", 1.5}, {"kind", "balloon_burst"}, {"uav", "uav3"}, {"balloon", 2}}),
            "balloon_burst balloon=2");
}

}  // namespace
}  // namespace interceptor
