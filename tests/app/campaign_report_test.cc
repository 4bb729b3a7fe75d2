#include "app/campaign_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/campaign_stats.h"

namespace interceptor {
namespace {

namespace fs = std::filesystem;

nlohmann::json Mission(int index, bool captured, double speed, const std::string& shape) {
  nlohmann::json r = {{"index", index},
                      {"seed", 500 + index},
                      {"guidance", "standoff"},
                      {"mission_complete", captured},
                      {"sim_time_s", 90.0 + index},
                      {"path_shape", shape},
                      {"speed_schedule", {{420.0, speed}, {900.0, 7.0}}},
                      {"landed_in_zone", 3},
                      {"failures", captured ? nlohmann::json::array() : nlohmann::json::array({"ball_knocked_off"})},
                      {"safety",
                       {{"uav_collisions", 0},
                        {"geofence_breaches", 0},
                        {"net_contacts", 0},
                        {"crashes", 0},
                        {"min_separation_m", 3.0}}},
                      {"balloons", {{"popped", 5}, {"total", 5}, {"standing", nlohmann::json::array()}}}};
  r["ball"] = {{"captured", captured},
               {"capture_time_s", 60.0},
               {"target_speed_at_capture_mps", speed},
               {"contacts", nlohmann::json::array()},
               {"knocked_off", nullptr}};
  if (!captured) r["ball"]["knocked_off"] = {{"part", "rotor2"}, {"t", 5.0}, {"uav", "uav1"}};
  return r;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Ten missions, one knocked off: the page gives each group's rate with its Wilson interval, the
// failure cause with its mission linked to the kept report, and the time histogram inline.
TEST(CampaignReport, RatesIntervalsAndLinkedFailures) {
  const fs::path out = fs::temp_directory_path() / "campaign_report_test";
  fs::remove_all(out);
  fs::create_directories(out / "runs" / "3");
  std::ofstream(out / "runs" / "3" / "report.html") << "<!doctype html>";
  std::vector<nlohmann::json> runs;
  for (int i = 0; i < 10; ++i)
    runs.push_back(Mission(i, i != 3, i < 5 ? 3.0 : 4.0, i % 2 ? "racetrack" : "lemniscate"));
  nlohmann::json c = AggregateCampaign(runs);
  c["scenario"] = "challenge1";
  WriteCampaignReport(out.string(), c, runs);
  const std::string html = Read((out / "campaign.html").string());
  EXPECT_NE(html.find("90.0 % <span class=\"ci\">[59.6, 98.2]</span>"), std::string::npos) << html;
  EXPECT_NE(html.find("target at 3.0 m/s"), std::string::npos);
  EXPECT_NE(html.find("path: racetrack"), std::string::npos);
  EXPECT_NE(html.find("ball knocked off"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"runs/3/report.html\">503</a>"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "mission_times.png"));
  EXPECT_EQ(FailureCause("landed_outside"), "landed outside the zone");
}

}  // namespace
}  // namespace interceptor
