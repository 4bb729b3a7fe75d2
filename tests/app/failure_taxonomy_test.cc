#include "app/failure_taxonomy.h"

#include <gtest/gtest.h>

namespace interceptor {
namespace {

MissionFacts Complete() {
  MissionFacts f;
  f.ball_found = f.path_fitted = f.captured = true;
  f.balloons_popped = f.balloons_total = 5;
  return f;
}

TEST(FailureTaxonomy, ACompleteMissionHasNone) { EXPECT_TRUE(Failures(Complete()).empty()); }

// The ball's chain names one first cause: a knock-off is not also "not caught", nor a ball
// never fitted when it was never found.
TEST(FailureTaxonomy, TheBallsChainNamesOneCause) {
  MissionFacts f = Complete();
  f.captured = false;
  f.knocked_off = true;
  EXPECT_EQ(Failures(f), std::vector<Failure>{Failure::kBallKnockedOff});
  f.knocked_off = false;
  f.dropped_after_grab = true;
  EXPECT_EQ(Failures(f), std::vector<Failure>{Failure::kBallDroppedAfterGrab});
  f.dropped_after_grab = false;
  f.ball_found = f.path_fitted = false;
  EXPECT_EQ(Failures(f), std::vector<Failure>{Failure::kBallNeverFound});
  f.ball_found = true;
  EXPECT_EQ(Failures(f), std::vector<Failure>{Failure::kBallNeverFitted});
  f.needs_fit = false;  // the paper's pursuit grabs without a fit
  EXPECT_EQ(Failures(f), std::vector<Failure>{Failure::kBallNotCaught});
}

TEST(FailureTaxonomy, BalloonsLandingsAndSafetyCountBesideTheBall) {
  MissionFacts f = Complete();
  f.captured = false;
  f.balloons_popped = 4;
  f.landed_outside = 1;
  f.not_landed = 1;
  f.safety_events = 2;
  EXPECT_EQ(Failures(f), (std::vector<Failure>{Failure::kBallNotCaught, Failure::kBalloonsShort,
                                               Failure::kLandedOutside, Failure::kNotLanded, Failure::kSafety}));
}

TEST(FailureTaxonomy, EveryFailureHasAName) {
  for (int i = 0; i <= static_cast<int>(kLastFailure); ++i) EXPECT_STRNE(ToString(static_cast<Failure>(i)), "?") << i;
}

TEST(FailureTaxonomy, WhyABalloonStands) {
  const Vec3 p(10, 5, 2.5);
  EXPECT_EQ(WhyStanding(p, std::nullopt), BalloonMiss::kUnknown);
  std::vector<BalloonBelief> beliefs;
  EXPECT_EQ(WhyStanding(p, beliefs), BalloonMiss::kNeverFound);
  beliefs.push_back({p + Vec3(5, 0, 0), 40, true, false});   // another balloon's record
  beliefs.push_back({p + Vec3(0.5, 0, 0), 1, false, true});  // a lone sighting is no record of it
  EXPECT_EQ(WhyStanding(p, beliefs), BalloonMiss::kNeverFound);
  beliefs.push_back({p + Vec3(0.5, 0, 0), 12, false, false});
  EXPECT_EQ(WhyStanding(p, beliefs), BalloonMiss::kNotTried);
  beliefs.push_back({p, 30, false, true});
  EXPECT_EQ(WhyStanding(p, beliefs), BalloonMiss::kGivenUp);
  beliefs.push_back({p, 30, true, false});
  EXPECT_EQ(WhyStanding(p, beliefs), BalloonMiss::kBelievedPopped);
}

// "mission incomplete" says why, a line a cause, from the summary alone.
TEST(FailureTaxonomy, WhyAMissionIsIncompleteInWords) {
  nlohmann::json summary = {
      {"mission_complete", false},
      {"failures", {"ball_knocked_off", "balloons_short", "landed_outside", "safety_event"}},
      {"ball", {{"knocked_off", {{"uav", "uav2"}, {"part", "rotor2"}, {"t", 5.908}, {"off_axis_m", 0.59}}}}},
      {"balloons", {{"standing", {{{"index", 3}, {"why", "given_up"}}}}}},
      {"landed_outside", {"uav3"}},
      {"not_landed", nlohmann::json::array()},
      {"safety", {{"uav_collisions", 1}, {"crashes", 0}, {"geofence_breaches", 0}, {"net_contacts", 0}}}};
  const std::vector<std::string> why = WhyIncomplete(summary);
  ASSERT_EQ(why.size(), 4u);
  EXPECT_EQ(why[0], "the ball was knocked off its tether by uav2's rotor2 at 5.9 s (0.59 m off the basket's axis)");
  EXPECT_EQ(why[1], "balloons still standing: 3 (given_up)");
  EXPECT_EQ(why[2], "landed outside the zone: uav3");
  EXPECT_EQ(why[3], "safety: 1 collisions, 0 crashes, 0 geo-fence breaches, 0 net contacts");
  summary["mission_complete"] = true;
  EXPECT_TRUE(WhyIncomplete(summary).empty());
}

}  // namespace
}  // namespace interceptor
