#include "app/report.h"

#include <cmath>
#include <functional>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/plot.h"
#include "core/error.h"
#include "core/figure_eight.h"
#include "core/file_io.h"
#include "core/log.h"
#include "core/units.h"

namespace interceptor {

namespace {

struct Sample {
  double t, x, y, z, yaw;
  std::string task;
};

// PLplot colour map 0 indices, one per task.
int TaskColor(const std::string& task) {
  static const std::map<std::string, int> c = {{"takeoff", 8}, {"explore_grab", 9}, {"track", 3}, {"grab_standby", 7},
                                               {"grab", 1},    {"explore_pop", 11}, {"pop", 13},  {"land", 10},
                                               {"hold", 14},   {"idle", 15}};
  const auto it = c.find(task);
  return it == c.end() ? 15 : it->second;
}

std::map<std::string, std::vector<Sample>> ReadTelemetry(const std::string& path) {
  std::map<std::string, std::vector<Sample>> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[10];
    for (auto& x : f) std::getline(ss, x, ',');
    if (f[9].empty()) continue;
    out[f[1]].push_back({std::stod(f[0]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4]), std::stod(f[8]), f[9]});
  }
  return out;
}

// Contiguous stretches of one task, each a series (the legend names each task once).
void AddByTask(LinePlot& p, const std::vector<Sample>& v, std::set<std::string>& labelled,
               const std::function<std::pair<double, double>(const Sample&)>& xy) {
  for (size_t i = 0; i < v.size();) {
    size_t j = i;
    PlotSeries s;
    s.color = TaskColor(v[i].task);
    while (j < v.size() && v[j].task == v[i].task) {
      const auto [x, y] = xy(v[j]);
      s.x.push_back(x), s.y.push_back(y);
      ++j;
    }
    if (j < v.size()) {  // join to the next stretch
      const auto [x, y] = xy(v[j]);
      s.x.push_back(x), s.y.push_back(y);
    }
    if (labelled.insert(v[i].task).second) s.label = v[i].task;
    p.series.push_back(std::move(s));
    i = j;
  }
}

std::pair<double, double> Isometric(double x, double y, double z) {
  // A fixed oblique view from the south-east, 30 degrees up.
  const double c = std::cos(0.6), s = std::sin(0.6);
  return {x * c - y * s, (x * s + y * c) * 0.5 + z};
}

std::string Base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += k[v >> 18], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += k[v & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16;
    out += k[v >> 18], out += k[(v >> 12) & 63], out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    out += k[v >> 18], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += '=';
  }
  return out;
}

std::string Html(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

// One run folder's report: the plots (plots/*.png) from its telemetry and events, then
// report.html with the summary, the plots inline and the events.
class RunReport {
 public:
  RunReport(const std::string& dir, const Scenario& s, const std::vector<FittedPath>& fits)
      : dir_(dir),
        s_(s),
        fits_(fits),
        tel_(ReadTelemetry(dir + "/telemetry.csv")),
        X_WA_(s.arena.X_WA()),
        h_(s.arena.size / 2),
        fence_{"arena", {}, {}, 15, false} {
    std::ifstream in(dir + "/events.jsonl");
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) events_.push_back(nlohmann::json::parse(line, nullptr, false));
    for (const Vec2& c : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1), Vec2(-1, -1)}) {
      const Vec3 p = X_WA_.apply(Vec3(c.x() * h_.x(), c.y() * h_.y(), 0));
      fence_.x.push_back(p.x()), fence_.y.push_back(p.y());
    }
    for (const Vec2& b : s.balloons.positions)
      balloons_W_.push_back(X_WA_.apply(Vec3(b.x(), b.y(), s.balloons.pole_height)));
  }

  std::vector<std::string> Write() {
    std::filesystem::create_directories(dir_ + "/plots");
    Trajectories();
    Timeline();
    GrabEngagement();
    PathFitPlot();
    Pops();
    HtmlPage();
    written_.push_back(dir_ + "/report.html");
    return written_;
  }

 private:
  void Save(const LinePlot& p, const std::string& name) {
    std::string error;
    const std::string path = dir_ + "/plots/" + name;
    if (!WriteLinePlotPng(p, path, &error)) throw IoError(error);
    written_.push_back(path);
  }
  void Trajectories();
  void Timeline();
  void GrabEngagement();
  void PathFitPlot();
  void Pops();
  void HtmlPage();

  const std::string dir_;
  const Scenario& s_;
  const std::vector<FittedPath>& fits_;
  const std::map<std::string, std::vector<Sample>> tel_;
  std::vector<nlohmann::json> events_;
  std::vector<std::string> written_;
  const Pose X_WA_;
  const Vec3 h_;
  PlotSeries fence_;
  std::vector<Vec3> balloons_W_;
};

