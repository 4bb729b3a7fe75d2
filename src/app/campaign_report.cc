#include "app/campaign_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "app/base64.h"
#include "app/html_page.h"
#include "app/invocation.h"
#include "app/palette.h"
#include "app/people_text.h"
#include "app/plot.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/stats.h"

namespace interceptor {

namespace embedded {
extern const std::string_view kCampaignTemplate;  // cmake/EmbedText.cmake
}  // namespace embedded

namespace {

namespace mu = kainjow::mustache;

constexpr double kSpeedBin = 0.5;  // [m/s] target speeds grouped to this
constexpr double kTimeBin = 10;    // [s] the mission-time histogram's bins
constexpr double kBinGap = 0.5;    // [s] between a bin's bar and the next

std::string PercentOf(int k, int n) { return n > 0 ? Percent(static_cast<double>(k) / n) : "n/a"; }
std::string PercentInterval(int k, int n) {
  if (n <= 0) return "";
  const Interval i = WilsonInterval(k, n);
  char b[64];
  std::snprintf(b, sizeof b, "[%.1f, %.1f]", 100 * i.lo, 100 * i.hi);
  return b;
}

// One group's counts: missions, ball captured, every balloon popped, mission complete.
struct Tally {
  int runs = 0, captured = 0, balloons = 0, complete = 0;
  void Add(const nlohmann::json& r) {
    ++runs;
    captured += r.at("ball").value("captured", false);
    balloons += r.at("balloons").value("popped", 0) >= r.at("balloons").value("total", 0);
    complete += r.value("mission_complete", false);
  }
  mu::object Row(const std::string& group) const {
    return {{"group", group},
            {"runs", std::to_string(runs)},
            {"captured", PercentOf(captured, runs)},
            {"captured_ci", PercentInterval(captured, runs)},
            {"balloons", PercentOf(balloons, runs)},
            {"balloons_ci", PercentInterval(balloons, runs)},
            {"success", PercentOf(complete, runs)},
            {"success_ci", PercentInterval(complete, runs)}};
  }
};

// The speed a mission's target flew first, to kSpeedBin.
double FirstSpeed(const nlohmann::json& r) {
  const nlohmann::json sched = r.value("speed_schedule", nlohmann::json::array());
  if (sched.empty()) return NAN;
  return std::round(sched.at(0).at(1).get<double>() / kSpeedBin) * kSpeedBin;
}

mu::data Rates(const std::vector<nlohmann::json>& runs) {
  Tally all;
  std::map<double, Tally> by_speed;
  std::map<std::string, Tally> by_shape;
  for (const auto& r : runs) {
    all.Add(r);
    if (const double v = FirstSpeed(r); std::isfinite(v)) by_speed[v].Add(r);
    if (r.contains("path_shape")) by_shape[r.at("path_shape").get<std::string>()].Add(r);
  }
  mu::data rows{mu::data::type::list};
  rows << mu::data(all.Row("all missions"));
  for (const auto& [v, t] : by_speed) rows << mu::data(t.Row("target at " + Fixed(v, 1) + " m/s"));
  for (const auto& [shape, t] : by_shape) rows << mu::data(t.Row("path: " + shape));
  return rows;
}

// The missions' times as a histogram (complete missions), written beside the page.
std::string TimePlot(const std::string& out, const std::vector<nlohmann::json>& runs, const nlohmann::json& c) {
  std::map<int, int> bins;
  for (const auto& r : runs)
    if (r.value("mission_complete", false)) ++bins[static_cast<int>(r.at("sim_time_s").get<double>() / kTimeBin)];
  if (bins.empty()) return "";
  LinePlot p{
      "Mission times of the complete missions", "mission time [s]", "missions", {}, 1000, 420, false, true, {}, {}};
  for (const auto& [b, n] : bins) {
    const double x0 = b * kTimeBin + kBinGap, x1 = (b + 1) * kTimeBin - kBinGap, h = n;
    p.series.push_back({"", {x0, x1, x1, x0}, {0, 0, h, h}, VehicleColor(0), false, 1.0, true});
  }
  p.marks.push_back({c.value("median_mission_time_s", 0.0), NAN, "median", {0, 0, 0}});
  p.marks.push_back({c.value("p90_mission_time_s", 0.0), NAN, "90th percentile", MarkColor(EventMark::kCapture)});
  const std::string path = out + "/mission_times.png";
  std::string error;
  if (!WriteLinePlotPng(p, path, &error)) throw IoError(error);
  return Base64(ReadFileOrEmpty(path));
}

mu::data Failures(const std::string& out, const std::vector<nlohmann::json>& runs) {
  std::map<std::string, std::vector<const nlohmann::json*>> by_kind;
  for (const auto& r : runs)
    for (const auto& f : r.value("failures", nlohmann::json::array())) by_kind[f.get<std::string>()].push_back(&r);
  mu::data rows{mu::data::type::list};
  for (const auto& [kind, list] : by_kind) {
    mu::data missions{mu::data::type::list};
    for (const nlohmann::json* r : list) {
      const std::string rel = "runs/" + std::to_string(r->at("index").get<int>()) + "/report.html";
      mu::object m{{"seed", std::to_string(r->at("seed").get<std::uint64_t>())}};
      if (std::filesystem::exists(out + "/" + rel)) m["href"] = rel;
      missions << mu::data(m);
    }
    rows << mu::object{{"cause", FailureCause(kind)}, {"count", std::to_string(list.size())}, {"missions", missions}};
  }
  return rows;
}

// The seeds as a range where they run on, else as the first and last.
std::string Seeds(const std::vector<nlohmann::json>& runs) {
  if (runs.empty()) return "none";
  const auto first = runs.front().at("seed").get<std::uint64_t>(), last = runs.back().at("seed").get<std::uint64_t>();
  const bool contiguous = last - first + 1 == runs.size();
  return std::to_string(first) + (contiguous ? "-" : " to ") + std::to_string(last) +
         (contiguous ? "" : " (with gaps)");
}

}  // namespace

std::string FailureCause(const std::string& kind) {
  static const std::map<std::string, std::string> names = {{"ball_never_found", "ball never found"},
                                                           {"ball_never_fitted", "ball's path never fitted"},
                                                           {"ball_knocked_off", "ball knocked off"},
                                                           {"ball_dropped_after_grab", "ball dropped after the grab"},
                                                           {"ball_not_caught", "ball found and fitted, not caught"},
                                                           {"balloons_short", "balloons short"},
                                                           {"landed_outside", "landed outside the zone"},
                                                           {"not_landed", "never landed"},
                                                           {"safety_event", "safety events"}};
  const auto it = names.find(kind);
  return it == names.end() ? kind : it->second;
}

void WriteCampaignReport(const std::string& out, const nlohmann::json& c, const std::vector<nlohmann::json>& runs) {
  mu::data d;
  d.set("version", VersionString());
  d.set("command_line", CommandLine().empty() ? std::string("(not recorded)") : CommandLine());
  d.set("runs", std::to_string(runs.size()));
  d.set("scenario", c.value("scenario", std::string("?")));
  d.set("seeds", Seeds(runs));
  d.set("randomize", c.value("randomize", false));
  d.set("perception", c.value("perception", std::string("?")));
  d.set("guidance", c.value("guidance", std::string("?")));
  d.set("rates", Rates(runs));
  int complete = 0;
  for (const auto& r : runs) complete += r.value("mission_complete", false);
  d.set("complete", std::to_string(complete));
  d.set("median_s", Fixed(c.value("median_mission_time_s", 0.0), 1));
  d.set("p90_s", Fixed(c.value("p90_mission_time_s", 0.0), 1));
  const std::string plot = TimePlot(out, runs, c);
  if (!plot.empty()) d.set("time_plot", plot);
  const mu::data failures = Failures(out, runs);
  d.set("has_failures", !failures.list_value().empty());
  d.set("failures", failures);
  d.set("keep_runs", std::filesystem::exists(out + "/runs"));
  d.set("collisions", std::to_string(c.value("uav_collisions", 0)));
  d.set("breaches", std::to_string(c.value("geofence_breaches", 0)));
  d.set("net_contacts", std::to_string(c.value("net_contacts", 0)));
  d.set("crashes", std::to_string(c.value("crashes", 0)));
  d.set("min_separation", Fixed(c.value("min_separation_m", 0.0), 1));
  WritePage(out + "/campaign.html", embedded::kCampaignTemplate, d, "campaign");
}

}  // namespace interceptor
