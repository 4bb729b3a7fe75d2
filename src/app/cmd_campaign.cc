// interceptor campaign: many missions, their statistics, and shards that merge.
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "app/campaign_report.h"
#include "app/campaign_stats.h"
#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/randomize.h"
#include "app/report.h"
#include "app/runner.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/rng.h"
#include "core/scenario.h"
#include "core/stats.h"
#include "core/units.h"

namespace interceptor {

namespace {

struct CampaignOptions {
  int runs = 10;
  std::string scenario, perception = "oracle", guidance = "standoff", shard = "1/1", out = "campaign";
  std::string vehicles = "native";
  bool randomize = false, keep_runs = false;
  long long seed = 1;
  int jobs = 1;
  double duration = -1;  // [s] each mission's, overriding the scenario's (<= 0: the scenario's)
  bool resume = false;   // keep the finished missions already in `out`
  bool json = false;     // campaign.json on stdout; otherwise progress on stderr and a summary
};

// Mission i of a campaign flies seed + i.
std::uint64_t MissionSeed(const CampaignOptions& o, int index) {
  return static_cast<std::uint64_t>(o.seed) + static_cast<std::uint64_t>(index);
}

nlohmann::json RunOne(const Scenario& base, const CampaignOptions& o, int index) {
  const std::uint64_t seed = MissionSeed(o, index);
  Scenario s = o.randomize ? RandomizeScenario(base, seed) : base;
  s.seed = seed;
  if (o.duration > 0) s.duration = o.duration;
  RunOptions ro;
  ro.perception = ParsePerceptionMode(o.perception, "campaign");
  ParseGrabStrategy(o.guidance, ro.strategy);
  ro.vehicles = ParseInProcessVehicleLinkKind(o.vehicles, "campaign");
  ro.report = false;  // a campaign's runs keep their data files; plots would cost more than the missions
  if (o.keep_runs) ro.out_dir = o.out + "/runs/" + std::to_string(index);
  nlohmann::json r = RunMission(s, ro);
  // A failed mission's kept folder gets its report (from its files: the path fits are the
  // agents' and gone with them), which campaign.html links to.
  if (o.keep_runs && !r.value("mission_complete", false)) WriteRunReport(ro.out_dir, s, {});
  r["index"] = index;
  r["path_shape"] = ToString(s.target.path.shape);
  r["speed_schedule"] = nlohmann::json::array();
  for (const SpeedSegment& seg : s.target.speed_schedule) r["speed_schedule"].push_back({seg.until, seg.speed});
  return r;
}

// campaign.json (the aggregate of `runs`, `meta`, and the failed missions, when any), runs.csv
// and runs.jsonl.
void WriteOutputs(const std::string& out, const std::vector<nlohmann::json>& runs, const nlohmann::json& meta,
                  bool as_json, const std::vector<nlohmann::json>& failed = {}) {
  std::filesystem::create_directories(out);
  nlohmann::json c = AggregateCampaign(runs);
  for (auto& [k, v] : meta.items()) c[k] = v;
  if (!failed.empty()) c["failed_missions"] = failed;
  ReplaceFile(out + "/campaign.json", c.dump(2) + "\n");
  std::ostringstream csv;
  csv << "index,seed,guidance,captured,capture_time_s,speed_at_capture_mps,balloons_popped,balloons_total,"
         "landed_in_zone,mission_complete,sim_time_s,uav_collisions,geofence_breaches,net_contacts,crashes,min_separation_m,"
         "failures\n";
  for (const auto& r : runs) {
    const bool cap = r.at("ball").at("captured").get<bool>();
    csv << r.at("index").get<int>() << "," << r.at("seed").get<std::uint64_t>() << ","
        << r.at("guidance").get<std::string>() << "," << cap << ","
        << (cap ? r.at("ball").at("capture_time_s").get<double>() : -1) << ","
        << r.at("ball").at("target_speed_at_capture_mps").get<double>() << ","
        << r.at("balloons").at("popped").get<int>() << "," << r.at("balloons").at("total").get<int>() << ","
        << r.at("landed_in_zone").get<int>() << "," << r.at("mission_complete").get<bool>() << ","
        << r.at("sim_time_s").get<double>() << "," << r.at("safety").at("uav_collisions").get<int>() << ","
        << r.at("safety").at("geofence_breaches").get<int>() << "," << r.at("safety").at("net_contacts").get<int>()
        << "," << r.at("safety").at("crashes").get<int>() << "," << r.at("safety").at("min_separation_m").get<double>()
        << ",";
    std::string failures;
    for (const auto& f : r.value("failures", nlohmann::json::array())) {
      if (!failures.empty()) failures += ';';
      failures += f.get<std::string>();
    }
    csv << failures << "\n";
  }
  ReplaceFile(out + "/runs.csv", csv.str());
  std::string lines;
  for (const auto& r : runs) lines += r.dump() + "\n";
  ReplaceFile(out + "/runs.jsonl", lines);
  WriteCampaignReport(out, c, runs);
  if (as_json)
    std::cout << c.dump(2) << "\n";
  else
    std::cout << CampaignText(c, out);
}

// FNV-1a (64 bits) of bytes, carried on from `h`: the same on every machine and build.
std::uint64_t Fnv1a(const char* data, std::size_t n, std::uint64_t h = 1469598103934665603ULL) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ULL;
  return h;
}

std::string Hex(std::uint64_t h) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// What makes two campaign folders parts of one campaign: the binary that flew them (a hash of
// its executable) and every option that changes a mission, with the shard, the scenario file and
// --keep-runs (what a resume needs). --jobs and --out are not part of it.
nlohmann::json Identity(const CampaignOptions& o, const Scenario& base) {
  std::ifstream exe("/proc/self/exe", std::ios::binary);
  std::uint64_t h = Fnv1a(nullptr, 0);
  char buf[1 << 16];
  while (exe.read(buf, sizeof buf) || exe.gcount() > 0) {
    h = Fnv1a(buf, static_cast<std::size_t>(exe.gcount()), h);
    if (!exe) break;
  }
  const std::string yaml = ScenarioToYaml(base);
  nlohmann::json identity = {{"binary", Hex(h)},
                             {"options",
                              {{"runs", o.runs},
                               {"seed", o.seed},
                               {"randomize", o.randomize},
                               {"perception", o.perception},
                               {"guidance", o.guidance},
                               {"duration_s", o.duration},
                               {"scenario", base.name},
                               {"scenario_hash", Hex(Fnv1a(yaml.data(), yaml.size()))},
                               {"shard", o.shard},
                               {"scenario_file", o.scenario},
                               {"keep_runs", o.keep_runs}}}};
  // Named only when not native, so that a native campaign's identity reads as it always did.
  if (o.vehicles != "native") identity["options"]["vehicles"] = o.vehicles;
  return identity;
}

// The hidden files in `out` that hold finished missions: .done.jsonl and the workers' .jobN.jsonl.
std::vector<std::filesystem::path> MissionFiles(const std::string& out) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (name == ".done.jsonl" || (name.rfind(".job", 0) == 0 && e.path().extension() == ".jsonl"))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The finished missions those files record, each index once. A job file's last line, cut short
// by a kill, does not parse (or lacks keys) and is dropped: that mission runs again. A mission that failed
// ({"index", "seed", "failed": why}) goes to `failed` and is not kept: a resume flies it again.
std::vector<nlohmann::json> ReadFinished(const std::vector<std::filesystem::path>& files,
                                         std::vector<nlohmann::json>* failed) {
  std::vector<nlohmann::json> runs;
  std::set<int> seen;
  for (const auto& f : files) {
    std::ifstream in(f);
    for (std::string line; std::getline(in, line);) {
      nlohmann::json r = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
      if (r.is_discarded() || !r.is_object() || !r.contains("index") || !r["index"].is_number_integer()) continue;
      if (r.contains("failed")) {
        if (failed) failed->push_back(std::move(r));
        continue;
      }
      if (!MissionRecordProblem(r).empty()) continue;  // not whole: flown again
      if (seen.insert(r["index"].get<int>()).second) runs.push_back(std::move(r));
    }
  }
  return runs;
}

// The records already on disk in `out`, the finished missions of earlier attempts, gathered
// into .done.jsonl (written whole before the job files go).
std::vector<nlohmann::json> CollectFinished(const std::string& out, std::vector<nlohmann::json>* failed = nullptr) {
  const std::vector<std::filesystem::path> files = MissionFiles(out);
  std::vector<nlohmann::json> runs = ReadFinished(files, failed);
  std::string done;
  for (const auto& r : runs) done += r.dump() + "\n";
  ReplaceFile(out + "/.done.jsonl", done);
  for (const auto& f : files)
    if (f.filename() != ".done.jsonl") std::filesystem::remove(f);
  return runs;
}

// A new campaign into `out` starts afresh, unless `out` holds the finished missions of one that
// did not end (killed, interrupted, or with failed missions): those are never thrown away
// unasked. Tested by CampaignResume.AfterAKill9TheFinishedMissionsAreKeptAndTheRestRun.
void RefuseToDropFinished(const std::string& out) {
  const size_t n = ReadFinished(MissionFiles(out), nullptr).size();
  if (n == 0) return;
  throw InputError("campaign: " + out + " holds " + std::to_string(n) +
                   " finished missions of a campaign that did not end: `interceptor campaign --resume " + out +
                   "` goes on with them; remove the folder to start over");
}

// The missions the workers have finished so far, and how many of them kept the ball (read from
// their job files, which get a line per mission).
std::pair<int, int> FinishedSoFar(const std::string& out, int jobs) {
  int done = 0, captured = 0;
  for (int j = 0; j < jobs; ++j) {
    std::ifstream in(out + "/.job" + std::to_string(j) + ".jsonl");
    for (std::string line; std::getline(in, line);) {
      const nlohmann::json r = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
      if (r.is_discarded()) continue;  // half a line, still being written
      ++done;
      captured += r.contains("ball") && r["ball"].value("captured", false);
    }
  }
  return {done, captured};
}

// Waits for every worker, saying on stderr how far the campaign is (a line redrawn on a terminal,
// one every 30 s otherwise; nothing with --json). Returns, per worker, why it ended abnormally.
std::vector<std::string> WaitForJobs(const CampaignOptions& o, const std::vector<pid_t>& pids, int todo, int total) {
  const bool tty = isatty(fileno(stderr));
  const double every_s = tty ? 1.0 : 30.0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const int before = total - todo;  // found finished (a resume), not flown here
  std::vector<std::string> ended(pids.size());
  std::vector<bool> alive(pids.size(), true);
  double last_print = 0;
  const auto report = [&](bool last) {
    const auto [done, captured] = FinishedSoFar(o.out, static_cast<int>(pids.size()));
    const std::string text = ProgressText(before + done, total, captured, done, elapsed());
    std::fprintf(stderr, tty ? "\rcampaign: %s   %s" : "campaign: %s\n%s", text.c_str(), tty && last ? "\n" : "");
  };
  for (std::size_t running = pids.size(); running > 0;) {
    for (std::size_t j = 0; j < pids.size(); ++j) {
      int status = 0;
      if (!alive[j] || waitpid(pids[j], &status, WNOHANG) != pids[j]) continue;
      alive[j] = false, --running;
      if (WIFSIGNALED(status))
        ended[j] = "its worker process was killed (signal " + std::to_string(WTERMSIG(status)) + ")";
      if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
        ended[j] = "its worker process exited with " + std::to_string(WEXITSTATUS(status));
    }
    if (!o.json && running > 0 && elapsed() - last_print >= every_s) last_print = elapsed(), report(false);
    if (running > 0) usleep(100000);
  }
  if (!o.json) report(true);
  return ended;
}

// Each of `jobs` processes runs every jobs-th mission of `todo` into its own file; a worker dies
// with the campaign (PR_SET_PDEATHSIG), so a killed campaign leaves no mission running. A mission
// that throws is recorded as failed and its worker goes on. Returns, per worker, why it ended
// abnormally (empty: it finished).
std::vector<std::string> RunJobs(const Scenario& base, const CampaignOptions& o, const std::vector<int>& todo, int jobs,
                                 int total) {
  std::vector<pid_t> pids;
  const pid_t parent = getpid();
  for (int j = 0; j < jobs; ++j) {
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(1);  // the campaign died before the line above
      try {
        OutFile f(o.out + "/.job" + std::to_string(j) + ".jsonl", OutFile::Mode::kTruncate);
        for (size_t m = static_cast<size_t>(j); m < todo.size(); m += static_cast<size_t>(jobs)) {
          nlohmann::json line;
          try {
            line = RunOne(base, o, todo[m]);
          } catch (const std::exception& e) {
            std::fprintf(stderr, "campaign: mission %d failed: %s\n", todo[m], e.what());
            line = {{"index", todo[m]}, {"seed", MissionSeed(o, todo[m])}, {"failed", e.what()}};
          }
          f.Write(line.dump() + "\n");
          f.Flush();  // a finished mission is on disk before the next begins
        }
        f.Close();
      } catch (const IoError& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        _exit(1);
      }
      _exit(0);
    }
    pids.push_back(pid);
  }
  return WaitForJobs(o, pids, static_cast<int>(todo.size()), total);
}

