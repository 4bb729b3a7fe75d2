// campaign --resume after a real kill -9, and campaign merge's refusals, against the binary.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
const std::string kBin = INTERCEPTOR_BIN;

// Short missions: the 100 s duration's time fail-safe sends everyone home at 10 s.
std::vector<std::string> CampaignArgs(const std::string& out, int runs, const std::string& extra = "") {
  std::vector<std::string> a = {
      kBin, "campaign", "--runs", std::to_string(runs), "--duration", "100", "--randomize", "--seed", "40", "--jobs",
      "2",  "--out",    out};
  if (!extra.empty()) a.push_back(extra);
  return a;
}

pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    if (!freopen("/dev/null", "w", stdout)) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int RunToEnd(const std::vector<std::string>& args) {
  const pid_t pid = Spawn(args);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Complete lines in the folder's job files.
int FinishedLines(const std::string& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().rfind(".job", 0) != 0) continue;
    std::ifstream in(e.path());
    for (std::string line; std::getline(in, line);) n += !line.empty();
  }
  return n;
}

std::vector<nlohmann::json> Records(const std::string& dir) {
  std::vector<nlohmann::json> out;
  std::ifstream in(dir + "/runs.jsonl");
  for (std::string line; std::getline(in, line);) {
    nlohmann::json r = nlohmann::json::parse(line);
    for (const char* k : {"wall_time_s", "real_time_factor", "cpu_time_s", "real_time_factor_cpu"}) r.erase(k);
    out.push_back(r);
  }
  return out;
}

