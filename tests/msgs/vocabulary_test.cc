#include "msgs/vocabulary.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace interceptor {
namespace {

// Every enumerator has its own name, and the name parses back to it: the bus and the run record
// carry the names, so a missing case or a repeated name would lose events.
TEST(Vocabulary, EveryMissionEventRoundTripsThroughItsName) {
  std::set<std::string> names;
  for (int i = 0; i <= static_cast<int>(kLastMissionEvent); ++i) {
    const auto e = static_cast<MissionEvent>(i);
    const std::string name = ToString(e);
    EXPECT_NE(name, "?");
    EXPECT_TRUE(names.insert(name).second) << name;
    EXPECT_EQ(ParseMissionEvent(name), e) << name;
  }
  EXPECT_EQ(ParseMissionEvent("grabbed"), MissionEvent::kGrabbed);
  EXPECT_FALSE(ParseMissionEvent("task_done"));
  EXPECT_FALSE(ParseMissionEvent(""));
}

TEST(Vocabulary, EveryTaskKindRoundTripsThroughItsName) {
  std::set<std::string> names;
  for (int i = 0; i <= static_cast<int>(kLastTaskKind); ++i) {
    const auto k = static_cast<TaskKind>(i);
    const std::string name = ToString(k);
    EXPECT_NE(name, "?");
    EXPECT_TRUE(names.insert(name).second) << name;
    EXPECT_EQ(ParseTaskKind(name), k) << name;
  }
  EXPECT_EQ(ParseTaskKind("explore_grab"), TaskKind::kExploreGrab);
  EXPECT_FALSE(ParseTaskKind("Grab"));
}

}  // namespace
}  // namespace interceptor
