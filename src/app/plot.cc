#include "app/plot.h"

#include <plplot/plplot.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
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
constexpr int kMaxLegend = 24;
constexpr PLINT kForeground = 15;
constexpr PLINT kFirstFree = 16;  // cmap0 slots from here hold the figure's colours
constexpr PLINT kSlots = 128;
constexpr double kLegendTextScale = 0.8;
constexpr double kLegendLine = 0.03;  // a legend entry's line or symbol, as a fraction of the axes' width
constexpr double kCharWidth = 0.8;    // a character's width over its height, about, in PLplot's font

// The figure's colours in cmap0, one slot each, so that the legend can name them by index.
class Colors {
 public:
  PLINT Of(const Rgb& c) {
    for (std::size_t i = 0; i < used_.size(); ++i)
      if (used_[i].r == c.r && used_[i].g == c.g && used_[i].b == c.b) return kFirstFree + static_cast<PLINT>(i);
    const PLINT slot = kFirstFree + static_cast<PLINT>(std::min<std::size_t>(used_.size(), kSlots - kFirstFree - 1));
    if (used_.size() < static_cast<std::size_t>(kSlots - kFirstFree)) used_.push_back(c);
    const auto byte = [](double v) { return static_cast<PLINT>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
    plscol0(slot, byte(c.r), byte(c.g), byte(c.b));
    return slot;
  }
  void Use(const Rgb& c) { plcol0(Of(c)); }

 private:
  std::vector<Rgb> used_;
};

// The page's size and the default character height, in millimetres.
struct PageMetrics {
  double width_mm, height_mm, char_mm;
  double WidthOf(std::size_t chars, double scale = 1) const {
    return static_cast<double>(chars) * kCharWidth * char_mm * scale / width_mm;
  }
  double Height(double lines) const { return lines * char_mm / height_mm; }
};
PageMetrics Measure() {
  PLFLT def = 0, ht = 0, x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  plgchr(&def, &ht);
  plgspa(&x0, &x1, &y0, &y1);
  return {x1 - x0, y1 - y0, ht};
}
}  // namespace

namespace {

// The data's range, padded; a unit range where there is no data or none along an axis.
struct PlotRange {
  double x0, x1, y0, y1;
};
PlotRange RangeOf(const LinePlot& plot) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  const auto take = [&](double x, double y) {
    if (std::isfinite(x)) x0 = std::min(x0, x), x1 = std::max(x1, x);
    if (std::isfinite(y)) y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (const auto& s : plot.series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) take(s.x[i], s.y[i]);
  for (const PlotMark& m : plot.marks) take(m.x, m.y);
  if (!plot.y_names.empty()) y0 = 0.5, y1 = static_cast<double>(plot.y_names.size()) + 0.5;
  if (!std::isfinite(x0)) x0 = 0, x1 = 1;
  if (!std::isfinite(y0)) y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-9) x1 = x0 + 1;
  if (y1 - y0 < 1e-9) y1 = y0 + 1;
  const double px = (x1 - x0) * kMarginFraction, py = plot.y_names.empty() ? (y1 - y0) * kMarginFraction : 0;
  return {x0 - px, x1 + px, y0 - py, y1 + py};
}

// The legend's entries: the labelled series, then one per mark label.
struct LegendEntry {
  enum class Kind { kLine, kSymbol, kBox };
  std::string text;
  Rgb color;
  Kind kind;
  const char* symbol;
};
constexpr const char* kSeriesSymbol = "#(728)";  // an asterisk
constexpr const char* kMarkSymbol = "#(840)";    // a ring
std::vector<LegendEntry> LegendOf(const LinePlot& plot) {
  std::vector<LegendEntry> out;
  for (const auto& s : plot.series)
    if (!s.label.empty() && !s.x.empty())
      out.push_back({s.label, s.color,
                     s.filled   ? LegendEntry::Kind::kBox
                     : s.points ? LegendEntry::Kind::kSymbol
                                : LegendEntry::Kind::kLine,
                     kSeriesSymbol});
  for (const PlotMark& m : plot.marks) {
    if (m.label.empty()) continue;
    const bool seen = std::any_of(out.begin(), out.end(), [&](const LegendEntry& e) { return e.text == m.label; });
    if (!seen)
      out.push_back(
          {m.label, m.color, std::isnan(m.y) ? LegendEntry::Kind::kLine : LegendEntry::Kind::kSymbol, kMarkSymbol});
  }
  if (out.size() > static_cast<std::size_t>(kMaxLegend)) out.resize(kMaxLegend);
  return out;
}

