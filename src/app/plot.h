// Line plots to PNG through PLplot's cairo driver. A small value type describes the figure;
// WriteLinePlotPng draws it. Used by the design tool, the run report and the campaigns.
#pragma once

#include <string>
#include <vector>

namespace interceptor {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  int color = 1;        // PLplot colour map 0 index (1 red, 3 green, 9 blue, ...)
  bool points = false;  // markers instead of a line
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  int width_px = 900, height_px = 600;
  bool equal_axes = false;      // same scale on x and y (maps)
  bool legend_outside = false;  // the legend to the right of the axes (maps, with room beside them)
};

// Writes `plot` as a PNG to `path`. Returns false (and says why in *error) if PLplot fails.
bool WriteLinePlotPng(const LinePlot& plot, const std::string& path, std::string* error = nullptr);

}  // namespace interceptor
