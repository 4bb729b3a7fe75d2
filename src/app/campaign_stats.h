// A campaign's statistics from its missions' summaries (summary.json, one per run): the rates,
// mission times, safety counts, capture by target speed, the ball's contacts with the vehicles,
// and the failure taxonomy (app/failure_taxonomy.h) with the knock-offs, the standing balloons
// and the missions the time fail-safe ended. Pure: tests/app/campaign_stats_test.cc.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace interceptor {

// Every key of a record is read checked (json::at): a record without one throws
// nlohmann::json::exception, never reads past what is there.
nlohmann::json AggregateCampaign(const std::vector<nlohmann::json>& runs);

// Empty when `record` is a mission record that campaign.json and runs.csv can be made from;
// otherwise what is missing or of the wrong type. A campaign's own job files and a merge's
// shards are read through it (tests/app/campaign_stats_test.cc).
std::string MissionRecordProblem(const nlohmann::json& record);

// The missions' simulated, wall and CPU time summed, the real-time factors of the sums (simulated
// over wall, simulated over CPU: per core), and the missions' median factors. Records without a
// CPU time (older binaries) count for the wall figures only.
nlohmann::json CampaignTiming(const std::vector<nlohmann::json>& runs);

// What a campaign under way says on stderr: "18 of 60 missions, ball captured 17 (94.4 %), about
// 42 min left", the time left from the pace so far (none before the first mission of this run).
// `done_here` of the done were flown in this process's `elapsed_s` (the rest were found finished).
std::string ProgressText(int done, int total, int captured, int done_here, double elapsed_s);

// The lines a person reads at a campaign's end (without --json): the rates, the times, the
// safety and the knock-offs, rounded to what they mean, and where campaign.json is.
std::string CampaignText(const nlohmann::json& campaign, const std::string& out);

}  // namespace interceptor