// The missions of `todo` that a worker which ended abnormally did not record, as failures.
void AddUnrecorded(const CampaignOptions& o, const std::vector<int>& todo, const std::vector<std::string>& ended,
                   const std::set<int>& recorded, std::vector<nlohmann::json>& failed) {
  for (size_t m = 0; m < todo.size(); ++m) {
    const std::string& why = ended[m % ended.size()];
    if (!why.empty() && !recorded.count(todo[m]))
      failed.push_back({{"index", todo[m]}, {"seed", MissionSeed(o, todo[m])}, {"failed", why}});
  }
}

Scenario BaseScenario(const CampaignOptions& o) {
  return o.scenario.empty() ? LoadDefaultScenario() : LoadScenarioFromFile(o.scenario);
}

void RunCampaign(const CampaignOptions& o) {
  int k = 1, n = 1;
  if (std::sscanf(o.shard.c_str(), "%d/%d", &k, &n) != 2 || n < 1 || k < 1 || k > n)
    throw InputError("campaign: --shard must be K/N with 1 <= K <= N");
  const Scenario base = BaseScenario(o);
  Scenario timed = base;
  if (o.duration > 0) timed.duration = o.duration;
  CheckDurationLeavesWork(timed, "campaign");
  const auto wall0 = std::chrono::steady_clock::now();
  GrabStrategy g;
  if (!ParseGrabStrategy(o.guidance, g)) throw InputError("campaign: --guidance must be pursuit or standoff");
  ParseInProcessVehicleLinkKind(o.vehicles, "campaign");
  ParsePerceptionMode(o.perception, "campaign");
  std::vector<int> mine;
  for (int i = 0; i < o.runs; ++i)
    if (i % n == k - 1) mine.push_back(i);
  std::filesystem::create_directories(o.out);
  const nlohmann::json identity = Identity(o, base);
  const std::string id_path = o.out + "/.campaign-options.json";
  std::vector<nlohmann::json> runs;
  if (o.resume) {
    runs = CollectFinished(o.out);
  } else {
    RefuseToDropFinished(o.out);
    for (const auto& e : std::filesystem::directory_iterator(o.out))
      if (e.path().extension() == ".jsonl" && e.path().filename().string()[0] == '.') std::filesystem::remove(e.path());
    WriteFile(id_path, identity.dump(2) + "\n");
  }
  std::set<int> finished;
  for (const auto& r : runs) finished.insert(r["index"].get<int>());
  std::vector<int> todo;
  for (int i : mine)
    if (!finished.count(i)) todo.push_back(i);
  const int jobs = std::max(1, std::min(o.jobs, static_cast<int>(todo.size())));
  const std::vector<std::string> ended =
      todo.empty() ? std::vector<std::string>() : RunJobs(base, o, todo, jobs, static_cast<int>(mine.size()));
  std::vector<nlohmann::json> failed;
  for (auto& r : CollectFinished(o.out, &failed))
    if (!finished.count(r["index"].get<int>())) runs.push_back(std::move(r));
  std::set<int> recorded;
  for (const auto& r : runs) recorded.insert(r["index"].get<int>());
  for (const auto& f : failed) recorded.insert(f["index"].get<int>());
  if (!ended.empty()) AddUnrecorded(o, todo, ended, recorded, failed);
  std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  std::sort(failed.begin(), failed.end(), [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  // The whole campaign's elapsed time, and the CPU time of its jobs (waited for above).
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);
  const auto seconds = [](const timeval& tv) {
    return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
  };
  const nlohmann::json elapsed = {
      {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()},
      {"jobs_cpu_s", seconds(children.ru_utime) + seconds(children.ru_stime)},
      {"jobs", jobs},
      {"resumed_with_finished", o.resume ? static_cast<int>(finished.size()) : 0}};
  WriteOutputs(o.out, runs,
               {{"elapsed", elapsed},
                {"identity", identity},
                {"guidance", o.guidance},
                {"vehicles", o.vehicles},
                {"perception", o.perception},
                {"randomize", o.randomize},
                {"seed", o.seed},
                {"shard", o.shard},
                {"scenario", base.name},
                {"duration_s", o.duration > 0 ? o.duration : base.duration}},
               o.json, failed);
  if (failed.empty()) {
    std::filesystem::remove(o.out + "/.done.jsonl");
    return;
  }
  // The finished missions stay in .done.jsonl: a resume flies only the failed ones.
  std::fprintf(
      stderr,
      "campaign: %zu of %zu missions failed (campaign.json: failed_missions); the %zu finished are in %s/runs.jsonl; campaign --resume %s flies the failed ones again\n",
      failed.size(), mine.size(), runs.size(), o.out.c_str(), o.out.c_str());
  std::exit(1);
}

// A killed campaign's folder: its options as it saved them, and the same binary.
void ResumeCampaign(const std::string& dir, int jobs, bool as_json) {
  std::ifstream in(dir + "/.campaign-options.json");
  if (!in) throw InputError(dir + "/.campaign-options.json: cannot open (not a campaign folder)");
  const nlohmann::json saved = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  CampaignOptions o;
  nlohmann::json so, binary;
  try {
    so = saved.at("options");
    binary = saved.at("binary");
    o.runs = so.at("runs").get<int>();
    o.seed = so.at("seed").get<long long>();
    o.randomize = so.at("randomize").get<bool>();
    o.perception = so.at("perception").get<std::string>();
    o.guidance = so.at("guidance").get<std::string>();
    o.duration = so.at("duration_s").get<double>();
    o.shard = so.at("shard").get<std::string>();
    o.scenario = so.at("scenario_file").get<std::string>();
    o.keep_runs = so.at("keep_runs").get<bool>();
    o.vehicles = so.value("vehicles", "native");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(dir + "/.campaign-options.json: not a campaign's options: " + e.what());
  }
  o.out = dir;
  o.jobs = jobs;
  o.json = as_json;
  o.resume = true;
  const nlohmann::json now = Identity(o, BaseScenario(o));
  if (now.at("binary") != binary)
    throw InputError("campaign --resume " + dir + ": started by another binary (" + binary.dump() + ", this one is " +
                     now.at("binary").dump() + ")");
  if (now.at("options") != so)
    throw InputError("campaign --resume " + dir + ": its scenario file changed since the campaign began");
  RunCampaign(o);
}

// Shards of one campaign: the same binary and options (the shard aside). Folders from before
// campaigns recorded them carry no identity and are taken as they are.
void CheckSameCampaign(const std::string& first_dir, const nlohmann::json& first, const std::string& dir,
                       const nlohmann::json& c) {
  if (first.is_null() || !first.contains("identity") || !c.contains("identity")) return;
  const nlohmann::json &a = first.at("identity"), &b = c.at("identity");
  const nlohmann::json none;
  const auto field = [&](const nlohmann::json& id, const char* key) -> const nlohmann::json& {
    return id.is_object() && id.contains(key) ? id.at(key) : none;
  };
  if (field(a, "binary") != field(b, "binary"))
    throw InputError("campaign merge: " + dir + " was flown by another binary than " + first_dir + " (" +
                     field(b, "binary").dump() + " vs " + field(a, "binary").dump() + ")");
  const nlohmann::json &ao = field(a, "options"), &bo = field(b, "options");
  if (!ao.is_object()) return;
  for (const auto& [key, value] : ao.items()) {
    if (key == "shard" || key == "keep_runs") continue;
    const nlohmann::json& theirs = field(bo, key.c_str());
    if (theirs != value)
      throw InputError("campaign merge: " + dir + " has " + key + " = " +
                       (theirs.is_null() ? "nothing" : theirs.dump()) + ", " + first_dir + " has " + value.dump());
  }
}

// A shard's runs.jsonl, every line a mission record (MissionRecordProblem, with an integer index
// and seed): anything else is refused with the file, the line and what is wrong.
std::vector<nlohmann::json> ReadShardRuns(const std::string& dir) {
  const std::string path = dir + "/runs.jsonl";
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path + ": " + (std::filesystem::exists(path) ? "not a file" : "cannot open") + " (is " + dir +
                     " a campaign folder?)");
  std::ifstream f(path);
  std::vector<nlohmann::json> runs;
  int n = 0;
  for (std::string line; std::getline(f, line);) {
    ++n;
    if (line.empty()) continue;
    nlohmann::json r = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (r.is_discarded()) throw InputError(path + ":" + std::to_string(n) + ": not a mission record: not JSON");
    if (const std::string why = MissionRecordProblem(r); !why.empty())
      throw InputError(path + ":" + std::to_string(n) + ": not a mission record: " + why);
    if (!r.at("index").is_number_integer() || !r.at("seed").is_number_integer())
      throw InputError(path + ":" + std::to_string(n) + ": not a mission record: index and seed must be integers");
    runs.push_back(std::move(r));
  }
  return runs;
}