// The axes' box on the page: room on the left for the tick labels and the y title (or the row
// names), below for the x title, above for the title, and on the right for an outside legend,
// each sized from the texts it holds.
struct Viewport {
  double x0, x1, y0, y1;
};
Viewport Layout(const LinePlot& plot, const PageMetrics& m, const std::vector<LegendEntry>& legend) {
  std::size_t left_chars = 7;
  for (const std::string& n : plot.y_names) left_chars = std::max(left_chars, n.size() + 1);
  const double left = m.WidthOf(left_chars) + m.Height(plot.y_names.empty() ? 3.2 : 0.8) * m.height_mm / m.width_mm;
  double right = 0.03;
  if (plot.legend_outside && !legend.empty()) {
    std::size_t chars = 0;
    for (const LegendEntry& e : legend) chars = std::max(chars, e.text.size());
    right = m.WidthOf(chars + 6, kLegendTextScale) + kLegendLine * (1 - left) + 0.02;
  }
  return {left, 1.0 - right, m.Height(4.0), 1.0 - m.Height(3.0)};
}

// The window onto the data in that box; with equal axes the shorter range grows so that a
// metre is as long on both.
void Axes(const LinePlot& plot, const Viewport& v, PlotRange w) {
  if (plot.equal_axes) {
    const double phys = ((v.y1 - v.y0) * plot.height_px) / ((v.x1 - v.x0) * plot.width_px);
    const double data = (w.y1 - w.y0) / (w.x1 - w.x0);
    if (data < phys) {
      const double grow = ((w.x1 - w.x0) * phys - (w.y1 - w.y0)) / 2;
      w.y0 -= grow, w.y1 += grow;
    } else {
      const double grow = ((w.y1 - w.y0) / phys - (w.x1 - w.x0)) / 2;
      w.x0 -= grow, w.x1 += grow;
    }
  }
  plvpor(v.x0, v.x1, v.y0, v.y1);
  plwind(w.x0, w.x1, w.y0, w.y1);
  plcol0(kForeground);
  if (plot.y_names.empty()) {
    plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  } else {
    plbox("bcnst", 0, 0, "bc", 0, 0);
    for (std::size_t i = 0; i < plot.y_names.size(); ++i)
      plmtex("lv", 0.8, (static_cast<double>(i) + 1 - w.y0) / (w.y1 - w.y0), 1.0, plot.y_names[i].c_str());
  }
}

void Series(const LinePlot& plot, Colors& colors) {
  for (const auto& s : plot.series) {
    const PLINT n = static_cast<PLINT>(std::min(s.x.size(), s.y.size()));
    if (n == 0) continue;
    colors.Use(s.color);
    plwidth(s.line_width);
    if (s.filled)
      plfill(n, s.x.data(), s.y.data());
    else if (s.points)
      plstring(n, s.x.data(), s.y.data(), kSeriesSymbol);
    else
      plline(n, s.x.data(), s.y.data());
  }
  plwidth(1.0);
}

// Vertical lines across the axes for marks at a time; a ring and its label for marks on a map.
void Marks(const LinePlot& plot, Colors& colors) {
  PLFLT x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  plgvpw(&x0, &x1, &y0, &y1);
  for (const PlotMark& m : plot.marks) {
    colors.Use(m.color);
    if (std::isnan(m.y)) {
      const PLFLT xs[2] = {m.x, m.x}, ys[2] = {y0, y1};
      plwidth(2.0);
      pllsty(2);
      plline(2, xs, ys);
      pllsty(1);
      plwidth(1.0);
    } else {
      const PLFLT xs[1] = {m.x}, ys[1] = {m.y};
      plschr(0, 1.6);
      plstring(1, xs, ys, kMarkSymbol);
      plschr(0, 1.0);
    }
  }
}

void Legend(const LinePlot& plot, const std::vector<LegendEntry>& legend, Colors& colors) {
  if (legend.empty()) return;
  const std::size_t n = legend.size();
  std::vector<PLINT> opt, cols, lstyles(n, 1), msyms(n, 1), text_colors(n, kForeground), box_colors(n, 0),
      box_patterns(n, 0);  // solid
  std::vector<PLFLT> lwidths(n, 2.0), mscales(n, 1.0), box_scales(n, 0.8), box_widths(n, 1.0);
  std::vector<const char*> texts, symbols;
  for (const LegendEntry& e : legend) {
    opt.push_back(e.kind == LegendEntry::Kind::kLine     ? PL_LEGEND_LINE
                  : e.kind == LegendEntry::Kind::kSymbol ? PL_LEGEND_SYMBOL
                                                         : PL_LEGEND_COLOR_BOX);
    cols.push_back(colors.Of(e.color));
    box_colors[texts.size()] = cols.back();
    texts.push_back(e.text.c_str());
    symbols.push_back(e.symbol);
  }
  PLFLT lw = 0, lh = 0;
  const PLINT where = plot.legend_outside ? PL_POSITION_RIGHT | PL_POSITION_OUTSIDE
                                          : PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE;
  pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, where, 0.01, 0.0, kLegendLine, kBackgroundWhite,
           kForeground, 1, 0, 0, static_cast<PLINT>(n), opt.data(), 0.6, kLegendTextScale, 1.8, 0.0, text_colors.data(),
           texts.data(), box_colors.data(), box_patterns.data(), box_scales.data(), box_widths.data(), cols.data(),
           lstyles.data(), lwidths.data(), cols.data(), mscales.data(), msyms.data(), symbols.data());
}

