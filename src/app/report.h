// The run's plots and report.html, from the run folder's own files (telemetry.csv, events.jsonl,
// summary.json) plus what only the run knows (the fitted paths, the recorded camera frames):
//   plots/trajectories_top.png, trajectories_3d.png  every vehicle's track in its own colour
//   plots/timeline.png                               the task of each vehicle against time, by name
//   plots/grab_los_distance.png, grab_yaw_offset.png the capturing grabber's engagement
//   plots/path_fit.png                               the fitted figure-eight against the truth
//   plots/pops.png                                   balloons and pops on the map
// Every plot marks the capture, the pops and the faults. report.html is one self-contained page
// written from app/report/report.html.mustache (kainjow's mustache): the verdict and why, the
// version and command line, the summary and the scenario, the 3D replay (app/report/replay.js,
// with three.js inlined), the plots inline as data URIs and the events; readable offline
// (tests/app/report_test.cc, tests/report/replay_browser_test.sh).
#pragma once

#include <string>
#include <vector>

#include "app/replay.h"
#include "core/scenario.h"

namespace interceptor {

struct ReportInputs {
  std::vector<FittedPath> fits;
  std::vector<CameraStill> stills;
};

// Writes the plots and the report into `run_dir`. Returns the files written; throws IoError when
// a plot or the page cannot be written.
std::vector<std::string> WriteRunReport(const std::string& run_dir, const Scenario& s, const ReportInputs& in);

}  // namespace interceptor