TEST(CampaignResume, AfterAKill9TheFinishedMissionsAreKeptAndTheRestRun) {
  const std::string root = (fs::temp_directory_path() / "interceptor_resume").string();
  fs::remove_all(root);
  const std::string killed = root + "/killed", whole = root + "/whole";
  // GIVEN a campaign killed with SIGKILL once two missions are on disk ...
  const pid_t pid = Spawn(CampaignArgs(killed, 10));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (FinishedLines(killed) < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const int on_disk = FinishedLines(killed);
  ASSERT_GE(on_disk, 2);
  // The workers died with it: nothing more is written.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(FinishedLines(killed), on_disk);
  ASSERT_LT(on_disk, 10) << "the campaign ended before the kill";
  // ... which a new campaign into the same folder refuses to throw away
  EXPECT_EQ(RunToEnd(CampaignArgs(killed, 10)), 2);
  EXPECT_EQ(FinishedLines(killed), on_disk);
  // ... and a mission's record cut off half-way, as a kill in the middle of a write leaves it
  std::ofstream(killed + "/.job1.jsonl", std::ios::app) << "{\"ball\":{\"captured\":tr";
  // WHEN it resumes
  ASSERT_EQ(RunToEnd({kBin, "campaign", "--resume", killed, "--jobs", "2"}), 0);
  // THEN the campaign is the uninterrupted one's, record for record, and the finished missions
  // were not flown again
  ASSERT_EQ(RunToEnd(CampaignArgs(whole, 10)), 0);
  const auto a = Records(killed), b = Records(whole);
  ASSERT_EQ(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "mission " << i;
  std::ifstream cj(killed + "/campaign.json");
  const nlohmann::json c = nlohmann::json::parse(cj);
  EXPECT_GE(c["elapsed"]["resumed_with_finished"].get<int>(), on_disk - 1);  // all but the cut one, at least
  fs::remove_all(root);
}

// The worker processes of a campaign (its children), by pid.
std::vector<pid_t> Children(pid_t parent) {
  std::ifstream in("/proc/" + std::to_string(parent) + "/task/" + std::to_string(parent) + "/children");
  std::vector<pid_t> out;
  for (pid_t p = 0; in >> p;) out.push_back(p);
  return out;
}

TEST(CampaignFailure, AWorkerKilledCostsOnlyItsMissionsAndResumeFliesThem) {
  const std::string root = (fs::temp_directory_path() / "interceptor_failure").string();
  fs::remove_all(root);
  const std::string dir = root + "/c";
  // GIVEN a campaign one of whose two workers is killed once two missions are on disk
  const pid_t pid = Spawn(CampaignArgs(dir, 10));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (FinishedLines(dir) < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::vector<pid_t> workers = Children(pid);
  ASSERT_EQ(workers.size(), 2u) << "the campaign ended before the kill";
  ASSERT_EQ(kill(workers[0], SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  // THEN the campaign ends with status 1, its finished missions in runs.jsonl and the rest of
  // the killed worker's listed as failed, with why
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const auto finished = Records(dir);
  std::ifstream cj(dir + "/campaign.json");
  ASSERT_TRUE(cj.good());
  const nlohmann::json c = nlohmann::json::parse(cj);
  ASSERT_TRUE(c.contains("failed_missions")) << c.dump(1).substr(0, 500);
  const auto& failed = c["failed_missions"];
  EXPECT_GE(finished.size(), 2u);
  EXPECT_EQ(finished.size() + failed.size(), 10u);
  for (const auto& f : failed) {
    EXPECT_NE(f["failed"].get<std::string>().find("signal 9"), std::string::npos) << f.dump();
    EXPECT_EQ(f["seed"].get<int>(), 40 + f["index"].get<int>());
  }
  // AND a resume flies only those, to the whole campaign
  ASSERT_EQ(RunToEnd({kBin, "campaign", "--resume", dir, "--jobs", "2"}), 0);
  EXPECT_EQ(Records(dir).size(), 10u);
  std::ifstream cj2(dir + "/campaign.json");
  const nlohmann::json c2 = nlohmann::json::parse(cj2);
  EXPECT_FALSE(c2.contains("failed_missions"));
  EXPECT_EQ(c2["elapsed"]["resumed_with_finished"].get<size_t>(), finished.size());
  fs::remove_all(root);
}

TEST(CampaignMerge, RefusesShardsOfOtherOptionsAndTheSameShardTwice) {
  const std::string root = (fs::temp_directory_path() / "interceptor_merge").string();
  fs::remove_all(root);
  ASSERT_EQ(RunToEnd(CampaignArgs(root + "/a", 4, "--shard=1/2")), 0);
  ASSERT_EQ(RunToEnd(CampaignArgs(root + "/b", 4, "--shard=2/2")), 0);
  ASSERT_EQ(RunToEnd({kBin, "campaign", "--runs", "4", "--duration", "100", "--seed", "40", "--jobs", "2", "--out",
                      root + "/c", "--shard=2/2"}),
            0);  // not randomized
  EXPECT_EQ(RunToEnd({kBin, "campaign", "merge", root + "/a", root + "/b", "--out", root + "/ab"}), 0);
  EXPECT_EQ(Records(root + "/ab").size(), 4u);
  EXPECT_EQ(RunToEnd({kBin, "campaign", "merge", root + "/a", root + "/c", "--out", root + "/ac"}), 2);
  EXPECT_EQ(RunToEnd({kBin, "campaign", "merge", root + "/a", root + "/a", "--out", root + "/aa"}), 2);
  // An output that is one of its inputs, a record that is not one, a runs.jsonl that is a folder.
  EXPECT_EQ(RunToEnd({kBin, "campaign", "merge", root + "/a", root + "/b", "--out", root + "/a"}), 2);
  fs::copy(root + "/b", root + "/b_empty_record", fs::copy_options::recursive);
  std::ofstream(root + "/b_empty_record/runs.jsonl", std::ios::app) << "{}\n";
  EXPECT_EQ(RunToEnd({kBin, "campaign", "merge", root + "/a", root + "/b_empty_record", "--out", root + "/x"}), 2);
  // A record with the keys the old check asked for but not the figures (read past, before).
  fs::copy(root + "/b", root + "/b_thin_record", fs::copy_options::recursive);
  std::ofstream(root + "/b_thin_record/runs.jsonl", std::ios::app)
      << "{\"index\": 9, \"seed\": 49, \"ball\": {}, \"balloons\": {}}\n";
  EXPECT_EQ(RunToEnd({kBin, "campaign", "merge", root + "/a", root + "/b_thin_record", "--out", root + "/z"}), 2);
  fs::create_directories(root + "/b_folder");
  fs::copy(root + "/b/campaign.json", root + "/b_folder/campaign.json");
  fs::create_directories(root + "/b_folder/runs.jsonl");
  EXPECT_EQ(RunToEnd({kBin, "campaign", "merge", root + "/a", root + "/b_folder", "--out", root + "/y"}), 2);
  fs::remove_all(root);
}

}  // namespace
