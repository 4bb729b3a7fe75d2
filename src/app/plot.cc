#include "app/plot.h"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace interceptor {

namespace {
constexpr double kMarginFraction = 0.05;  // padding around the data range
constexpr PLINT kBackgroundWhite = 0;
constexpr int kMaxLegend = 16;
constexpr PLINT kForeground = 15;
}  // namespace

namespace {

// The data's range, padded; a unit range where there is no data or none along an axis.
struct PlotRange {
  double x0, x1, y0, y1;
};
PlotRange RangeOf(const LinePlot& plot) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : plot.series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  if (!std::isfinite(x0)) {
    x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  }
  if (x1 - x0 < 1e-9) x1 = x0 + 1;
  if (y1 - y0 < 1e-9) y1 = y0 + 1;
  const double px = (x1 - x0) * kMarginFraction, py = (y1 - y0) * kMarginFraction;
  return {x0 - px, x1 + px, y0 - py, y1 + py};
}

// Axes on the left three quarters, the legend in the quarter beside them; with equal axes the
// shorter range grows so that a metre is as long on both.
void AxesBesideLegend(const LinePlot& plot, PlotRange w) {
  constexpr double kVx0 = 0.08, kVx1 = 0.74, kVy0 = 0.12, kVy1 = 0.9;
  if (plot.equal_axes) {
    const double phys = ((kVy1 - kVy0) * plot.height_px) / ((kVx1 - kVx0) * plot.width_px);
    const double data = (w.y1 - w.y0) / (w.x1 - w.x0);
    if (data < phys) {
      const double grow = ((w.x1 - w.x0) * phys - (w.y1 - w.y0)) / 2;
      w.y0 -= grow, w.y1 += grow;
    } else {
      const double grow = ((w.y1 - w.y0) / phys - (w.x1 - w.x0)) / 2;
      w.x0 -= grow, w.x1 += grow;
    }
  }
  pladv(0);
  plvpor(kVx0, kVx1, kVy0, kVy1);
  plwind(w.x0, w.x1, w.y0, w.y1);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
}

// Each series as a line or points, and the legend of those with a label.
void SeriesAndLegend(const LinePlot& plot) {
  std::vector<PLINT> opt, colors, lstyles, mcolors;
  std::vector<PLFLT> lwidths, mscales;
  std::vector<PLINT> msyms;
  std::vector<const char*> texts, symbols;
  for (const auto& s : plot.series) {
    const PLINT n = static_cast<PLINT>(std::min(s.x.size(), s.y.size()));
    plcol0(s.color);
    if (n > 0) {
      if (s.points)
        plstring(n, s.x.data(), s.y.data(), "#(728)");
      else
        plline(n, s.x.data(), s.y.data());
    }
    if (!s.label.empty() && static_cast<int>(texts.size()) < kMaxLegend) {
      opt.push_back(s.points ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE);
      colors.push_back(s.color);
      lstyles.push_back(1);
      lwidths.push_back(1.0);
      mcolors.push_back(s.color);
      mscales.push_back(1.0);
      msyms.push_back(1);
      texts.push_back(s.label.c_str());
      symbols.push_back("#(728)");
    }
  }
  if (!texts.empty()) {
    PLFLT lw = 0, lh = 0;
    const PLINT n = static_cast<PLINT>(texts.size());
    std::vector<PLINT> text_colors(texts.size(), kForeground), box_colors(texts.size(), 0),
        box_patterns(texts.size(), 0);
    std::vector<PLFLT> box_scales(texts.size(), 1.0), box_widths(texts.size(), 1.0);
    const PLINT where = plot.legend_outside ? PL_POSITION_RIGHT | PL_POSITION_OUTSIDE
                                            : PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE;
    if (plot.legend_outside) plschr(0, 0.8);
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, where, 0.02, 0.02, 0.1, kBackgroundWhite,
             kForeground, 1, 0, 0, n, opt.data(), 1.0, 1.0, 2.0, plot.legend_outside ? 0.0 : 1.0, text_colors.data(),
             texts.data(), box_colors.data(), box_patterns.data(), box_scales.data(), box_widths.data(), colors.data(),
             lstyles.data(), lwidths.data(), mcolors.data(), mscales.data(), msyms.data(), symbols.data());
  }
}

// A whole PNG ends in its IEND chunk: length 0, "IEND", and that chunk's CRC.
bool EndsInPngTrailer(const std::string& path) {
  static constexpr unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in || in.tellg() < static_cast<std::streamoff>(sizeof kIend)) return false;
  in.seekg(-static_cast<std::streamoff>(sizeof kIend), std::ios::end);
  unsigned char tail[sizeof kIend] = {};
  in.read(reinterpret_cast<char*>(tail), sizeof tail);
  return in && std::equal(std::begin(tail), std::end(tail), std::begin(kIend));
}

}  // namespace

bool WriteLinePlotPng(const LinePlot& plot, const std::string& path, std::string* error) {
  const PlotRange r = RangeOf(plot);
  plsdev("pngcairo");
  plsfnam(path.c_str());
  plspage(0, 0, plot.width_px, plot.height_px, 0, 0);
  plscolbg(255, 255, 255);
  plscol0(kForeground, 0, 0, 0);  // cmap0 15 is white by default: make the axes and text black
  plinit();
  plcol0(kForeground);
  if (plot.legend_outside)
    AxesBesideLegend(plot, r);
  else
    plenv(r.x0, r.x1, r.y0, r.y1, plot.equal_axes ? 1 : 0, 0);
  pllab(plot.x_label.c_str(), plot.y_label.c_str(), plot.title.c_str());
  SeriesAndLegend(plot);
  plend();
  if (!EndsInPngTrailer(path)) {
    if (error) *error = path + ": PLplot's PNG is missing or not whole (a full disk?)";
    return false;
  }
  return true;
}

}  // namespace interceptor