void Merge(const std::vector<std::string>& dirs, const std::string& out, bool as_json) {
  std::error_code ec;
  for (const std::string& d : dirs)
    if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(out, d, ec))
      throw InputError("campaign merge: --out " + out + " is one of the shards it reads");
  std::vector<nlohmann::json> runs;
  nlohmann::json meta, first;
  for (const std::string& d : dirs) {
    for (auto& r : ReadShardRuns(d)) runs.push_back(std::move(r));
    const std::string cj_path = d + "/campaign.json";
    std::ifstream cj(cj_path);
    if (!cj) throw InputError(cj_path + ": cannot open (an unfinished shard? campaign --resume " + d + ")");
    const nlohmann::json c = nlohmann::json::parse(cj, nullptr, /*allow_exceptions=*/false);
    if (c.is_discarded() || !c.is_object()) throw InputError(cj_path + ": not a campaign summary");
    if (c.contains("failed_missions"))
      throw InputError("campaign merge: " + d + " has " + std::to_string(c.at("failed_missions").size()) +
                       " failed missions: campaign --resume " + d + " first");
    for (const char* key : {"guidance", "vehicles", "perception", "randomize", "seed", "scenario", "duration_s"})
      if (c.contains(key)) meta[key] = c.at(key);
    CheckSameCampaign(dirs.front(), first, d, c);
    if (d == dirs.front()) first = c;
  }
  std::set<int> indices;
  for (const auto& r : runs)
    if (!indices.insert(r["index"].get<int>()).second)
      throw InputError("campaign merge: mission " + std::to_string(r["index"].get<int>()) +
                       " is in more than one shard (the same shard given twice?)");
  std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  meta["merged_from"] = dirs;
  WriteOutputs(out, runs, meta, as_json);
}

}  // namespace

