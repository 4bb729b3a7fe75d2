#include "app/failure_taxonomy.h"

namespace interceptor {

const char* ToString(Failure f) {
  switch (f) {
    case Failure::kBallNeverFound: return "ball_never_found";
    case Failure::kBallNeverFitted: return "ball_never_fitted";
    case Failure::kBallKnockedOff: return "ball_knocked_off";
    case Failure::kBallDroppedAfterGrab: return "ball_dropped_after_grab";
    case Failure::kBallNotCaught: return "ball_not_caught";
    case Failure::kBalloonsShort: return "balloons_short";
    case Failure::kLandedOutside: return "landed_outside";
    case Failure::kNotLanded: return "not_landed";
    case Failure::kSafety: return "safety_event";
  }
  return "?";
}

const char* ToString(BalloonMiss m) {
  switch (m) {
    case BalloonMiss::kNeverFound: return "never_found";
    case BalloonMiss::kGivenUp: return "given_up";
    case BalloonMiss::kBelievedPopped: return "believed_popped";
    case BalloonMiss::kNotTried: return "not_tried";
    case BalloonMiss::kUnknown: return "unknown";
  }
  return "?";
}

std::vector<Failure> Failures(const MissionFacts& f) {
  std::vector<Failure> out;
  if (!f.captured) {
    if (f.knocked_off)
      out.push_back(Failure::kBallKnockedOff);
    else if (f.dropped_after_grab)
      out.push_back(Failure::kBallDroppedAfterGrab);
    else if (!f.ball_found)
      out.push_back(Failure::kBallNeverFound);
    else if (f.needs_fit && !f.path_fitted)
      out.push_back(Failure::kBallNeverFitted);
    else
      out.push_back(Failure::kBallNotCaught);
  }
  if (f.balloons_popped < f.balloons_total) out.push_back(Failure::kBalloonsShort);
  if (f.landed_outside > 0) out.push_back(Failure::kLandedOutside);
  if (f.not_landed > 0) out.push_back(Failure::kNotLanded);
  if (f.safety_events > 0) out.push_back(Failure::kSafety);
  return out;
}

BalloonMiss WhyStanding(const Vec3& p_W, const std::optional<std::vector<BalloonBelief>>& beliefs) {
  if (!beliefs) return BalloonMiss::kUnknown;
  bool found = false, given_up = false, believed_popped = false;
  for (const BalloonBelief& b : *beliefs) {
    if (b.sightings < kBelievedSightings || (b.p_W - p_W).norm() > kBalloonBeliefRadius) continue;
    found = true;
    given_up |= b.abandoned;
    believed_popped |= b.popped;
  }
  if (!found) return BalloonMiss::kNeverFound;
  if (believed_popped) return BalloonMiss::kBelievedPopped;
  if (given_up) return BalloonMiss::kGivenUp;
  return BalloonMiss::kNotTried;
}

}  // namespace interceptor
