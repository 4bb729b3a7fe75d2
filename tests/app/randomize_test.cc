#include "app/randomize.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/scenario.h"
#include "core/units.h"

namespace interceptor {
namespace {

#ifndef INTERCEPTOR_SOURCE_DIR
#error "INTERCEPTOR_SOURCE_DIR must name the source tree"
#endif

TEST(Randomize, TheDefaultDistributionDrawsWhatCampaignsHaveAlwaysFlown) {
  // Seed 30000 of the default scenario: the draw every campaign of seeds 30000-30199 has flown
  // (its values as `interceptor config show --seed 30000` prints them). The order of the draws
  // is part of it: a point's z, y and x; yaw, pitch and roll; each start's y, then x.
  const Scenario s = RandomizeScenario(LoadDefaultScenario(), 30000);
  EXPECT_EQ(s.seed, 30000u);
  EXPECT_EQ(s.target.path.shape, PathShape::kLemniscate);
  EXPECT_NEAR(s.target.path.length, 57.14858107, 1e-7);
  EXPECT_NEAR(s.target.path.width, 21.93634752, 1e-7);
  EXPECT_NEAR(s.target.path.center.x(), 5.203843552, 1e-8);
  EXPECT_NEAR(s.target.path.center.y(), 3.045861911, 1e-8);
  EXPECT_NEAR(s.target.path.center.z(), 9.470303208, 1e-8);
  EXPECT_NEAR(RadToDeg(s.target.path.orientation.yaw), 21.97605755, 1e-7);
  EXPECT_NEAR(RadToDeg(s.target.path.orientation.roll), -6.125179609, 1e-7);
  ASSERT_EQ(s.target.speed_schedule.size(), 2u);
  EXPECT_DOUBLE_EQ(s.target.speed_schedule[0].speed, 3.6);
  EXPECT_DOUBLE_EQ(s.target.speed_schedule[1].speed, 6.3);
}

TEST(Randomize, ACampaignAroundAUsersRacetrackKeepsItsPathAndSpeed) {
  const Scenario base =
      LoadScenarioFromFile(std::string(INTERCEPTOR_SOURCE_DIR) + "/config/scenarios/racetrack_8mps.yaml");
  for (std::uint64_t seed = 100; seed < 120; ++seed) {
    const Scenario s = RandomizeScenario(base, seed);
    EXPECT_EQ(s.target.path.shape, PathShape::kRacetrack);
    EXPECT_EQ(s.target.path.length, base.target.path.length);
    EXPECT_EQ(s.target.path.center, base.target.path.center);
    ASSERT_EQ(s.target.speed_schedule.size(), 1u);
    EXPECT_EQ(s.target.speed_schedule[0].speed, 8);
    EXPECT_NE(s.wind.mean, base.wind.mean);  // what is not kept is drawn
  }
}

TEST(Randomize, RangesAndChoicesAreHonoured) {
  Scenario base = LoadDefaultScenario();
  base.randomize.shapes = std::vector<PathShape>{PathShape::kRacetrack};
  base.randomize.length = RandomRange{50, 52};
  base.randomize.width = RandomRange{16, 17};
  base.randomize.speed_schedule = SpeedScheduleDraw{{2, 2.2}, {7.5, 7.6}, 300};
  base.randomize.wind.reset();
  base.randomize.start_jitter.reset();
  for (std::uint64_t seed = 1; seed < 30; ++seed) {
    const Scenario s = RandomizeScenario(base, seed);
    EXPECT_EQ(s.target.path.shape, PathShape::kRacetrack);
    EXPECT_GE(s.target.path.width, 16);
    EXPECT_LE(s.target.path.width, 17);
    EXPECT_GE(s.target.path.length, std::max(50.0, 2.1 * s.target.path.width));
    EXPECT_LE(s.target.path.length, 52);
    EXPECT_DOUBLE_EQ(s.target.speed_schedule[0].until, 300);
    EXPECT_GE(s.target.speed_schedule[0].speed, 2.0);
    EXPECT_LE(s.target.speed_schedule[0].speed, 2.2);
    EXPECT_GE(s.target.speed_schedule[1].speed, 7.5);
    EXPECT_EQ(s.wind.mean, base.wind.mean);
    for (size_t i = 0; i < s.uavs.size(); ++i) EXPECT_EQ(s.uavs[i].start, base.uavs[i].start);
  }
}

}  // namespace
}  // namespace interceptor
