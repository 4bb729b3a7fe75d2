// campaign.html: a campaign for people, one self-contained page beside campaign.json, written
// from app/report/campaign.html.mustache: capture, all-balloons and success rates overall, by
// target speed and by path shape, each with its 95 % Wilson interval; the distribution of
// mission times; the failure causes counted, each with its missions, linked to their reports
// where the run folders were kept; safety (tests/app/campaign_report_test.cc).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace interceptor {

// Writes OUT/campaign.html (and OUT/mission_times.png) from the campaign's aggregate and its
// mission records. A failed mission links to OUT/runs/<index>/report.html where that file is.
void WriteCampaignReport(const std::string& out, const nlohmann::json& campaign,
                         const std::vector<nlohmann::json>& runs);

// The failure kinds of app/failure_taxonomy.h as people read them ("ball knocked off").
std::string FailureCause(const std::string& kind);

}  // namespace interceptor
