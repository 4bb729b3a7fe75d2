// The hostile scenario files of tests/app/hostile/ (aliases repeated thousands of times, odd UAV
// ids, huge counts), a FIFO and /dev/zero, each given to `interceptor config check`: refused
// (exit 2) within 1 s of CPU time and 100 MB of memory, as the child's rusage measures them,
// with at most 50 errors and a count of the rest.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  double cpu_s = 0;
  long max_rss_kb = 0;
  std::string err;
};

Outcome Check(const std::string& file) {
  // Each test process its own file: ctest runs this binary's tests side by side.
  const std::string err_path =
      (fs::temp_directory_path() / ("interceptor_hostile_" + std::to_string(getpid()) + ".err")).string();
  const pid_t pid = fork();
  if (pid == 0) {
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(err, 2);
    execl(INTERCEPTOR_BIN, INTERCEPTOR_BIN, "config", "check", file.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  o.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  o.max_rss_kb = ru.ru_maxrss;
  std::ifstream in(err_path);
  o.err.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(err_path);
  return o;
}

void ExpectRefusedCheaply(const std::string& file) {
  SCOPED_TRACE(file);
  const Outcome o = Check(file);
  EXPECT_EQ(o.exit_code, 2) << o.err.substr(0, 400);
  EXPECT_LT(o.cpu_s, 1.0);
  EXPECT_LT(o.max_rss_kb, 100 * 1024);
  EXPECT_LE(std::count(o.err.begin(), o.err.end(), '\n'), 51);
  std::printf("%s: exit %d, %.3f s CPU, %ld MB, %s", fs::path(file).filename().c_str(), o.exit_code, o.cpu_s,
              o.max_rss_kb / 1024, o.err.substr(0, o.err.find('\n') + 1).c_str());
}

TEST(HostileScenarios, EachIsRefusedWithinASecondAndAHundredMegabytes) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(std::string(INTERCEPTOR_SOURCE_DIR) + "/tests/app/hostile"))
    files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 4u);
  for (const std::string& f : files) ExpectRefusedCheaply(f);
  const std::string fifo =
      (fs::temp_directory_path() / ("interceptor_hostile_" + std::to_string(getpid()) + ".fifo")).string();
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  ExpectRefusedCheaply(fifo);
  fs::remove(fifo);
  ExpectRefusedCheaply("/dev/zero");
}

TEST(HostileScenarios, ARepeatedMistakeIsReportedFiftyTimesAndCounted) {
  const Outcome o = Check(std::string(INTERCEPTOR_SOURCE_DIR) + "/tests/app/hostile/alias_150_bad_faults.yaml");
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 51);
  EXPECT_NE(o.err.find("... and 100 more errors"), std::string::npos) << o.err.substr(o.err.size() - 200);
}

}  // namespace
