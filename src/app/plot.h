// Plots to PNG through PLplot's cairo driver. A small value type describes the figure;
// WriteLinePlotPng and WritePlot3dPng draw it. Colours are app/palette.h's, so that a vehicle
// or a task has the same colour in every plot, in the report's replay and in the MCAP scene.
// Used by the design tool and the run report (tests/app/plot_test.cc).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "app/palette.h"

namespace interceptor {

struct PlotSeries {
  std::string label;  // in the legend; empty: not listed
  std::vector<double> x, y;
  Rgb color;
  bool points = false;  // markers instead of a line
  double line_width = 1.0;
  bool filled = false;  // x, y are a polygon, filled (a timeline's task bars, a histogram's bins)
};

// Something that happened, marked on the plot: at x across the whole height (a time axis), or
// at (x, y) on a map. Marks of one label share one legend entry.
struct PlotMark {
  double x = 0;
  double y = std::numeric_limits<double>::quiet_NaN();  // NaN: a vertical line at x
  std::string label;
  Rgb color;
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  int width_px = 900, height_px = 600;
  bool equal_axes = false;      // same scale on x and y (maps)
  bool legend_outside = false;  // the legend to the right of the axes (maps, with room beside them)
  // Named rows instead of a numeric y axis: row i (from 0) is at y = i + 1, bottom up.
  std::vector<std::string> y_names;
  std::vector<PlotMark> marks;
};

// Writes `plot` as a PNG to `path`. Returns false (and says why in *error) if PLplot fails.
bool WriteLinePlotPng(const LinePlot& plot, const std::string& path, std::string* error = nullptr);

struct PlotSeries3 {
  std::string label;
  std::vector<double> x, y, z;
  Rgb color;
  bool points = false;
};
struct PlotMark3 {
  double x = 0, y = 0, z = 0;
  std::string label;
  Rgb color;
};
// A 3D view with real axes (PLplot's plw3d and plbox3): x east, y north, z up, in metres.
struct Plot3d {
  std::string title;
  std::vector<PlotSeries3> series;
  std::vector<PlotMark3> marks;
  int width_px = 1200, height_px = 800;
  double altitude_deg = 30, azimuth_deg = 35;  // the viewpoint
};
bool WritePlot3dPng(const Plot3d& plot, const std::string& path, std::string* error = nullptr);

}  // namespace interceptor
