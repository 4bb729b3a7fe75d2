#include "app/campaign_stats.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>

#include "core/stats.h"

namespace interceptor {

namespace {

// JSON has no NaN: an empty campaign reports 0.
double PercentileOr0(const std::vector<double>& values, double q) {
  return values.empty() ? 0.0 : Percentile(values, q);
}

// The failure taxonomy over the campaign: for each kind, the missions that failed that way (a
// mission may fail in several); the knock-offs with their contact; the standing balloons by why;
// and the missions the time fail-safe ended, by the work still going on then.
nlohmann::json FailureTaxonomy(const std::vector<nlohmann::json>& runs) {
  nlohmann::json kinds = nlohmann::json::object(), standing = nlohmann::json::object();
  nlohmann::json knock_offs = nlohmann::json::array(), late = nlohmann::json::array();
  std::map<std::string, int> knock_parts, late_work;
  int failed = 0;
  for (const auto& r : runs) {
    const auto seed = r.at("seed").get<std::uint64_t>();
    const nlohmann::json fs = r.value("failures", nlohmann::json::array());
    failed += !fs.empty();
    for (const auto& f : fs) {
      nlohmann::json& k = kinds[f.get<std::string>()];
      if (k.is_null()) k = {{"runs", 0}, {"seeds", nlohmann::json::array()}};
      k["runs"] = k["runs"].get<int>() + 1;
      k["seeds"].push_back(seed);
    }
    if (const auto& ko = r.at("ball").value("knocked_off", nlohmann::json()); !ko.is_null()) {
      nlohmann::json entry = ko;
      entry["seed"] = seed;
      knock_offs.push_back(entry);
      ++knock_parts[ko.at("part").get<std::string>()];
    }
    for (const auto& b : r.at("balloons").value("standing", nlohmann::json::array())) {
      nlohmann::json& w = standing[b.at("why").get<std::string>()];
      if (w.is_null()) w = {{"balloons", 0}, {"seeds", nlohmann::json::array()}};
      w["balloons"] = w["balloons"].get<int>() + 1;
      w["seeds"].push_back(seed);
    }
    const nlohmann::json at_work = r.value("time_failsafe_at_work", nlohmann::json::array());
    if (!at_work.empty()) late.push_back({{"seed", seed}, {"at_work", at_work}});
    for (const auto& w : at_work) {
      const std::string task = w.get<std::string>();
      ++late_work[task.substr(task.find(':') + 1)];
    }
  }
  const double n = std::max<double>(1.0, static_cast<double>(runs.size()));
  return {{"failed_runs", failed},
          {"by_kind", kinds},
          {"knock_offs",
           {{"runs", knock_offs.size()},
            {"rate", static_cast<double>(knock_offs.size()) / n},
            {"by_part", knock_parts},
            {"list", knock_offs}}},
          {"standing_balloons", standing},
          {"time_failsafe", {{"runs", late.size()}, {"by_task", late_work}, {"list", late}}}};
}

}  // namespace

nlohmann::json CampaignTiming(const std::vector<nlohmann::json>& runs) {
  double sim = 0, wall = 0, cpu = 0;
  std::vector<double> rtf_wall, rtf_cpu;
  for (const auto& r : runs) {
    const double s = r.value("sim_time_s", 0.0), w = r.value("wall_time_s", 0.0), c = r.value("cpu_time_s", 0.0);
    sim += s, wall += w, cpu += c;
    if (w > 0) rtf_wall.push_back(s / w);
    if (c > 0) rtf_cpu.push_back(s / c);
  }
  return {{"sim_time_s", sim},
          {"wall_time_s", wall},
          {"cpu_time_s", cpu},
          {"real_time_factor_wall", wall > 0 ? sim / wall : 0.0},
          {"real_time_factor_cpu", cpu > 0 ? sim / cpu : 0.0},
          {"median_real_time_factor_wall", PercentileOr0(rtf_wall, 0.5)},
          {"median_real_time_factor_cpu", PercentileOr0(rtf_cpu, 0.5)}};
}

nlohmann::json AggregateCampaign(const std::vector<nlohmann::json>& runs) {
  nlohmann::json c;
  const double n = static_cast<double>(runs.size());
  int captured = 0, all_balloons = 0, complete = 0, coll = 0, breach = 0, net = 0, crash = 0;
  std::vector<double> times;
  std::map<std::string, std::pair<int, int>> by_speed;  // speed -> (runs in that phase, captures)
  double min_sep = 1e9;
  // Where the hanging ball met the vehicles: the grab's alignment, which sizes the gripper. A
  // contact with the basket's back wall or bottom came in through the mouth; any other part (the
  // rim, the lid, a rotor) is a miss that may knock the ball off its link.
  std::vector<double> off_axis;
  std::map<std::string, int> by_part;
  int contacts = 0, through_mouth = 0;
  for (const auto& r : runs) {
    for (const auto& k : r.at("ball").value("contacts", nlohmann::json::array())) {
      ++contacts;
      const std::string part = k.at("part").get<std::string>();
      ++by_part[part];
      through_mouth += part == "basket_back" || part == "basket_bottom";
      off_axis.push_back(k.at("off_axis_m").get<double>());
    }
    const bool cap = r.at("ball").at("captured").get<bool>();
    captured += cap;
    all_balloons += r.at("balloons").at("popped").get<int>() >= r.at("balloons").at("total").get<int>();
    const bool done = r.at("mission_complete").get<bool>();
    complete += done;
    if (done) times.push_back(r.at("sim_time_s").get<double>());
    coll += r.at("safety").at("uav_collisions").get<int>();
    breach += r.at("safety").at("geofence_breaches").get<int>();
    net += r.at("safety").at("net_contacts").get<int>();
    crash += r.at("safety").at("crashes").get<int>();
    if (r.at("safety").at("min_separation_m").get<double>() > 0)
      min_sep = std::min(min_sep, r.at("safety").at("min_separation_m").get<double>());
    // Capture by speed phase: a phase counts the runs whose ball was still free when it began.
    double phase_start = 0;
    for (const auto& seg : r.at("speed_schedule")) {
      const double until = seg.at(0).get<double>(), speed = seg.at(1).get<double>();
      char key[16];
      std::snprintf(key, sizeof key, "%.0f", speed);
      const double t_cap = cap ? r.at("ball").at("capture_time_s").get<double>() : 1e18;
      if (t_cap >= phase_start && phase_start < r.at("sim_time_s").get<double>()) {
        by_speed[key].first++;
        if (t_cap < until) by_speed[key].second++;
      }
      phase_start = until;
    }
  }
  c["runs"] = runs.size();
  c["ball_capture_rate"] = n > 0 ? captured / n : 0;
  c["all_balloons_rate"] = n > 0 ? all_balloons / n : 0;
  c["mission_success_rate"] = n > 0 ? complete / n : 0;
  c["median_mission_time_s"] = PercentileOr0(times, 0.5);
  c["p90_mission_time_s"] = PercentileOr0(times, 0.9);
  c["uav_collisions"] = coll;
  c["geofence_breaches"] = breach;
  c["net_contacts"] = net;
  c["crashes"] = crash;
  c["min_separation_m"] = min_sep < 1e8 ? min_sep : 0;
  nlohmann::json bs = nlohmann::json::object();
  for (const auto& [k, v] : by_speed)
    bs[k] = {{"runs", v.first}, {"ball_capture_rate", v.first ? static_cast<double>(v.second) / v.first : 0.0}};
  c["by_target_speed"] = bs;
  c["failure_taxonomy"] = FailureTaxonomy(runs);
  c["timing"] = CampaignTiming(runs);
  c["ball_contacts"] = {{"contacts", contacts},
                        {"through_mouth_rate", contacts ? static_cast<double>(through_mouth) / contacts : 0.0},
                        {"off_axis_p50_m", PercentileOr0(off_axis, 0.5)},
                        {"off_axis_p90_m", PercentileOr0(off_axis, 0.9)},
                        {"by_part", by_part}};
  return c;
}

std::string MissionRecordProblem(const nlohmann::json& record) {
  if (!record.is_object()) return "not a JSON object";
  try {
    record.at("index").get<int>();
    record.at("guidance").get<std::string>();
    record.at("ball").at("target_speed_at_capture_mps").get<double>();
    record.at("landed_in_zone").get<int>();
    AggregateCampaign({record});
  } catch (const nlohmann::json::exception& e) {
    return e.what();
  }
  return "";
}

std::string ProgressText(int done, int total, int captured, int done_here, double elapsed_s) {
  char buf[160];
  int n = std::snprintf(buf, sizeof buf, "%d of %d missions", done, total);
  if (done > 0)
    n += std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), ", ball captured %d (%.1f %%)", captured,
                       100.0 * captured / done);
  if (done_here > 0 && done < total) {
    const double left_s = elapsed_s / done_here * (total - done);
    if (left_s < 90)
      std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), ", about %.0f s left", left_s);
    else
      std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), ", about %.0f min left", left_s / 60);
  }
  return buf;
}

std::string CampaignText(const nlohmann::json& c, const std::string& out) {
  char buf[512];
  const auto pct = [&](const char* key) { return 100.0 * c.at(key).get<double>(); };
  std::snprintf(buf, sizeof buf,
                "campaign: %d missions: ball captured %.1f %%, all balloons %.1f %%, mission success %.1f %%\n"
                "  mission time median %.1f s, p90 %.1f s; knock-offs %d; collisions %d, geo-fence breaches %d, "
                "crashes %d\n  %s/campaign.html (and campaign.json, runs.csv, runs.jsonl)\n",
                c.at("runs").get<int>(), pct("ball_capture_rate"), pct("all_balloons_rate"),
                pct("mission_success_rate"), c.at("median_mission_time_s").get<double>(),
                c.at("p90_mission_time_s").get<double>(),
                c.at("failure_taxonomy").at("knock_offs").at("runs").get<int>(), c.at("uav_collisions").get<int>(),
                c.at("geofence_breaches").get<int>(), c.at("crashes").get<int>(), out.c_str());
  return buf;
}

}  // namespace interceptor
