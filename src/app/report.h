// The run's plots and report.html, from the run folder's own files (telemetry.csv, events.jsonl,
// summary.json) plus what only the run knows (the fitted paths, the world's truth path):
//   plots/trajectories_top.png, trajectories_3d.png  every trajectory, coloured by task
//   plots/timeline.png                               the task of each UAV against time
//   plots/grab_los_distance.png, grab_yaw_offset.png the capturing grabber's engagement
//   plots/path_fit.png                               the fitted figure-eight against the truth
//   plots/pops.png                                   balloons and pops on the map
// report.html is one self-contained page (the PNGs inlined as data URIs), readable offline.
#pragma once

#include <string>
#include <vector>

#include "core/frames.h"
#include "core/scenario.h"

namespace interceptor {

struct FittedPath {
  std::string uav;
  std::vector<Vec3> points_W;    // the fitted curve, sampled
  std::vector<Vec3> measured_W;  // the ball positions it was fitted to
  double rms = 0;                // [m]
};

// Writes the plots and the report into `run_dir`. Returns the files written; a plot that fails
// is skipped with a warning (a report without one plot is better than none).
std::vector<std::string> WriteRunReport(const std::string& run_dir, const Scenario& s,
                                        const std::vector<FittedPath>& fits);

}  // namespace interceptor