// Trajectories, top and 3D, coloured by task.
void RunReport::Trajectories() {
  LinePlot top{"Trajectories by task (top view, W)", "x east [m]", "y north [m]", {fence_}, 1200, 750, true, true};
  LinePlot iso{"Trajectories by task (3D, oblique view from the south-east)", "", "", {}, 1200, 750, true, true};
  std::set<std::string> l1, l2;
  for (const auto& [id, v] : tel_) {
    if (id == "target" || id == "ball") continue;
    AddByTask(top, v, l1, [](const Sample& a) { return std::make_pair(a.x, a.y); });
    AddByTask(iso, v, l2, [](const Sample& a) { return Isometric(a.x, a.y, a.z); });
  }
  if (tel_.count("target")) {
    PlotSeries tt{"target", {}, {}, 15, false}, ti{"target", {}, {}, 15, false};
    for (const Sample& a : tel_.at("target")) {
      tt.x.push_back(a.x), tt.y.push_back(a.y);
      const auto [u, w] = Isometric(a.x, a.y, a.z);
      ti.x.push_back(u), ti.y.push_back(w);
    }
    top.series.push_back(tt), iso.series.push_back(ti);
  }
  PlotSeries bt{"balloons", {}, {}, 3, true}, bi{"balloons", {}, {}, 3, true};
  for (const Vec3& b : balloons_W_) {
    bt.x.push_back(b.x()), bt.y.push_back(b.y());
    const auto [u, w] = Isometric(b.x(), b.y(), b.z());
    bi.x.push_back(u), bi.y.push_back(w);
  }
  top.series.push_back(bt), iso.series.push_back(bi);
  PlotSeries box{"arena", {}, {}, 15, false};
  for (double z : {0.0, s_.arena.size.z()})
    for (const Vec2& c : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1), Vec2(-1, -1)}) {
      const Vec3 p = X_WA_.apply(Vec3(c.x() * h_.x(), c.y() * h_.y(), z));
      const auto [u, w] = Isometric(p.x(), p.y(), p.z());
      box.x.push_back(u), box.y.push_back(w);
    }
  iso.series.insert(iso.series.begin(), box);
  Save(top, "trajectories_top.png");
  Save(iso, "trajectories_3d.png");
}

// The task timeline, one row per UAV.
void RunReport::Timeline() {
  LinePlot tl{
      "Task switching per UAV (as the paper's OMS figure)", "time [s]", "UAV (row)", {}, 1300, 450, false, true};
  std::set<std::string> l3;
  int row = 0;
  std::vector<std::string> rows;
  for (const auto& [id, v] : tel_) {
    if (id == "target" || id == "ball") continue;
    ++row;
    rows.push_back(id);
    AddByTask(tl, v, l3, [row](const Sample& a) { return std::make_pair(a.t, static_cast<double>(row)); });
  }
  for (auto& sr : tl.series) sr.points = true;
  tl.title += ": rows " + [&] {
    std::string r;
    for (size_t i = 0; i < rows.size(); ++i) r += (i ? ", " : "") + std::to_string(i + 1) + " " + rows[i];
    return r;
  }();
  Save(tl, "timeline.png");
}

// The grab engagement of the capturing grabber (or the one that tried longest).
void RunReport::GrabEngagement() {
  std::string grabber;
  for (const auto& e : events_)
    if (e.value("kind", "") == "ball_in_basket") grabber = e.value("uav", "");
  if (grabber.empty())
    for (const auto& [id, v] : tel_)
      for (const Sample& a : v)
        if (a.task == "grab") grabber = id;
  if (!grabber.empty() && tel_.count("ball")) {
    LinePlot dist{"Grab engagement of " + grabber + ": line-of-sight distance to the ball",
                  "time [s]",
                  "distance [m]",
                  {},
                  1000,
                  500,
                  false};
    LinePlot yaw{"Grab engagement of " + grabber + ": yaw offset from the line of sight",
                 "time [s]",
                 "yaw offset [deg]",
                 {},
                 1000,
                 500,
                 false};
    PlotSeries d{"LOS distance", {}, {}, 1, false}, y{"yaw offset", {}, {}, 9, false};
    const auto& ball = tel_.at("ball");
    size_t j = 0;
    for (const Sample& a : tel_.at(grabber)) {
      if (a.task != "grab" && a.task != "track") continue;
      while (j + 1 < ball.size() && ball[j].t < a.t - 1e-6) ++j;
      if (j >= ball.size()) break;
      const double dx = ball[j].x - a.x, dy = ball[j].y - a.y, dz = ball[j].z - a.z;
      d.x.push_back(a.t), d.y.push_back(std::sqrt(dx * dx + dy * dy + dz * dz));
      y.x.push_back(a.t), y.y.push_back(RadToDeg(WrapAngle(std::atan2(dy, dx) - a.yaw)));
    }
    dist.series.push_back(d), yaw.series.push_back(y);
    Save(dist, "grab_los_distance.png");
    Save(yaw, "grab_yaw_offset.png");
  }
}

