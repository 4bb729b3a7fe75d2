// interceptor run: one whole mission.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/failure_taxonomy.h"
#include "app/people_text.h"
#include "app/run_folder.h"
#include "app/runner.h"
#include "core/error.h"
#include "core/scenario.h"

namespace interceptor {

namespace {
struct RunCliOptions {
  std::string scenario, out = "runs/latest", perception = "oracle", guidance = "standoff", uav_model, resume;
  std::string vehicles = "native";
  double abort_at = -1, stop_at = -1;
  long long seed = -1;
  double duration = -1;
  bool json = false, no_sac = false, no_mcap = false;
};
// SIGINT or SIGTERM: stop at the next tick and write what a finished run writes; the handler is
// reset by its first delivery, so a second signal stops the process at once.
std::atomic<bool> g_interrupt{false};
}  // namespace
extern "C" {
static void OnInterrupt(int /*signal*/) { g_interrupt = true; }
}
namespace {
void StopOnSignals() {
  struct sigaction a {};
  a.sa_handler = OnInterrupt;
  a.sa_flags = SA_RESETHAND;
  sigemptyset(&a.sa_mask);
  sigaction(SIGINT, &a, nullptr);
  sigaction(SIGTERM, &a, nullptr);
}
constexpr int kInterruptedExit = 130;  // as a shell reports a process stopped by SIGINT
}  // namespace

void PrintRunSummary(const Scenario& s, const nlohmann::json& summary, const std::string& out) {
  std::printf("%s seed %llu: %s in %.0f s simulated (%s real time)\n", s.name.c_str(),
              static_cast<unsigned long long>(s.seed),
              summary["mission_complete"].get<bool>() ? "MISSION COMPLETE" : "mission incomplete",
              summary["sim_time_s"].get<double>(), Factor(summary["real_time_factor"].get<double>()).c_str());
  for (const auto& [what, how] : OutcomeRows(summary, s.uavs.size()))
    std::printf("  %s: %s\n", what.c_str(), how.c_str());
  for (const std::string& why : WhyIncomplete(summary)) std::printf("  why: %s\n", why.c_str());
  std::printf("  run folder: %s\n  report: %s/report.html\n", out.c_str(), out.c_str());
  if (std::filesystem::exists(out + "/run.mcap"))
    std::printf("  log for Foxglove, Lichtblick, PlotJuggler: %s/run.mcap\n", out.c_str());
}

void RegisterRunCommands(CLI::App& app) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* r = app.add_subcommand("run", "Fly one whole mission and write the run folder");
  r->add_option("--scenario", o->scenario, "scenario YAML (default: the embedded challenge1)");
  r->add_option("--out", o->out, "run folder")->capture_default_str();
  r->add_option("--perception", o->perception, "camera or oracle")->capture_default_str();
  r->add_option("--guidance", o->guidance, "pursuit (the paper's Algorithm 2) or standoff (ours)")
      ->capture_default_str();
  r->add_option("--seed", o->seed, "override the scenario's seed")->check(SeedCheck());
  r->add_option("--duration", o->duration, "override the scenario's duration [s]")->check(DurationCheck());
  r->add_option(
      "--uav-model", o->uav_model,
      "camera mode: detect UAVs with this YOLO model through OpenCV DNN (darknet .cfg with its .weights beside it, or .onnx)");
  r->add_option("--vehicles", o->vehicles,
                "how the agents reach their vehicles: native, or MAVLink 2 to an emulated autopilot: mavlink-px4, "
                "mavlink-ardupilot")
      ->capture_default_str();
  r->add_flag("--no-sac", o->no_sac, "fly without the adaptive add-on (Algorithm 4)");
  r->add_flag("--json", o->json, "print summary.json on stdout");
  r->add_flag("--no-mcap", o->no_mcap, "do not write run.mcap (the log Foxglove and Lichtblick open)");
  r->add_option("--resume", o->resume, "continue the killed run in this folder from its checkpoint.json");
  r->add_option("--abort-at", o->abort_at, "stop dead at this simulated time, as a kill would (for restart tests) [s]");
  r->add_option("--stop-at", o->stop_at,
                "end the mission at this simulated time, summary and report written, as if its time were up [s]")
      ->check(DurationCheck());
  r->callback([o] {
    Scenario s;
    RunOptions ro;
    if (!o->resume.empty()) {
      // Everything comes from the checkpoint: the scenario as it was resolved, and the options.
      RecordedRun recorded = LoadRecordedRun(o->resume);
      s = std::move(recorded.scenario);
      ro = std::move(recorded.options);
      ro.resume = std::move(recorded.checkpoint);
      o->out = o->resume;
    } else {
      s = o->scenario.empty() ? LoadDefaultScenario() : LoadScenarioFromFile(o->scenario);
      if (o->seed >= 0) s.seed = static_cast<std::uint64_t>(o->seed);
      if (o->duration > 0) s.duration = o->duration;
      ro.perception = ParsePerceptionMode(o->perception, "run");
      ro.uav_model = o->uav_model;
      ro.adaptive_control = !o->no_sac;
      ro.vehicles = ParseInProcessVehicleLinkKind(o->vehicles, "run");
      if (!ParseGrabStrategy(o->guidance, ro.strategy)) throw InputError("run: --guidance must be pursuit or standoff");
      ro.stop_at = o->stop_at;
      CheckDurationLeavesWork(s, "run");
    }
    ro.out_dir = o->out;
    ro.abort_at = o->abort_at;
    ro.mcap = !o->no_mcap;
    ro.progress = !o->json;
    ro.interrupt = &g_interrupt;
    const RunFolder folder(o->out, "run");
    StopOnSignals();
    const nlohmann::json summary = RunMission(s, ro);
    if (summary.is_null()) {
      std::printf("stopped at %.1f s as asked (--abort-at); continue with: interceptor run --resume %s\n", o->abort_at,
                  o->out.c_str());
      return;
    }
    if (o->json)
      std::cout << summary.dump(2) << "\n";
    else
      PrintRunSummary(s, summary, o->out);
    if (summary.contains("interrupted_at_s")) {
      std::fprintf(
          stderr,
          "interrupted at %.2f s: summary, report and checkpoint written; continue with: interceptor run --resume %s\n",
          summary["interrupted_at_s"].get<double>(), o->out.c_str());
      std::exit(kInterruptedExit);
    }
  });
}

}  // namespace interceptor
