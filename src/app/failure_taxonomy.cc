#include "app/failure_taxonomy.h"

#include <cstdio>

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

namespace {
std::string Joined(const nlohmann::json& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + (n.is_string() ? n.get<std::string>() : n.dump());
  return out;
}

std::string BallLine(const std::string& failure, const nlohmann::json& ball) {
  char buf[200];
  if (failure == "ball_knocked_off" && ball.contains("knocked_off") && ball["knocked_off"].is_object()) {
    const nlohmann::json& k = ball["knocked_off"];
    std::snprintf(buf, sizeof buf,
                  "the ball was knocked off its tether by %s's %s at %.1f s (%.2f m off the basket's axis)",
                  k.value("uav", std::string("?")).c_str(), k.value("part", std::string("?")).c_str(),
                  k.value("t", 0.0), k.value("off_axis_m", 0.0));
    return buf;
  }
  if (failure == "ball_knocked_off") return "the ball was knocked off its tether";
  if (failure == "ball_dropped_after_grab") return "the ball fell out of the basket after the grab";
  if (failure == "ball_never_found") return "no vehicle ever saw the ball";
  if (failure == "ball_never_fitted") return "the ball's path was never fitted well enough to meet it";
  if (failure == "ball_not_caught") return "the ball was seen but not caught before the mission's time ran out";
  return "";
}
}  // namespace

std::vector<std::string> WhyIncomplete(const nlohmann::json& summary) {
  std::vector<std::string> lines;
  if (summary.value("mission_complete", false)) return lines;
  for (const auto& f : summary.value("failures", nlohmann::json::array())) {
    const std::string failure = f.get<std::string>();
    if (std::string ball = BallLine(failure, summary.value("ball", nlohmann::json::object())); !ball.empty()) {
      lines.push_back(ball);
    } else if (failure == "balloons_short") {
      std::string standing;
      for (const auto& b : summary.at("balloons").value("standing", nlohmann::json::array()))
        standing +=
            (standing.empty() ? "" : ", ") + b.at("index").dump() + " (" + b.value("why", std::string("?")) + ")";
      lines.push_back("balloons still standing: " + standing);
    } else if (failure == "landed_outside") {
      lines.push_back("landed outside the zone: " + Joined(summary.value("landed_outside", nlohmann::json::array())));
    } else if (failure == "not_landed") {
      lines.push_back("never landed: " + Joined(summary.value("not_landed", nlohmann::json::array())));
    } else if (failure == "safety_event") {
      const nlohmann::json& s = summary.at("safety");
      char buf[160];
      std::snprintf(buf, sizeof buf, "safety: %d collisions, %d crashes, %d geo-fence breaches, %d net contacts",
                    s.value("uav_collisions", 0), s.value("crashes", 0), s.value("geofence_breaches", 0),
                    s.value("net_contacts", 0));
      lines.push_back(buf);
    } else if (failure == "over_time") {
      lines.push_back("the mission ran past its time");
    }
  }
  return lines;
}

std::vector<std::pair<std::string, std::string>> OutcomeRows(const nlohmann::json& summary, std::size_t vehicles) {
  std::vector<std::pair<std::string, std::string>> rows;
  const nlohmann::json ball = summary.value("ball", nlohmann::json::object());
  char buf[256];
  if (ball.value("captured", false))
    std::snprintf(buf, sizeof buf, "captured at %.1f s by %s", ball.value("capture_time_s", 0.0),
                  ball.value("captured_by", std::string("?")).c_str());
  else
    std::snprintf(buf, sizeof buf, "not captured");
  rows.emplace_back("ball", buf);
  const nlohmann::json balloons = summary.value("balloons", nlohmann::json::object());
  std::snprintf(buf, sizeof buf, "%d of %d popped", balloons.value("popped", 0), balloons.value("total", 0));
  rows.emplace_back("balloons", buf);
  std::snprintf(buf, sizeof buf, "%d of %zu", summary.value("landed_in_zone", 0), vehicles);
  rows.emplace_back("landed in zone", buf);
  const nlohmann::json sf = summary.value("safety", nlohmann::json::object());
  std::snprintf(buf, sizeof buf,
                "%d collisions, %d geo-fence breaches, %d net contacts, %d crashes, min separation %.1f m",
                sf.value("uav_collisions", 0), sf.value("geofence_breaches", 0), sf.value("net_contacts", 0),
                sf.value("crashes", 0), sf.value("min_separation_m", 0.0));
  rows.emplace_back("safety", buf);
  return rows;
}

}  // namespace interceptor