// The path fits against the truth.
void RunReport::PathFitPlot() {
  if (!fits_.empty()) {
    LinePlot pf{"Target path: the fitted figure-eight against the truth (top view)",
                "x east [m]",
                "y north [m]",
                {},
                1200,
                700,
                true,
                true};
    if (tel_.count("ball")) {
      PlotSeries truth{"ball (truth)", {}, {}, 15, false};
      for (const Sample& a : tel_.at("ball")) truth.x.push_back(a.x), truth.y.push_back(a.y);
      pf.series.push_back(truth);
    }
    int color = 1;
    for (const FittedPath& f : fits_) {
      PlotSeries m{f.uav + " measured", {}, {}, 3, true}, c{f.uav + " fit", {}, {}, color, false};
      for (const Vec3& p : f.measured_W) m.x.push_back(p.x()), m.y.push_back(p.y());
      for (const Vec3& p : f.points_W) c.x.push_back(p.x()), c.y.push_back(p.y());
      char label[64];
      std::snprintf(label, sizeof label, " (rms %.2f m)", f.rms);
      c.label += label;
      pf.series.push_back(m), pf.series.push_back(c);
      color = 9;
    }
    Save(pf, "path_fit.png");
  }
}

// Balloons and pops on the map.
void RunReport::Pops() {
  LinePlot pops{"Balloons and pops", "x east [m]", "y north [m]", {fence_}, 1200, 650, true, true};
  PlotSeries standing{"standing", {}, {}, 3, true}, popped{"popped", {}, {}, 1, true};
  std::set<int> popped_ids;
  for (const auto& e : events_)
    if (e.value("kind", "") == "balloon_burst") popped_ids.insert(e.value("balloon", -1));
  for (size_t i = 0; i < balloons_W_.size(); ++i)
    (popped_ids.count(static_cast<int>(i)) ? popped : standing).x.push_back(balloons_W_[i].x()),
        (popped_ids.count(static_cast<int>(i)) ? popped : standing).y.push_back(balloons_W_[i].y());
  for (const auto& [id, v] : tel_) {
    if (id == "target" || id == "ball") continue;
    PlotSeries p{"", {}, {}, 7, false};
    for (const Sample& a : v)
      if (a.task == "pop" || a.task == "explore_pop") p.x.push_back(a.x), p.y.push_back(a.y);
    if (!p.x.empty()) p.label = id + " (popping)", pops.series.push_back(p);
  }
  pops.series.push_back(standing), pops.series.push_back(popped);
  Save(pops, "pops.png");
}

// report.html: the summary's table, the plots inline, the events.
void RunReport::HtmlPage() {
  nlohmann::json summary;
  {
    std::ifstream in(dir_ + "/summary.json");
    if (in) summary = nlohmann::json::parse(in, nullptr, false);
  }
  std::ostringstream html;
  html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>interceptor run: " << Html(s_.name)
       << "</title><style>body{font-family:sans-serif;max-width:1150px;margin:2em auto;color:#222}"
          "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}"
          "img{max-width:100%;margin:1em 0}details{margin:1em 0}</style></head><body>\n";
  html << "<h1>" << Html(s_.name) << ", seed " << s_.seed << "</h1>\n<table>\n";
  const auto row_of = [&](const std::string& k, const std::string& v) {
    html << "<tr><th>" << Html(k) << "</th><td>" << Html(v) << "</td></tr>\n";
  };
  if (summary.is_object()) {
    row_of("mission complete", summary.value("mission_complete", false) ? "yes" : "no");
    row_of("perception", summary.value("perception", ""));
    row_of("guidance", summary.value("guidance", ""));
    row_of("ball", summary["ball"].dump());
    row_of("balloons", summary["balloons"].dump());
    row_of("landed in the zone", summary["landed_in_zone"].dump());
    row_of("safety", summary["safety"].dump());
    row_of("task switches", summary["task_switches"].dump());
    char rt[128];
    std::snprintf(rt, sizeof rt, "%.1f s simulated in %.1f s (%.2fx real time)", summary.value("sim_time_s", 0.0),
                  summary.value("wall_time_s", 0.0), summary.value("real_time_factor", 0.0));
    row_of("time", rt);
    if (summary.contains("camera")) row_of("cameras", summary["camera"].dump());
  }
  html << "</table>\n";
  for (const std::string& path : written_) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream buf;
    buf << in.rdbuf();
    html << "<h2>" << Html(std::filesystem::path(path).stem().string()) << "</h2><img alt=\"" << Html(path)
         << "\" src=\"data:image/png;base64," << Base64(buf.str()) << "\">\n";
  }
  html << "<details open><summary>Events (" << events_.size()
       << ")</summary><table><tr><th>t [s]</th><th>uav</th><th>kind</th><th>detail</th></tr>\n";
  for (const auto& e : events_) {
    nlohmann::json rest = e;
    for (const char* k : {"t", "uav", "kind"}) rest.erase(k);
    char t[32];
    std::snprintf(t, sizeof t, "%.2f", e.value("t", 0.0));
    html << "<tr><td>" << t << "</td><td>" << Html(e.value("uav", "")) << "</td><td>" << Html(e.value("kind", ""))
         << "</td><td>" << Html(rest.dump()) << "</td></tr>\n";
  }
  html << "</table></details></body></html>\n";
  ReplaceFile(dir_ + "/report.html", html.str());
}

}  // namespace

std::vector<std::string> WriteRunReport(const std::string& dir, const Scenario& s,
                                        const std::vector<FittedPath>& fits) {
  return RunReport(dir, s, fits).Write();
}

}  // namespace interceptor
