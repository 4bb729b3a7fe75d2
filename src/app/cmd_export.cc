// interceptor export mcap RUN_DIR: run.mcap for a run folder that has none (flown with
// --no-mcap, or by an older release). The runner is deterministic: the mission is flown again
// from the folder's checkpoint (its scenario as resolved and its options), into a folder of its
// own, and its run.mcap is kept only when that flight's events.jsonl is the folder's, byte for
// byte; otherwise the folder came from another build and nothing is written
// (tests/record/mcap_oracle_test.sh).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "app/run_folder.h"
#include "app/runner.h"
#include "core/error.h"
#include "core/file_io.h"

namespace interceptor {

namespace {
namespace fs = std::filesystem;

struct ExportOptions {
  std::string run_dir, out;
};

// A temporary folder, removed with everything in it when this goes.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "interceptor-export-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw IoError("export: cannot make a temporary folder");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void ExportMcap(const ExportOptions& o) {
  RecordedRun recorded = LoadRecordedRun(o.run_dir);
  const RunFolder folder(o.run_dir, "export mcap");
  const TempDir tmp;
  RunOptions ro = recorded.options;
  ro.out_dir = tmp.path().string();
  ro.report = false;
  ro.mcap = true;
  const nlohmann::json summary = RunMission(recorded.scenario, ro);
  const std::string theirs = ReadFileOrEmpty((fs::path(o.run_dir) / "events.jsonl").string());
  if (ReadFileOrEmpty((tmp.path() / "events.jsonl").string()) != theirs)
    throw InputError("export mcap: " + o.run_dir +
                     "/events.jsonl is not the flight its checkpoint flies again: the folder was written by another "
                     "build or changed since; nothing written");
  const fs::path out = o.out.empty() ? fs::path(o.run_dir) / "run.mcap" : fs::path(o.out);
  ReplaceFile(out.string(), ReadFileOrEmpty((tmp.path() / "run.mcap").string()));
  std::printf("%s: %ju bytes for %.1f s simulated\n", out.c_str(), static_cast<std::uintmax_t>(fs::file_size(out)),
              summary.at("sim_time_s").get<double>());
}
}  // namespace

void RegisterExportCommands(CLI::App& app) {
  CLI::App* e = app.add_subcommand("export", "Write a run folder's record in another format");
  e->require_subcommand(1);
  auto o = std::make_shared<ExportOptions>();
  CLI::App* m = e->add_subcommand(
      "mcap",
      "run.mcap for a run folder: the mission flown again from its checkpoint (as long as the first flight "
      "with cameras), kept only if it is the folder's flight");
  m->add_option("RUN_DIR", o->run_dir, "the run folder")->required();
  m->add_option("--out", o->out, "the file to write (default: RUN_DIR/run.mcap)");
  m->callback([o] { ExportMcap(*o); });
}

}  // namespace interceptor