// A new PNG page for PATH, white, with black axes and text.
void BeginPage(const std::string& path, int width_px, int height_px) {
  plsdev("pngcairo");
  plsfnam(path.c_str());
  plspage(0, 0, width_px, height_px, 0, 0);
  plscmap0n(kSlots);
  plscolbg(255, 255, 255);
  plscol0(kForeground, 0, 0, 0);  // cmap0 15 is white by default: make the axes and text black
  plinit();
  plcol0(kForeground);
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

// PLplot ends the process when it cannot open its file: whether it can is asked first.
bool Creatable(const std::string& path, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    if (error) *error = path + ": " + std::strerror(errno);
    return false;
  }
  std::fclose(f);
  return true;
}

bool EndPage(const std::string& path, std::string* error) {
  plend();
  if (!EndsInPngTrailer(path)) {
    if (error) *error = path + ": PLplot's PNG is missing or not whole (a full disk?)";
    return false;
  }
  return true;
}

}  // namespace

bool WriteLinePlotPng(const LinePlot& plot, const std::string& path, std::string* error) {
  if (!Creatable(path, error)) return false;
  const PlotRange r = RangeOf(plot);
  BeginPage(path, plot.width_px, plot.height_px);
  Colors colors;
  pladv(0);
  const std::vector<LegendEntry> legend = LegendOf(plot);
  Axes(plot, Layout(plot, Measure(), legend), r);
  plcol0(kForeground);
  pllab(plot.x_label.c_str(), plot.y_label.c_str(), plot.title.c_str());
  Series(plot, colors);
  Marks(plot, colors);
  Legend(plot, legend, colors);
  return EndPage(path, error);
}

bool WritePlot3dPng(const Plot3d& plot, const std::string& path, std::string* error) {
  double lo[3] = {1e300, 1e300, 0}, hi[3] = {-1e300, -1e300, 1};
  for (const auto& s : plot.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double v[3] = {s.x[i], s.y[i], s.z[i]};
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
    }
  if (lo[0] > hi[0]) lo[0] = lo[1] = 0, hi[0] = hi[1] = 1;
  if (!Creatable(path, error)) return false;
  // x and y at one scale, as on the ground; z stretched to half the box's width to be read.
  const double span = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  const double cx = (lo[0] + hi[0]) / 2, cy = (lo[1] + hi[1]) / 2;
  BeginPage(path, plot.width_px, plot.height_px);
  Colors colors;
  pladv(0);
  plvpor(0.0, 0.78, 0.0, 0.92);
  plwind(-1.0, 1.0, -0.8, 1.2);
  plcol0(kForeground);
  const double bx = (hi[0] - lo[0]) / span * 1.3, by = (hi[1] - lo[1]) / span * 1.3;
  plw3d(bx, by, 0.55, cx - span / 2 * bx / 1.3, cx + span / 2 * bx / 1.3, cy - span / 2 * by / 1.3,
        cy + span / 2 * by / 1.3, 0, hi[2] * 1.05, plot.altitude_deg, plot.azimuth_deg);
  plbox3("bnstu", "x east [m]", 0, 0, "bnstu", "y north [m]", 0, 0, "bdnstu", "z up [m]", 0, 0);
  for (const auto& s : plot.series) {
    colors.Use(s.color);
    const PLINT n = static_cast<PLINT>(s.x.size());
    if (n == 0) continue;
    if (s.points) {
      plpoin3(n, s.x.data(), s.y.data(), s.z.data(), 4);
    } else {
      plwidth(1.5);
      plline3(n, s.x.data(), s.y.data(), s.z.data());
      plwidth(1.0);
    }
  }
  for (const PlotMark3& m : plot.marks) {
    colors.Use(m.color);
    PLFLT x[1] = {m.x}, y[1] = {m.y}, z[1] = {m.z};
    plschr(0, 1.6);
    plstring3(1, x, y, z, kMarkSymbol);
    plschr(0, 1.0);
  }
  plcol0(kForeground);
  plmtex("t", 1.0, 0.5, 0.5, plot.title.c_str());
  LinePlot legend_only;
  legend_only.legend_outside = true;
  for (const auto& s : plot.series)
    if (!s.label.empty() && !s.x.empty()) legend_only.series.push_back({s.label, {0}, {0}, s.color, s.points});
  for (const PlotMark3& m : plot.marks) legend_only.marks.push_back({0, 0, m.label, m.color});
  Legend(legend_only, LegendOf(legend_only), colors);
  return EndPage(path, error);
}

}  // namespace interceptor
