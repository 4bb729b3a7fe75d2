// interceptor campaign: many missions, their statistics, and shards that merge.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "app/campaign_stats.h"
#include "app/commands.h"
#include "app/randomize.h"
#include "app/runner.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/scenario.h"
#include "core/stats.h"
#include "core/units.h"

namespace interceptor {

namespace {

struct CampaignOptions {
  int runs = 10;
  std::string scenario, perception = "oracle", guidance = "standoff", shard = "1/1", out = "campaign";
  bool randomize = false, keep_runs = false;
  long long seed = 1;
  int jobs = 1;
  double duration = -1;  // [s] each mission's, overriding the scenario's (<= 0: the scenario's)
};

nlohmann::json RunOne(const Scenario& base, const CampaignOptions& o, int index) {
  const std::uint64_t seed = static_cast<std::uint64_t>(o.seed) + static_cast<std::uint64_t>(index);
  Scenario s = o.randomize ? RandomizeScenario(base, seed) : base;
  s.seed = seed;
  if (o.duration > 0) s.duration = o.duration;
  RunOptions ro;
  ro.perception = ParsePerceptionMode(o.perception, "campaign");
  ParseGrabStrategy(o.guidance, ro.strategy);
  ro.report = false;  // a campaign's runs keep their data files; plots would cost more than the missions
  if (o.keep_runs) ro.out_dir = o.out + "/runs/" + std::to_string(index);
  nlohmann::json r = RunMission(s, ro);
  r["index"] = index;
  r["speed_schedule"] = nlohmann::json::array();
  for (const SpeedSegment& seg : s.target.speed_schedule) r["speed_schedule"].push_back({seg.until, seg.speed});
  return r;
}

void WriteOutputs(const std::string& out, const std::vector<nlohmann::json>& runs, const nlohmann::json& meta) {
  std::filesystem::create_directories(out);
  nlohmann::json c = AggregateCampaign(runs);
  for (auto& [k, v] : meta.items()) c[k] = v;
  std::ofstream(out + "/campaign.json") << c.dump(2) << "\n";
  std::ofstream csv(out + "/runs.csv");
  csv << "index,seed,guidance,captured,capture_time_s,speed_at_capture_mps,balloons_popped,balloons_total,"
         "landed_in_zone,mission_complete,sim_time_s,uav_collisions,geofence_breaches,net_contacts,crashes,min_separation_m,"
         "failures\n";
  for (const auto& r : runs) {
    const bool cap = r["ball"]["captured"].get<bool>();
    csv << r["index"].get<int>() << "," << r["seed"].get<std::uint64_t>() << "," << r["guidance"].get<std::string>()
        << "," << cap << "," << (cap ? r["ball"]["capture_time_s"].get<double>() : -1) << ","
        << r["ball"]["target_speed_at_capture_mps"].get<double>() << "," << r["balloons"]["popped"].get<int>() << ","
        << r["balloons"]["total"].get<int>() << "," << r["landed_in_zone"].get<int>() << ","
        << r["mission_complete"].get<bool>() << "," << r["sim_time_s"].get<double>() << ","
        << r["safety"]["uav_collisions"].get<int>() << "," << r["safety"]["geofence_breaches"].get<int>() << ","
        << r["safety"]["net_contacts"].get<int>() << "," << r["safety"]["crashes"].get<int>() << ","
        << r["safety"]["min_separation_m"].get<double>() << ",";
    std::string failures;
    for (const auto& f : r.value("failures", nlohmann::json::array())) {
      if (!failures.empty()) failures += ';';
      failures += f.get<std::string>();
    }
    csv << failures << "\n";
  }
  std::ofstream lines(out + "/runs.jsonl");
  for (const auto& r : runs) lines << r.dump() << "\n";
  std::cout << c.dump(2) << "\n";
}

void RunCampaign(const CampaignOptions& o) {
  int k = 1, n = 1;
  if (std::sscanf(o.shard.c_str(), "%d/%d", &k, &n) != 2 || n < 1 || k < 1 || k > n)
    throw InputError("campaign: --shard must be K/N with 1 <= K <= N");
  const Scenario base = o.scenario.empty() ? LoadDefaultScenario() : LoadScenarioFromFile(o.scenario);
  const auto wall0 = std::chrono::steady_clock::now();
  GrabStrategy g;
  if (!ParseGrabStrategy(o.guidance, g)) throw InputError("campaign: --guidance must be pursuit or standoff");
  std::vector<int> mine;
  for (int i = 0; i < o.runs; ++i)
    if (i % n == k - 1) mine.push_back(i);
  std::filesystem::create_directories(o.out);
  // Parallel processes: each job runs every J-th of this shard's missions into its own file.
  const int jobs = std::max(1, std::min(o.jobs, static_cast<int>(mine.size())));
  std::vector<pid_t> pids;
  for (int j = 0; j < jobs; ++j) {
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      std::ofstream f(o.out + "/.job" + std::to_string(j) + ".jsonl");
      for (size_t m = static_cast<size_t>(j); m < mine.size(); m += static_cast<size_t>(jobs)) {
        try {
          f << RunOne(base, o, mine[m]).dump() << "\n" << std::flush;
        } catch (const std::exception& e) {
          std::fprintf(stderr, "run %d failed: %s\n", mine[m], e.what());
          _exit(1);
        }
      }
      _exit(0);
    }
    pids.push_back(pid);
  }
  bool ok = true;
  for (pid_t pid : pids) {
    int status = 0;
    waitpid(pid, &status, 0);
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  std::vector<nlohmann::json> runs;
  for (int j = 0; j < jobs; ++j) {
    std::ifstream f(o.out + "/.job" + std::to_string(j) + ".jsonl");
    for (std::string line; std::getline(f, line);)
      if (!line.empty()) runs.push_back(nlohmann::json::parse(line));
    std::filesystem::remove(o.out + "/.job" + std::to_string(j) + ".jsonl");
  }
  if (!ok) throw std::runtime_error("a campaign job failed");
  std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  // The whole campaign's elapsed time, and the CPU time of its jobs (waited for above).
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);
  const auto seconds = [](const timeval& tv) {
    return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
  };
  const nlohmann::json elapsed = {
      {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()},
      {"jobs_cpu_s", seconds(children.ru_utime) + seconds(children.ru_stime)},
      {"jobs", jobs}};
  WriteOutputs(o.out, runs,
               {{"elapsed", elapsed},
                {"guidance", o.guidance},
                {"perception", o.perception},
                {"randomize", o.randomize},
                {"seed", o.seed},
                {"shard", o.shard},
                {"scenario", base.name},
                {"duration_s", o.duration > 0 ? o.duration : base.duration}});
}

void Merge(const std::vector<std::string>& dirs, const std::string& out) {
  std::vector<nlohmann::json> runs;
  nlohmann::json meta;
  for (const std::string& d : dirs) {
    std::ifstream f(d + "/runs.jsonl");
    if (!f) throw InputError(d + "/runs.jsonl: cannot open (is it a campaign folder?)");
    for (std::string line; std::getline(f, line);)
      if (!line.empty()) runs.push_back(nlohmann::json::parse(line));
    std::ifstream cj(d + "/campaign.json");
    if (cj) {
      const nlohmann::json c = nlohmann::json::parse(cj);
      for (const char* key : {"guidance", "perception", "randomize", "seed", "scenario", "duration_s"})
        if (c.contains(key)) meta[key] = c[key];
    }
  }
  std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  meta["merged_from"] = dirs;
  WriteOutputs(out, runs, meta);
}

}  // namespace

