// Why a mission failed, from what its record saw: the campaign's failure taxonomy. One mission
// may fail in several ways (the ball knocked off and a balloon short); each is counted. Pure:
// tests/app/failure_taxonomy_test.cc guards the order in which the ball's chain is read.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/frames.h"

namespace interceptor {

enum class Failure {
  kBallNeverFound,        // no agent ever detected the ball
  kBallNeverFitted,       // seen, but the stand-off grab never had a good fit of its path
  kBallKnockedOff,        // a grabber's contact released the ball from its tether, and it did not keep it
  kBallDroppedAfterGrab,  // in the basket, then out of it onto the ground
  kBallNotCaught,         // found (and fitted), never touched off its tether, never caught: time ran out
  kBalloonsShort,         // a balloon still stands at the end
  kLandedOutside,         // a vehicle landed outside the landing zone
  kNotLanded,             // a vehicle never landed (still airborne at the end)
  kSafety,                // a collision, a crash, a geo-fence breach or the arena's net
};
inline constexpr Failure kLastFailure = Failure::kSafety;
const char* ToString(Failure f);

// Why one balloon still stands, from the agents' records of it at the end.
enum class BalloonMiss {
  kNeverFound,      // no agent had a believed record near it
  kGivenUp,         // found, and abandoned (its pop timed out or failed twice)
  kBelievedPopped,  // an agent's record near it says popped: a false confirmation
  kNotTried,        // found and not given up: time ran out
  kUnknown,         // the agents' records are not at hand (distributed processes)
};
const char* ToString(BalloonMiss m);

struct MissionFacts {
  bool ball_found = false;
  bool path_fitted = false;
  bool needs_fit = true;  // the stand-off grab needs a fit; the paper's pursuit does not
  bool captured = false;
  bool dropped_after_grab = false;
  bool knocked_off = false;
  int balloons_popped = 0, balloons_total = 0;
  int landed_outside = 0, not_landed = 0;  // vehicles
  int safety_events = 0;
};

// The ball's chain is read once, first cause first: a knock-off, else a drop, else never found,
// never fitted, not caught. Then the balloons, the landings and safety, each on its own.
std::vector<Failure> Failures(const MissionFacts& f);

// An agent's belief about one balloon, as its knowledge holds it at the end.
struct BalloonBelief {
  Vec3 p_W = Vec3::Zero();
  int sightings = 0;
  bool popped = false, abandoned = false;
};
inline constexpr double kBalloonBeliefRadius = 3.0;  // [m] a record this near a balloon is of it
inline constexpr int kBelievedSightings = 3;         // a record seen this often is believed

// Why the balloon at p_W stands, from every agent's beliefs; kUnknown without any.
BalloonMiss WhyStanding(const Vec3& p_W, const std::optional<std::vector<BalloonBelief>>& beliefs);

// Why a mission is incomplete, for people, a line a cause, from its summary.json: who knocked the
// ball off with what and when, which balloons stand and why, which vehicle did not land in the
// zone, the safety events. Empty for a complete mission (tests/app/failure_taxonomy_test.cc).
std::vector<std::string> WhyIncomplete(const nlohmann::json& summary);

// The mission's outcome for people, as (what, how it went) rows: the ball, the balloons, the
// landings of `vehicles` vehicles, safety. The run's closing lines and report.html print them.
std::vector<std::pair<std::string, std::string>> OutcomeRows(const nlohmann::json& summary, std::size_t vehicles);

}  // namespace interceptor
