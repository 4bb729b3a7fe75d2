#include "app/campaign_stats.h"

#include <gtest/gtest.h>

namespace interceptor {
namespace {

// One mission's summary, as the runner writes it, with only what the campaign reads.
nlohmann::json Mission(std::uint64_t seed, bool captured, int popped, double t, nlohmann::json failures) {
  nlohmann::json r;
  r["seed"] = seed;
  r["index"] = static_cast<int>(seed);
  r["sim_time_s"] = t;
  r["mission_complete"] = failures.empty();
  r["ball"] = {{"captured", captured},
               {"capture_time_s", captured ? nlohmann::json(30.0) : nlohmann::json(nullptr)},
               {"contacts", nlohmann::json::array()},
               {"knocked_off", nullptr}};
  r["balloons"] = {{"popped", popped}, {"total", 5}, {"standing", nlohmann::json::array()}};
  r["safety"] = {
      {"uav_collisions", 0}, {"geofence_breaches", 0}, {"net_contacts", 0}, {"crashes", 0}, {"min_separation_m", 4.0}};
  r["speed_schedule"] = nlohmann::json::array({nlohmann::json::array({420.0, 3.0})});
  r["failures"] = failures;
  r["time_failsafe_at_work"] = nlohmann::json::array();
  return r;
}

TEST(CampaignStats, RatesTimesAndTheFailureTaxonomy) {
  std::vector<nlohmann::json> runs = {
      Mission(1, true, 5, 100, nlohmann::json::array()),
      Mission(2, false, 5, 822, nlohmann::json::array({"ball_knocked_off"})),
      Mission(3, false, 4, 822, nlohmann::json::array({"ball_knocked_off", "balloons_short"}))};
  runs[1]["ball"]["knocked_off"] = {{"t", 50.0}, {"uav", "uav1"}, {"part", "basket_side0"}, {"off_axis_m", 0.35}};
  runs[2]["ball"]["knocked_off"] = {{"t", 40.0}, {"uav", "uav2"}, {"part", "rotor0"}, {"off_axis_m", 0.5}};
  runs[2]["balloons"]["standing"] = nlohmann::json::array({{{"index", 3}, {"why", "given_up"}}});
  runs[2]["time_failsafe_at_work"] = nlohmann::json::array({"uav1:explore_grab", "uav2:explore_grab"});
  const nlohmann::json c = AggregateCampaign(runs);
  EXPECT_NEAR(c["ball_capture_rate"].get<double>(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(c["mission_success_rate"].get<double>(), 1.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(c["median_mission_time_s"].get<double>(), 100);  // over the completed missions
  const nlohmann::json& f = c["failure_taxonomy"];
  EXPECT_EQ(f["failed_runs"], 2);
  EXPECT_EQ(f["by_kind"]["ball_knocked_off"]["runs"], 2);
  EXPECT_EQ(f["by_kind"]["ball_knocked_off"]["seeds"], nlohmann::json({2, 3}));
  EXPECT_EQ(f["by_kind"]["balloons_short"]["runs"], 1);
  EXPECT_EQ(f["knock_offs"]["runs"], 2);
  EXPECT_NEAR(f["knock_offs"]["rate"].get<double>(), 2.0 / 3, 1e-12);
  EXPECT_EQ(f["knock_offs"]["by_part"]["basket_side0"], 1);
  EXPECT_EQ(f["knock_offs"]["list"][1]["seed"], 3);
  EXPECT_EQ(f["standing_balloons"]["given_up"]["balloons"], 1);
  EXPECT_EQ(f["time_failsafe"]["runs"], 1);
  EXPECT_EQ(f["time_failsafe"]["by_task"]["explore_grab"], 2);
}

// A record is read checked: whatever key is missing or mistyped is named, never read past.
TEST(CampaignStats, AMissionRecordWithoutAKeyIsNamedNotRead) {
  nlohmann::json whole = Mission(1, true, 5, 100, nlohmann::json::array());
  whole["guidance"] = "standoff";
  whole["landed_in_zone"] = 3;
  whole["ball"]["target_speed_at_capture_mps"] = 3.0;
  EXPECT_EQ(MissionRecordProblem(whole), "");
  EXPECT_NE(MissionRecordProblem(nlohmann::json::object()), "");
  EXPECT_NE(MissionRecordProblem(nlohmann::json::array()), "");
  for (const char* pointer : {"/seed", "/ball/captured", "/ball/capture_time_s", "/balloons/total", "/safety/crashes",
                              "/speed_schedule", "/guidance", "/landed_in_zone", "/mission_complete"}) {
    nlohmann::json r = whole;
    const nlohmann::json::json_pointer p(pointer);
    r[p.parent_pointer()].erase(p.back());
    EXPECT_NE(MissionRecordProblem(r), "") << pointer;
  }
  nlohmann::json mistyped = whole;
  mistyped["ball"]["captured"] = "yes";
  EXPECT_NE(MissionRecordProblem(mistyped).find("type must be boolean"), std::string::npos)
      << MissionRecordProblem(mistyped);
}

TEST(CampaignStats, AnEmptyCampaignReportsZeros) {
  const nlohmann::json c = AggregateCampaign({});
  EXPECT_EQ(c["runs"], 0);
  EXPECT_EQ(c["failure_taxonomy"]["failed_runs"], 0);
  EXPECT_DOUBLE_EQ(c["p90_mission_time_s"].get<double>(), 0);
}

}  // namespace
}  // namespace interceptor

namespace interceptor {
namespace {

TEST(CampaignStats, TimingSumsTheMissionsAndGivesBothRealTimeFactors) {
  std::vector<nlohmann::json> runs = {Mission(1, true, 5, 100, nlohmann::json::array()),
                                      Mission(2, true, 5, 200, nlohmann::json::array()),
                                      Mission(3, true, 5, 300, nlohmann::json::array())};
  const double wall[] = {10, 10, 20}, cpu[] = {4, 5, 10};
  for (size_t i = 0; i < runs.size(); ++i) runs[i]["wall_time_s"] = wall[i], runs[i]["cpu_time_s"] = cpu[i];
  runs[2].erase("cpu_time_s");  // a record of an older binary: wall figures only
  const nlohmann::json t = AggregateCampaign(runs)["timing"];
  EXPECT_DOUBLE_EQ(t["sim_time_s"].get<double>(), 600);
  EXPECT_DOUBLE_EQ(t["wall_time_s"].get<double>(), 40);
  EXPECT_DOUBLE_EQ(t["cpu_time_s"].get<double>(), 9);
  EXPECT_DOUBLE_EQ(t["real_time_factor_wall"].get<double>(), 15);
  EXPECT_DOUBLE_EQ(t["real_time_factor_cpu"].get<double>(), 600.0 / 9);
  EXPECT_DOUBLE_EQ(t["median_real_time_factor_wall"].get<double>(), 15);  // of 10, 20, 15
  EXPECT_GT(t["median_real_time_factor_cpu"].get<double>(), 25);          // between 25 and 40
  EXPECT_LT(t["median_real_time_factor_cpu"].get<double>(), 40);
}

// What a person reads: progress with the time left from the pace of the missions flown here,
// and the end's rates rounded to a tenth of a percent.
TEST(CampaignStats, ProgressAndSummaryTextsForPeople) {
  EXPECT_EQ(ProgressText(0, 60, 0, 0, 5), "0 of 60 missions");
  EXPECT_EQ(ProgressText(18, 60, 17, 18, 18 * 120.0),
            "18 of 60 missions, ball captured 17 (94.4 %), about 84 min left");
  EXPECT_EQ(ProgressText(59, 60, 59, 9, 9 * 30.0), "59 of 60 missions, ball captured 59 (100.0 %), about 30 s left");
  EXPECT_EQ(ProgressText(60, 60, 57, 60, 3600), "60 of 60 missions, ball captured 57 (95.0 %)");
  std::vector<nlohmann::json> runs = {Mission(1, true, 5, 100, nlohmann::json::array()),
                                      Mission(2, false, 5, 200, nlohmann::json::array()),
                                      Mission(3, true, 5, 300, nlohmann::json::array())};
  const std::string text = CampaignText(AggregateCampaign(runs), "out/c");
  EXPECT_NE(text.find("campaign: 3 missions: ball captured 66.7 %"), std::string::npos) << text;
  EXPECT_NE(text.find("out/c/campaign.html (and campaign.json"), std::string::npos) << text;
  EXPECT_EQ(text.find("0.666"), std::string::npos) << text;
}

}  // namespace
}  // namespace interceptor