void RegisterCampaignCommands(CLI::App& app) {
  auto o = std::make_shared<CampaignOptions>();
  CLI::App* c = app.add_subcommand("campaign", "Run many missions and write campaign.json and runs.csv");
  c->add_option("--runs", o->runs, "number of missions")->capture_default_str()->check(CLI::Range(1, 100000));
  c->add_option("--scenario", o->scenario, "base scenario (default: the embedded challenge1)");
  c->add_flag("--randomize", o->randomize, "draw each mission's scenario around the base one from its seed");
  c->add_option("--seed", o->seed, "seed of mission 0 (mission i uses seed + i)")->capture_default_str();
  c->add_option("--perception", o->perception, "camera or oracle")->capture_default_str();
  c->add_option("--guidance", o->guidance, "pursuit (the paper's Algorithm 2) or standoff (ours)")
      ->capture_default_str();
  c->add_option("--duration", o->duration, "override each mission's duration [s] (the landing reserve stays)");
  c->add_option("--jobs", o->jobs, "parallel processes")->capture_default_str()->check(CLI::Range(1, 256));
  c->add_option("--shard", o->shard, "run only shard K of N (K/N), for job arrays")->capture_default_str();
  c->add_option("--out", o->out, "campaign folder")->capture_default_str();
  c->add_flag("--keep-runs", o->keep_runs, "keep every mission's run folder under OUT/runs/");
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>("campaign-merged");
  CLI::App* m = c->add_subcommand("merge", "Join campaign shards into one campaign");
  m->add_option("dirs", *dirs, "shard folders")->required();
  m->add_option("--out", *merge_out, "merged campaign folder")->capture_default_str();
  m->callback([dirs, merge_out] { Merge(*dirs, *merge_out); });
  c->callback([o, c] {
    if (c->got_subcommand("merge")) return;
    RunCampaign(*o);
  });
}

}  // namespace interceptor