void RegisterCampaignCommands(CLI::App& app) {
  auto o = std::make_shared<CampaignOptions>();
  CLI::App* c = app.add_subcommand("campaign", "Run many missions and write campaign.json and runs.csv");
  c->add_option("--runs", o->runs, "number of missions")->capture_default_str()->check(CLI::Range(1, 100000));
  c->add_option("--scenario", o->scenario, "base scenario (default: the embedded challenge1)");
  c->add_flag("--randomize", o->randomize, "draw each mission's scenario around the base one from its seed");
  c->add_option("--seed", o->seed, "seed of mission 0 (mission i uses seed + i)")
      ->capture_default_str()
      ->check(SeedCheck());
  c->add_option("--perception", o->perception, "camera or oracle")->capture_default_str();
  c->add_option("--guidance", o->guidance, "pursuit (the paper's Algorithm 2) or standoff (ours)")
      ->capture_default_str();
  c->add_option("--duration", o->duration, "override each mission's duration [s] (the landing reserve stays)")
      ->check(DurationCheck());
  c->add_option("--vehicles", o->vehicles, "native, mavlink-px4 or mavlink-ardupilot (see run --help)")
      ->capture_default_str();
  c->add_option("--jobs", o->jobs, "parallel processes")->capture_default_str()->check(CLI::Range(1, 256));
  c->add_option("--shard", o->shard, "run only shard K of N (K/N), for job arrays")->capture_default_str();
  c->add_option("--out", o->out, "campaign folder")->capture_default_str();
  c->add_flag("--keep-runs", o->keep_runs, "keep every mission's run folder under OUT/runs/");
  c->add_flag("--json", o->json, "print campaign.json on stdout (otherwise: progress on stderr, a summary at the end)");
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>("campaign-merged");
  CLI::App* m = c->add_subcommand("merge", "Join campaign shards into one campaign");
  m->add_option("dirs", *dirs, "shard folders")->required();
  m->add_option("--out", *merge_out, "merged campaign folder")->capture_default_str();
  auto merge_json = std::make_shared<bool>(false);
  m->add_flag("--json", *merge_json, "print the merged campaign.json on stdout");
  m->callback([dirs, merge_out, merge_json] { Merge(*dirs, *merge_out, *merge_json); });
  auto resume = std::make_shared<std::string>();
  c->add_option("--resume", *resume,
                "continue the killed campaign in this folder, with its own options: finished missions are kept")
      ->check(CLI::ExistingDirectory);
  c->callback([o, c, resume] {
    if (c->got_subcommand("merge")) return;
    if (!resume->empty())
      ResumeCampaign(*resume, o->jobs, o->json);
    else
      RunCampaign(*o);
  });
}

}  // namespace interceptor
